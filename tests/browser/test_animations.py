"""Animations play in a real browser: two screenshots a moment apart differ."""

import time

import pytest

from lsyspipe import pipeline

from ..conftest import SPECS
from .test_gallery_page import browser  # noqa: F401 (the shared Chromium)


def screenshots(browser, path, wait):  # noqa: F811
    page = browser.new_page(viewport={"width": 500, "height": 500})
    page.goto(path.as_uri())
    page.wait_for_load_state("load")
    first = page.screenshot()
    time.sleep(wait)
    second = page.screenshot()
    page.close()
    return first, second


@pytest.mark.parametrize(
    ("spec", "options", "wait"),
    [  # lsyspipe animate specs/koch-snowflake.yaml, and --mode drawing of the dragon
        ("koch-snowflake", {}, 1.5),
        ("koch-snowflake", {"fmt": "apng"}, 1.5),
        ("heighway-dragon", {"mode": "drawing"}, 1.0),
        ("heighway-dragon", {"mode": "drawing", "fmt": "svg"}, 1.0),
    ],
    ids=["iterations-gif", "iterations-apng", "drawing-gif", "drawing-svg"],
)
def test_an_animation_plays_in_chromium(browser, tmp_path, spec, options, wait):  # noqa: F811
    path = pipeline.animate(pipeline.load(SPECS / f"{spec}.yaml"), out_dir=tmp_path, **options)
    first, second = screenshots(browser, path, wait)
    assert first != second


def test_a_still_picture_gives_two_equal_screenshots(browser, tmp_path):  # noqa: F811
    """The control: what does not move is seen not to move, so a difference above is motion."""
    spec = pipeline.load(SPECS / "koch-snowflake.yaml")
    (path,) = pipeline.render(spec, out_dir=tmp_path, formats=("png",)).paths
    first, second = screenshots(browser, path, 1.0)
    assert first == second
