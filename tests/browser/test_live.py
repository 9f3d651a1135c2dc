"""The live page in a real browser: a real ``lsyspipe serve`` on 127.0.0.1, Debian's
Chromium driven by Playwright, and the spec's file saved as an editor saves it."""

import os
import shutil
import time

import pytest

from lsyspipe import pipeline

from ..conftest import SPECS
from ..live import serving, wait_for
from .test_gallery_page import CHROMIUM, FLAGS

playwright = pytest.importorskip("playwright.sync_api")
pytest.importorskip("starlette")


@pytest.fixture(scope="module")
def browser():
    with playwright.sync_playwright() as p:
        instance = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield instance
        instance.close()


@pytest.fixture
def live(tmp_path, browser):
    folder = tmp_path / "specs"
    folder.mkdir()
    shutil.copy(SPECS / "koch-snowflake.yaml", folder)
    with serving(folder) as (_, address):
        page = browser.new_page(viewport={"width": 1200, "height": 900})
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(f"{address}/spec/koch-snowflake")
        page.wait_for_selector("#view figure.drawing svg")
        yield page, folder / "koch-snowflake.yaml", address
        assert errors == []
        page.close()


def drawing(page):
    """The path of the drawing the page shows now."""
    return page.evaluate(
        "() => { const p = document.querySelector('#view figure.drawing svg path');"
        " return p ? p.getAttribute('d') : null; }"
    )


def expected(text, n=None):
    """The path the drawing of the spec ``text`` has (as pipeline.show draws it)."""
    svg = pipeline.show(pipeline.loads(text), n)._repr_svg_()
    start = svg.index(' d="') + 4
    return svg[start : svg.index('"', start)]


def save(path, text):
    """Write ``text`` over ``path`` as an editor does: a new file moved into place."""
    scratch = path.with_suffix(".yaml.swp")
    scratch.write_text(text)
    os.replace(scratch, path)


def test_a_saved_angle_redraws_the_open_page_within_a_second(live):
    page, spec, _ = live
    before = drawing(page)
    text = spec.read_text().replace("angle: 60", "angle: 72")
    start = time.monotonic()
    save(spec, text)
    changed = wait_for(lambda: drawing(page) != before, seconds=5)
    took = time.monotonic() - start
    assert changed and took < 1.0, f"redrawn after {took:.2f} s"
    assert drawing(page) == expected(text)


def test_a_broken_file_shows_its_located_error_over_the_old_drawing_until_it_is_fixed(live):
    page, spec, _ = live
    good = spec.read_text()
    before = drawing(page)
    save(spec, good.replace("angle: 60", "angle: [60"))
    assert wait_for(lambda: page.locator(".problems").count() == 1)
    problem = page.locator(".problems code").first.inner_text()
    assert problem.startswith(f"{spec}:") and ":" in problem.split(f"{spec}:")[1]  # line:column
    assert drawing(page) == before  # the last good drawing stays
    fixed = good.replace("angle: 60", "angle: 90")
    save(spec, fixed)
    assert wait_for(lambda: page.locator(".problems").count() == 0)
    assert wait_for(lambda: drawing(page) == expected(fixed))


def test_the_depth_control_redraws_without_touching_the_file(live):
    page, spec, _ = live
    text = spec.read_text()
    page.fill("input[name=n]", "2")
    assert wait_for(lambda: drawing(page) == expected(text, 2))
    assert spec.read_text() == text
    assert "iterations: 2" in page.locator(".keep pre").inner_text()  # the line to keep it


def test_fifty_saves_in_two_seconds_end_on_the_last_one(live):
    page, spec, _ = live
    text = spec.read_text()
    for k in range(50):
        save(spec, text.replace("angle: 60", f"angle: {40 + k}"))
        time.sleep(0.04)
    last = text.replace("angle: 60", "angle: 89")
    assert wait_for(lambda: drawing(page) == expected(last), seconds=5)
    time.sleep(0.5)  # and it stays there: no older drawing comes after
    assert drawing(page) == expected(last)


def test_the_list_shows_a_new_spec_and_drops_a_removed_one(live, browser):
    _, spec, address = live
    index = browser.new_page()
    index.goto(f"{address}/")
    assert index.locator("li[data-spec]").count() == 1
    shutil.copy(SPECS / "koch-curve.yaml", spec.parent)
    assert wait_for(lambda: index.locator("li[data-spec=koch-curve]").count() == 1)
    (spec.parent / "koch-curve.yaml").unlink()
    assert wait_for(lambda: index.locator("li[data-spec=koch-curve]").count() == 0)
    index.close()


def test_a_constant_s_control_redraws_without_touching_the_file(tmp_path, browser):
    folder = tmp_path / "specs"
    folder.mkdir()
    shutil.copy(SPECS / "cesaro-torn-square.yaml", folder)
    spec = folder / "cesaro-torn-square.yaml"
    text = spec.read_text()
    with serving(folder) as (_, address):
        page = browser.new_page()
        page.goto(f"{address}/spec/cesaro-torn-square")
        page.wait_for_selector("#view figure.drawing svg")
        assert float(page.input_value("input[name='c.theta']")) == 85
        page.fill("input[name='c.theta']", "70")
        assert wait_for(lambda: drawing(page) == expected(text.replace("theta: 85", "theta: 70")))
        assert spec.read_text() == text
        assert "constants: {theta: 70}" in page.locator(".keep pre").inner_text()
        page.close()
