"""Drawings display themselves in a notebook: Jupyter asks for ``_repr_svg_``, then for
``_repr_png_`` where the SVG declines."""

import lsyspipe
from lsyspipe import pipeline

from ..conftest import SPECS


def test_show_gives_a_drawing_a_notebook_displays_as_svg_and_png():
    drawing = lsyspipe.show(SPECS / "koch-snowflake.yaml")
    assert drawing.n == 4 and drawing.geometry.segment_count == 768
    svg = drawing._repr_svg_()
    assert svg.startswith("<?xml") and "Koch snowflake, n = 4" in svg
    assert drawing._repr_png_().startswith(b"\x89PNG")


def test_a_drawing_too_large_for_an_svg_is_shown_as_a_png():
    drawing = lsyspipe.show(SPECS / "heighway-dragon.yaml", n=16)  # 65,536 segments
    assert drawing.geometry.segment_count > pipeline.MAX_SVG_SEGMENTS
    assert drawing._repr_svg_() is None
    assert drawing._repr_png_().startswith(b"\x89PNG")


def test_what_render_returns_displays_as_its_drawing(tmp_path):
    spec = pipeline.load(SPECS / "koch-curve.yaml")
    rendered = pipeline.render(spec, 2, tmp_path, formats=("svg",))
    assert rendered._repr_svg_() == pipeline.show(spec, 2)._repr_svg_()
    assert [p.suffix for p in rendered.paths] == [".svg"]
