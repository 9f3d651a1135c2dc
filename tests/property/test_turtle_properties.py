import itertools
import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from lsyspipe.drawing.drawer import interpret
from lsyspipe.drawing.turtle import State, program_for, run, trace
from lsyspipe.rewriting.rewrite import expand

from ..conftest import assert_same_drawing
from ..reference import turtle_naive
from ..strategies import specs


def drawing_symbols(spec, word: bytes) -> int:
    program = program_for(spec)
    return sum(program.draws(chr(b)) for b in word)


@given(specs(), st.integers(0, 4))
def test_segment_count_equals_drawing_symbols(spec, n):
    word = expand(spec, n)
    assert interpret(spec, word, n).segment_count == drawing_symbols(spec, word)


@given(specs(), st.integers(0, 4))
def test_drawn_length_is_segments_times_step(spec, n):
    geometry = interpret(spec, expand(spec, n), n)
    expected = geometry.segment_count * spec.step_at(n)
    assert math.isclose(geometry.length(), expected, rel_tol=1e-9, abs_tol=1e-12)


@given(specs(), st.integers(0, 4))
def test_bounds_contain_all_points(spec, n):
    geometry = interpret(spec, expand(spec, n), n)
    bounds = geometry.bounds()
    points = geometry.points()
    if bounds is None:
        assert points.size == 0
        return
    assert (points[:, 0] >= bounds.xmin).all() and (points[:, 0] <= bounds.xmax).all()
    assert (points[:, 1] >= bounds.ymin).all() and (points[:, 1] <= bounds.ymax).all()


@given(specs(), st.integers(0, 4), st.floats(-360, 360), st.floats(-50, 50), st.floats(-50, 50))
def test_isometry_of_the_start_changes_no_length_or_count(spec, n, turn, dx, dy):
    word = expand(spec, n)
    base = interpret(spec, word, n)
    moved = interpret(spec, word, n, heading=spec.heading.value + turn, origin=(dx, dy))
    assert moved.segment_count == base.segment_count
    assert math.isclose(moved.length(), base.length(), rel_tol=1e-9, abs_tol=1e-9)
    # The moved drawing is the base drawing under the same rigid motion.
    expected = base.transformed(turn, (dx, dy))
    scale = 1 + (base.bounds().size if base.bounds() else 0) + abs(dx) + abs(dy)
    np.testing.assert_allclose(moved.segments, expected.segments, atol=1e-9 * scale)


@given(specs(stochastic=True), st.integers(0, 4))
def test_vectorised_turtle_equals_the_reference_turtle(spec, n):
    word = expand(spec, n)
    geometry = interpret(spec, word, n)
    segments, _ = turtle_naive(spec, word.decode(), spec.step_at(n))
    reference = np.asarray(segments, dtype=float).reshape(-1, 2, 2)
    size = 1 + (geometry.bounds().size if geometry.bounds() else 0)
    np.testing.assert_allclose(geometry.segments, reference, atol=1e-9 * size)


@given(specs(stochastic=True), st.integers(0, 4), st.lists(st.floats(0, 1), max_size=6))
def test_following_a_word_in_pieces_draws_what_the_whole_word_draws(spec, n, cuts):
    word = expand(spec, n)
    program = program_for(spec)
    whole = interpret(spec, word, n)
    edges = sorted({0, len(word), *(round(c * len(word)) for c in cuts)})
    pieces = [word[a:b] for a, b in itertools.pairwise(edges)]
    start = State(0.0, 0.0, spec.heading.value)
    traced, state, offset = [], start, 0
    for piece in pieces:
        geometry, state = trace(program, piece, spec.step_at(n), state, offset=offset)
        traced.append((geometry, state))
        offset += len(piece)
    segments = np.concatenate([g.segments for g, _ in traced] + [np.zeros((0, 2, 2))])
    leaves = np.concatenate([g.leaves for g, _ in traced] + [np.zeros((0, 2))])
    size = 1 + (whole.bounds().size if whole.bounds() else 0)
    np.testing.assert_allclose(segments, whole.segments, atol=1e-9 * size)
    np.testing.assert_allclose(leaves, whole.leaves, atol=1e-9 * size)
    end = traced[-1][1] if traced else start
    assert end.stack == ()
    assert math.isclose(end.x, whole.end[0], abs_tol=1e-9 * size)
    assert math.isclose(end.y, whole.end[1], abs_tol=1e-9 * size)


@given(specs(), st.integers(0, 5))
def test_composing_equals_interpreting_the_word(spec, n):
    from lsyspipe.drawing import compose

    composed = compose.compose(spec, n)
    if composed is None:
        return
    drawn = interpret(spec, expand(spec, n), n)
    assert_same_drawing(composed, drawn, tolerance=1e-9, heading=False)


@given(specs(stochastic=True), st.integers(0, 4), st.integers(1, 40))
def test_a_word_run_in_pieces_of_any_size_draws_what_the_reference_turtle_draws(spec, n, piece):
    word = expand(spec, n)
    geometry = run(program_for(spec), word, spec.step_at(n), spec.heading.value, piece=piece)
    segments, leaves = turtle_naive(spec, word.decode(), spec.step_at(n))
    size = 1 + (geometry.bounds().size if geometry.bounds() else 0)
    np.testing.assert_allclose(
        geometry.segments, np.asarray(segments, float).reshape(-1, 2, 2), atol=1e-9 * size
    )
    np.testing.assert_allclose(
        geometry.leaves, np.asarray(leaves, float).reshape(-1, 2), atol=1e-9 * size
    )


@given(
    st.lists(st.integers(0, 255), max_size=60),
    st.sampled_from([np.uint8, np.int32, np.int64]),
)
def test_running_totals_of_whole_numbers_are_numpys_cumsum(values, dtype):
    from lsyspipe.drawing.branches import running_total

    array = np.asarray(values, dtype=np.uint8)
    expected = np.cumsum(array, dtype=dtype)  # bytes wrap around modulo 256
    assert np.array_equal(running_total(array, dtype), expected)
    assert running_total(array, dtype).dtype == dtype
