import math
from dataclasses import astuple
from fractions import Fraction
from itertools import pairwise

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from lsyspipe.drawing import drawer
from lsyspipe.drawing.drawer import interpret
from lsyspipe.measurement import dimensions, measure, predict
from lsyspipe.rewriting.rewrite import expand
from lsyspipe.spec import loads

from ..reference import boxes_crossed_naive
from ..strategies import specs

HILBERT = loads("name: h\naxiom: A\nrules: {A: +BF-AFA-FB+, B: -AF+BFB+FA-}\nangle: 90\nscale: 1/2")
SNOWFLAKE = loads("name: s\naxiom: F--F--F\nrules: {F: F+F--F+F}\nangle: 60\nscale: 1/3")


@given(specs(), st.integers(0, 4))
def test_length_ratio_is_segment_ratio_times_scale(spec, n):
    now = interpret(spec, expand(spec, n), n)
    after = interpret(spec, expand(spec, n + 1), n + 1)
    predicted = predict.predicted_length_ratio(spec, n)
    if now.segment_count == 0:
        assert predicted is None
        return
    expected = Fraction(after.segment_count, now.segment_count) * Fraction(spec.scale.value)
    assert math.isclose(after.length() / now.length(), float(expected), rel_tol=1e-9)
    assert math.isclose(float(predicted[0]), float(expected), rel_tol=1e-12)


@given(specs(), st.integers(0, 3), st.floats(-180, 180), st.floats(-10, 10), st.floats(-10, 10))
def test_rigid_motions_change_no_area_or_dimension(spec, n, turn, dx, dy):
    word = expand(spec, n)
    base = interpret(spec, word, n)
    moved = interpret(spec, word, n, heading=spec.heading.value + turn, origin=(dx, dy))
    assert measure.is_closed(moved) == measure.is_closed(base)
    a, b = measure.area(base), measure.area(moved)
    if 0.0 in (a, b):  # a path folded back on itself: float noise decides if its halves join
        return
    assert (a is None) == (b is None)
    if a is not None:
        assert math.isclose(a, b, rel_tol=1e-6, abs_tol=1e-9)
    s, t = predict.similarity_dimension(spec).value, predict.similarity_dimension(spec).value
    assert s == t
    d1, d2 = measure.divider_dimension(base), measure.divider_dimension(moved)
    assert (d1 is None) == (d2 is None)
    if d1 is not None:
        assert math.isclose(d1.value, d2.value, rel_tol=1e-3, abs_tol=1e-3)


@given(specs(stochastic=True), st.integers(0, 3))
def test_measuring_never_crashes_on_a_valid_spec(spec, n):
    rows = measure.measure(spec, n, dimension=True)
    assert [row.n for row in rows] == list(range(n + 1))
    for row in rows:
        assert row.segments >= 0 and row.symbols >= 0  # an erasing rule may leave nothing
        assert (row.length_ratio is None) == (row.length == 0)


def test_box_dimension_of_the_hilbert_curve_tends_to_two():
    # The grid's offsets are averaged over, so a box count of a filled square of k boxes a
    # side is about (k + 1)^2: the estimate comes up to 2 as the boxes get finer.
    estimates = [
        measure.box_dimension(interpret(HILBERT, expand(HILBERT, n), n)).value for n in (5, 7, 9)
    ]
    assert estimates == sorted(estimates) and all(e < 2.01 for e in estimates)
    assert abs(estimates[-1] - 2) < 0.01


def test_snowflake_area_ratio_tends_to_eight_fifths():
    areas = [measure.area(interpret(SNOWFLAKE, expand(SNOWFLAKE, n), n)) for n in range(7)]
    ratios = [a / areas[0] for a in areas]
    gaps = [Fraction(8, 5) - Fraction(r) for r in ratios]
    assert all(g > 0 for g in gaps)
    # Each step adds 4/9 of the previous step's area: the gap to 8/5 shrinks by 4/9.
    assert all(math.isclose(float(b / a), 4 / 9, rel_tol=1e-6) for a, b in pairwise(gaps))


@given(specs(), st.integers(0, 4), st.integers(1, 64))
def test_measuring_a_word_in_pieces_equals_measuring_it_whole(spec, n, chunk):
    word = expand(spec, n)
    whole = measure.Measured.of(len(word), interpret(spec, word, n))
    pieces = measure.follow(drawer.plan(spec, n, stream_above=0), n, chunk=chunk)
    assert pieces.streamed and (pieces.symbols, pieces.segments) == (len(word), whole.segments)
    assert math.isclose(pieces.length, whole.length, rel_tol=1e-9, abs_tol=1e-12)
    assert pieces.closed == whole.closed
    if whole.bounds is None:
        assert pieces.bounds is None
        return
    size = 1 + whole.bounds.size
    for a, b in zip(astuple(pieces.bounds), astuple(whole.bounds), strict=True):
        assert math.isclose(a, b, abs_tol=1e-9 * size)
    assert (pieces.area is None) == (whole.area is None)
    if whole.area is not None:
        assert math.isclose(pieces.area, whole.area, rel_tol=1e-9, abs_tol=1e-9 * size**2)


def test_the_snowflake_streamed_keeps_its_area():
    rows = {row.n: row for row in measure.measure(SNOWFLAKE, 5)}
    streamed = measure.follow(drawer.plan(SNOWFLAKE, 5, stream_above=0), 5, chunk=100)
    assert streamed.closed and math.isclose(streamed.area, rows[5].area, rel_tol=1e-12)


#: Segments as (x, y, direction, fraction of a box): each no longer than a box.
SHORT_SEGMENTS = st.lists(
    st.tuples(st.floats(0, 100), st.floats(0, 100), st.floats(0, 2 * math.pi), st.floats(0, 1)),
    min_size=1,
    max_size=60,
)


def _short(segments, eps):
    """The starts and steps of ``segments`` for boxes of side ``eps``: no step longer than
    a box, and no point of them (nor of a path of the steps from the first start) negative."""
    steps = eps * np.array([[t * math.cos(a), t * math.sin(a)] for _, _, a, t in segments])
    starts = 2 * eps * len(segments) + np.array([[x, y] for x, y, _, _ in segments])
    return starts, steps


@given(
    SHORT_SEGMENTS,
    st.floats(0.01, 50),
    st.tuples(st.floats(0, 1), st.floats(0, 1)),
)
def test_boxes_crossed_by_segments_no_longer_than_a_box_are_those_cut_at_the_grid_lines(
    segments, eps, offset
):
    starts, steps = _short(segments, eps)
    ends = starts + steps  # no end negative, nor any point of the path below
    shift = np.asarray(offset) * eps
    expected = boxes_crossed_naive(list(zip(starts, ends, strict=True)), eps, shift)
    path = starts[0] + np.concatenate([[[0, 0]], np.cumsum(steps, axis=0)])  # the same steps
    joined = boxes_crossed_naive(list(pairwise(path)), eps, shift)
    marked = dimensions._MARKED
    try:
        for dimensions._MARKED in (marked, 0):  # boxes marked in a table, then sorted
            assert dimensions._Boxes(starts, ends).crossed(eps, shift) == expected
            assert dimensions._Boxes(path[:-1], path[1:]).crossed(eps, shift) == joined
    finally:
        dimensions._MARKED = marked


@given(
    SHORT_SEGMENTS,
    st.integers(-4, 3),
    st.sampled_from([2, 4]),
    st.tuples(st.floats(0, 1), st.floats(0, 1)),
)
def test_nested_grids_count_each_size_as_a_grid_of_that_size_alone_would(
    segments, power, factor, offset
):
    # Box sides that are powers of two, so that the divisions are exact in floats too and
    # a box of one size is exactly factor by factor boxes of the size below.
    eps = 2.0**power
    starts, steps = _short(segments, eps)
    boxes = dimensions._Boxes(starts, starts + steps)
    shift = np.asarray(offset) * eps * factor**3
    alone = [boxes.crossed(eps * factor**k, shift) for k in range(4)]
    assert boxes.nested(eps, factor, 4, shift) == alone


@given(st.floats(1e-3, 1e3), st.floats(0.05, 0.95), st.floats(1, 1e4))
def test_box_sizes_aligned_with_a_scale_factor_grow_by_its_power_of_at_least_two(step, ratio, size):
    sizes = dimensions.box_sizes(step, size, ratio, 1 / 4)
    assert all(eps <= size / 4 * (1 + 1e-9) for eps in sizes)
    assert not sizes or sizes[0] > step
    for a, b in pairwise(sizes):
        power = math.log(b / a) / math.log(1 / ratio)
        assert b / a >= 2 * (1 - 1e-9) and abs(power - round(power)) < 1e-6
