"""The gallery page in a real browser: Debian's Chromium driven by Playwright.

Run by `tox -e browser` (never downloads a browser: it uses /usr/bin/chromium, which
.ci/run installs with apt-get). The screenshot is kept in $LSYSPIPE_ARTIFACTS.
"""

import os
import shutil
from pathlib import Path

import pytest

from lsyspipe import gallery

from ..conftest import SPECS

playwright = pytest.importorskip("playwright.sync_api")
CHROMIUM = os.environ.get("LSYSPIPE_CHROMIUM", "/usr/bin/chromium")
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("gallery") / "outputs"
    result = gallery.build([SPECS], out)
    assert not result.failed
    drawn = sorted(e.name for e in result.entries if not e.metrics["words"])
    return out, sorted(e.name for e in result.entries), drawn


@pytest.fixture(scope="module")
def browser():
    if not Path(CHROMIUM).exists():
        pytest.fail(f"{CHROMIUM} is missing: apt-get install chromium")
    with playwright.sync_playwright() as p:
        instance = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield instance
        instance.close()


def inspect(browser, index: Path, screenshot: Path | None = None) -> dict:
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    errors: list[str] = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(index.as_uri())
    page.wait_for_load_state("load")
    found = page.evaluate("""() => ({
        images: [...document.images].map(i => [i.getAttribute('src'), i.naturalWidth]),
        cards: [...document.querySelectorAll('article.card')].map(c => c.id),
        rows: [...document.querySelectorAll('#metrics tr[data-spec]')].map(r => r.dataset.spec),
    })""")
    if screenshot:
        page.screenshot(path=str(screenshot), full_page=False)
    page.close()
    found["errors"] = errors
    found["broken"] = [src for src, width in found["images"] if not width]
    return found


def test_every_image_decodes_and_every_spec_has_its_card_and_row(browser, built):
    out, names, drawn = built
    artifacts = Path(os.environ.get("LSYSPIPE_ARTIFACTS", out.parent))
    artifacts.mkdir(parents=True, exist_ok=True)
    page = inspect(browser, out / "index.html", artifacts / "gallery.png")
    assert page["broken"] == []
    # Picture, strip, growth and plot; a system that draws nothing shows its words instead.
    assert len(page["images"]) == 4 * len(drawn)
    assert sorted(page["cards"]) == [f"spec-{n}" for n in names]
    assert sorted(page["rows"]) == names
    assert page["errors"] == []
    assert (artifacts / "gallery.png").stat().st_size > 10_000


def test_a_removed_image_is_caught(browser, built, tmp_path):
    out, _, _ = built
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    (copy / "koch-curve" / "koch-curve-strip.png").unlink()
    page = inspect(browser, copy / "index.html")
    assert page["broken"] == ["koch-curve/koch-curve-strip.png"]


def test_the_filter_shows_only_the_specs_whose_name_or_title_matches(browser, built):
    out, names, _ = built
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    page.goto((out / "index.html").as_uri())
    page.fill("#filter", "koch")
    shown = page.evaluate("""() => [...document.querySelectorAll('article.card')]
        .filter(c => !c.hidden).map(c => c.id.replace('spec-', ''))""")
    rows = page.evaluate("""() => [...document.querySelectorAll('#metrics tr[data-spec]')]
        .filter(r => !r.hidden).map(r => r.dataset.spec)""")
    assert shown == rows == [n for n in names if "koch" in n]
    page.fill("#filter", "")
    assert page.evaluate("() => document.querySelectorAll('article.card[hidden]').length") == 0
    page.close()
