"""Drawings display themselves in a notebook: Jupyter asks for ``_repr_svg_``, then for
``_repr_png_`` where the SVG declines."""

import lsyspipe
from lsyspipe import notebook, pipeline, results

from ..conftest import SPECS


def test_show_gives_a_drawing_a_notebook_displays_as_one_svg():
    drawing = lsyspipe.show(SPECS / "koch-snowflake.yaml")
    assert drawing.n == 4 and drawing.geometry.segment_count == 768
    svg = drawing._repr_svg_()
    assert svg.startswith("<?xml") and "Koch snowflake, n = 4" in svg
    assert drawing._repr_png_() is None  # one picture in the notebook, not two


def test_a_drawing_too_large_for_an_svg_is_shown_as_a_png():
    drawing = lsyspipe.show(SPECS / "heighway-dragon.yaml", n=16)  # 65,536 segments
    assert drawing.geometry.segment_count > results.MAX_SVG_SEGMENTS
    assert drawing._repr_svg_() is None
    assert drawing._repr_png_().startswith(b"\x89PNG")


def test_what_render_returns_displays_as_its_drawing(tmp_path):
    spec = pipeline.load(SPECS / "koch-curve.yaml")
    rendered = pipeline.render(spec, 2, tmp_path, formats=("svg",))
    assert rendered._repr_svg_() == pipeline.show(spec, 2)._repr_svg_()
    assert [p.suffix for p in rendered.paths] == [".svg"]


def test_in_a_notebook_a_spec_and_a_geometry_display_as_their_drawings(monkeypatch):
    from IPython.core.interactiveshell import InteractiveShell

    shell = InteractiveShell.instance()
    notebook.displays(shell)
    spec = pipeline.load(SPECS / "koch-snowflake.yaml")
    drawn, show = [], pipeline.show
    monkeypatch.setattr(pipeline, "show", lambda *a: drawn.append(a) or show(*a))
    shown, _ = shell.display_formatter.format(spec)
    assert len(drawn) == 1  # drawn once for all the formats asked
    assert "Koch snowflake, n = 4" in shown["image/svg+xml"] and "image/png" not in shown
    shown, _ = shell.display_formatter.format(pipeline.draw(spec, 1))
    assert shown["image/svg+xml"].count("<path") == 1  # the 12 segments: one closed run
    big, _ = shell.display_formatter.format(pipeline.draw(spec, 8))  # 196,608 segments
    assert "image/svg+xml" not in big and big["image/png"].startswith(b"\x89PNG")


def test_the_strip_and_an_animation_display_in_a_notebook():
    strip = pipeline.strip(SPECS / "koch-snowflake.yaml", n=3)
    svg = strip._repr_svg_()
    assert [f"n = {n}" in svg for n in range(5)] == [True] * 4 + [False]
    spec = pipeline.load(SPECS / "koch-snowflake.yaml")
    gif = pipeline.animation(spec, 2)._repr_html_()
    assert gif.startswith('<img src="data:image/gif;base64,R0lGOD')  # "GIF8" in base64
    svg = pipeline.animation(spec, 2, mode="drawing", fmt="svg")._repr_html_()
    assert svg.lstrip().startswith("<svg") and "<animate" in svg
