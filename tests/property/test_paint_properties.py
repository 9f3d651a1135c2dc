"""A drawing's strokes painted at once (one path data for all of them, each stroke a
slice) are byte for byte what cairosvg makes of the drawing's SVG, and the strokes painted
one at a time, a part a stroke: the same polylines, widths and colours reach cairo in the
same order."""

from dataclasses import replace
from unittest import mock

import numpy as np
from hypothesis import given, settings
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
    steps = draw(st.integers(1, 40))
    moves = np.array(
        draw(
            st.lists(
                st.sampled_from([(1, 0), (0, 1), (-1, 0), (0, 1)]), min_size=steps, max_size=steps
            )
        ),
        dtype=float,
    )
    vertices = np.concatenate([[[0.0, 0.0]], np.cumsum(moves, axis=0)])
    drawn = draw(st.lists(st.booleans(), min_size=steps, max_size=steps))
    draws = np.flatnonzero(drawn) + 1
    count = len(draws)
    widths = draw(
        st.none()
        | st.just(
            np.array(
                draw(st.lists(st.sampled_from([1.0, 0.5, 2.25]), min_size=count, max_size=count))
            )
        )
    )
    colors = draw(
        st.none()
        | st.just(
            np.array(
                draw(st.lists(st.integers(0, 2), min_size=count, max_size=count)), dtype=np.int64
            )
        )
    )
    return Geometry(vertices, draws, np.zeros((0, 2)), widths=widths, colors=colors)


@given(styled_walks())
@settings(max_examples=60)
def test_strokes_painted_at_once_are_the_strokes_painted_one_at_a_time(geometry):
    at_once = render.png_drawing(geometry, STYLE)
    # Past the block, each stroke is painted alone: with the block as long as the longest
    # stroke's path, no stroke is cut into blocks, which would overlap their round caps.
    longest = max((part.path_points for part, _, _ in render._strokes(geometry, STYLE)), default=0)
    if longest >= geometry.path_points:
        return  # one stroke: nothing to part
    with mock.patch.object(render, "_STROKE_BLOCK", longest):
        assert render.png_drawing(geometry, STYLE) == at_once


@given(styled_walks())
@settings(max_examples=60)
def test_strokes_painted_at_once_are_what_cairosvg_makes_of_the_svg(geometry):
    svg = render.svg_document(geometry, STYLE)
    assert render.png_drawing(geometry, STYLE) == render.png_bytes(svg)
