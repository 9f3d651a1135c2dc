import numpy as np
import pytest

from lsyspipe.drawing.branches import stretch_sums
from lsyspipe.drawing.drawer import interpret
from lsyspipe.drawing.turtle import program_for, run
from lsyspipe.errors import InterpretError
from lsyspipe.rewriting.rewrite import expand
from lsyspipe.spec import loads

from ..reference import turtle_naive

SQUARE = loads("name: sq\naxiom: F+F+F+F\nrules: {}\nangle: 90")
TREE = loads(
    'name: t\naxiom: "0"\nrules: {"1": "11", "0": "1[0]0"}\nangle: 45\nheading: 90\n'
    'actions: {"0": [draw, leaf], "1": draw, "[": [push, left], "]": [pop, right]}'
)
PLANT = loads("name: p\naxiom: X\nrules: {X: 'F+[[X]-X]-F[-FX]+X', F: FF}\nangle: 25\nheading: 65")


def test_square_closes_exactly():
    geometry = interpret(SQUARE, b"F+F+F+F", 0)
    assert geometry.segment_count == 4
    assert geometry.end == (0.0, 0.0)
    np.testing.assert_array_equal(geometry.segments[1], [[1, 0], [1, 1]])


def test_heading_is_counterclockwise_from_x_in_y_up_coordinates():
    geometry = interpret(SQUARE, b"+F", 0)
    np.testing.assert_array_equal(geometry.segments[0], [[0, 0], [0, 1]])


def test_move_draws_nothing_and_reverse_turns_around():
    geometry = interpret(SQUARE, b"Ff|F", 0)
    assert geometry.segment_count == 2
    np.testing.assert_array_equal(geometry.segments[1], [[2, 0], [1, 0]])


def test_binary_tree_branches_and_leaves_by_hand():
    geometry = interpret(TREE, expand(TREE, 1), 1)  # 1[0]0
    r = np.sqrt(0.5)
    np.testing.assert_allclose(
        geometry.segments,
        [[[0, 0], [0, 1]], [[0, 1], [-r, 1 + r]], [[0, 1], [r, 1 + r]]],
        atol=1e-15,
    )
    np.testing.assert_allclose(geometry.leaves, [[-r, 1 + r], [r, 1 + r]], atol=1e-15)


@pytest.mark.parametrize("n", [0, 1, 3, 5])
def test_bracketed_plant_matches_the_reference_turtle(n):
    word = expand(PLANT, n)
    geometry = interpret(PLANT, word, n)
    segments, _ = turtle_naive(PLANT, word.decode(), PLANT.step_at(n))
    assert geometry.segment_count == len(segments)
    np.testing.assert_allclose(
        geometry.segments.reshape(-1, 2), np.asarray(segments).reshape(-1, 2), atol=1e-9
    )


def test_pop_on_an_empty_stack_says_where():
    with pytest.raises(InterpretError, match=r"'\]' at position 3 of the word pops an empty"):
        interpret(SQUARE, b"F+]F", 0)


def test_unclosed_push_says_where():
    with pytest.raises(InterpretError, match=r"'\[' at position 2 of the word is never closed"):
        interpret(SQUARE, b"F[F[F]F", 0)


def test_word_that_draws_nothing_gives_empty_geometry():
    geometry = interpret(SQUARE, b"AB+", 0)
    assert geometry.is_empty and geometry.bounds() is None and geometry.end_heading == 90


def test_custom_turn_action():
    spec = loads("name: c\naxiom: FlF\nrules: {}\nactions: {l: {turn: 85}}")
    geometry = interpret(spec, b"FlF", 0)
    end = geometry.segments[1, 1]
    np.testing.assert_allclose(end, [1 + np.cos(np.radians(85)), np.sin(np.radians(85))])


def test_a_long_bracketed_word_keeps_its_digits():
    # 1.6 million symbols: branch sums taken as differences of long float running sums lost
    # about 1e-9 of the drawing's size here; in whole quanta they are exact.
    word = expand(PLANT, 9)
    geometry = interpret(PLANT, word, 9)
    segments, _ = turtle_naive(PLANT, word.decode(), PLANT.step_at(9))
    worst = np.abs(geometry.segments - np.asarray(segments)).max()
    assert worst < 1e-10 * geometry.bounds().size


def test_stretch_sums_with_empty_stretches_anywhere():
    values = np.array([1.0, 2.0, 3.0, 4.0])
    assert stretch_sums(values, np.array([0, 2, 2, 4, 4])).tolist() == [0, 3, 0, 7, 0]
    assert stretch_sums(values, np.array([1, 4]), np.array([1, 3])).tolist() == [0, 4]
    assert stretch_sums(values, np.array([0, 0])).tolist() == [0, 0]
    assert stretch_sums(values, np.zeros(0, dtype=np.int64)).size == 0


def test_branches_that_only_turn_and_move_are_dropped_and_errors_keep_their_positions():
    spec = loads("name: i\naxiom: F\nrules: {}\nangle: 90")
    word = b"F[+][-f][[+]]F"
    geometry = interpret(spec, word, 0)
    np.testing.assert_allclose(geometry.segments, [[[0, 0], [1, 0]], [[1, 0], [2, 0]]])
    with pytest.raises(InterpretError, match=r"'\]' at position 15 of the word pops an empty"):
        interpret(spec, word + b"]", 0)
    with pytest.raises(InterpretError, match=r"'\[' at position 15 of the word is never closed"):
        interpret(spec, word + b"[F", 0)


def test_a_word_run_in_pieces_says_where_its_brackets_go_wrong():
    program = program_for(SQUARE)
    word = b"F[+F]" * 20  # 100 symbols, in pieces of 7; the [ at 7 is left open below
    with pytest.raises(InterpretError, match=r"'\]' at position 101 of the word pops an empty"):
        run(program, word + b"]F", 1.0, piece=7)
    with pytest.raises(InterpretError, match=r"'\[' at position 7 of the word is never closed"):
        run(program, word[:8] + b"[" + word[8:], 1.0, piece=7)
    whole = run(program, word, 1.0)
    pieces = run(program, word, 1.0, piece=7)
    np.testing.assert_allclose(pieces.segments, whole.segments, atol=1e-12)
