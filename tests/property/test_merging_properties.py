"""lsyspipe's merging of strokes is vpype's ``linemerge``, line for line: the same strokes
joined in the same order, reversed alike, whatever ties and rebuilds of the index occur."""

import copy

import numpy as np
import pytest
from hypothesis import given, settings

from lsyspipe import pipeline
from lsyspipe.drawing import drawer
from lsyspipe.exchange import merging, plotter

from ..conftest import SPECS
from ..strategies import stroke_sets

vp = pytest.importorskip("vpype")

TOLERANCE = 0.025  # two and a half grid spacings of the strategy: several ends within it


def _both(lines, tolerance=TOLERANCE):
    """``lines`` merged by vpype and by lsyspipe."""
    theirs, ours = vp.LineCollection(lines), vp.LineCollection(lines)
    theirs.merge(tolerance, flip=True)
    merging.merge(ours, tolerance)
    return theirs.lines, ours.lines


def _same(theirs, ours):
    return len(theirs) == len(ours) and all(map(np.array_equal, theirs, ours))


@given(stroke_sets())
@settings(max_examples=150)
def test_merge_is_vpypes_line_for_line(lines):
    assert _same(*_both(lines))


@given(stroke_sets())
@settings(max_examples=100)
def test_merge_is_vpypes_asked_in_small_blocks(lines):
    """Blocks of answers dropped and asked for again give the same strokes."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(merging, "BLOCK", 3)
        patch.setattr(merging, "KEPT", 2)
        assert _same(*_both(lines))


def test_merge_is_vpypes_where_its_index_is_rebuilt():
    """Over :data:`merging.CANDIDATES` strokes from one point: each answer runs out of
    strokes left, and vpype rebuilds its index (so must this)."""
    rays = [[0j, np.exp(1j * k / 7)] for k in range(3 * merging.CANDIDATES)]
    rays += [[np.exp(1j * k / 7), 2 * np.exp(1j * k / 7)] for k in range(0, 150, 4)]
    theirs, ours = _both(rays, 1e-9)
    assert len(ours) < len(rays)  # some were joined
    assert _same(theirs, ours)


def test_merge_is_vpypes_on_a_plants_page():
    """The strokes of the fractal plant's page (its branch points are ties at distance 0)."""
    spec = pipeline.load(SPECS / "fractal-plant.yaml")
    doc = plotter.document(drawer.drawing(drawer.plan(spec, 5))[1], spec.style, plotter.page())
    for layer in doc.layers.values():
        theirs, ours = copy.deepcopy(layer), copy.deepcopy(layer)
        theirs.merge(plotter.MERGE_TOLERANCE, flip=True)
        merging.merge(ours, plotter.MERGE_TOLERANCE)
        assert len(ours.lines) < len(layer.lines)
        assert _same(theirs.lines, ours.lines)


def test_merge_leaves_fewer_than_two_strokes_as_they_are():
    one = vp.LineCollection([[0j, 1 + 0j]])
    merging.merge(one, 0.1)
    assert _same(one.lines, [np.array([0j, 1 + 0j])])
