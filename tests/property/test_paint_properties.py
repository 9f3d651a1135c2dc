"""A drawing's strokes painted at once (one path data for all of them, each stroke a
slice) are byte for byte what cairosvg makes of the drawing's SVG, and the strokes painted
one at a time, a part a stroke: the same polylines, widths and colours reach cairo in the
same order."""

from dataclasses import replace
from unittest import mock

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from lsyspipe.drawing.geometry import Geometry
from lsyspipe.pictures import render
from lsyspipe.spec.model import Style

STYLE = replace(
    Style(size=96, stroke="#336699", stroke_width=1.5), palette=("#2d6a4f", "#e76f51", "#264653")
)


@st.composite
def styled_walks(draw):
    """A walk on a small grid (so that strokes meet and part), some of its steps drawn,
    each drawn step a width of three and a colour of three (or no widths, or no colours)."""
    steps = draw(st.lists(st.sampled_from([(1, 0), (0, 1), (-1, 0), (0, -1)]), min_size=1))
    vertices = np.concatenate([[[0.0, 0.0]], np.cumsum(np.array(steps, dtype=float), axis=0)])
    drawn = draw(st.lists(st.booleans(), min_size=len(steps), max_size=len(steps)))
    draws = np.flatnonzero(drawn) + 1

    def each(values):  # a value for each drawn step, or none at all
        if not draw(st.booleans()):
            return None
        return np.array(draw(st.lists(values, min_size=len(draws), max_size=len(draws))))

    widths, colors = each(st.sampled_from([1.0, 0.5, 2.25])), each(st.integers(0, 2))
    return Geometry(vertices, draws, np.zeros((0, 2)), widths=widths, colors=colors)


@given(styled_walks())
@settings(max_examples=60)
def test_strokes_painted_at_once_are_the_strokes_painted_one_at_a_time(geometry):
    at_once = render.png_drawing(geometry, STYLE)
    # Past the block, each stroke is painted alone: with the block as long as the longest
    # stroke's path, no stroke is cut into blocks, which would overlap their round caps.
    longest = max((part.path_points for part, _, _ in render._strokes(geometry, STYLE)), default=0)
    assume(longest < geometry.path_points)  # more than one stroke
    with mock.patch.object(render, "_STROKE_BLOCK", longest):
        assert render.png_drawing(geometry, STYLE) == at_once


@given(styled_walks())
@settings(max_examples=60)
def test_strokes_painted_at_once_are_what_cairosvg_makes_of_the_svg(geometry):
    svg = render.svg_document(geometry, STYLE)
    assert render.png_drawing(geometry, STYLE) == render.png_bytes(svg)
