"""Modules, predecessors and ABOP's context matching, on words whose answers are derived by
hand in the comments."""

import pytest

from lsyspipe.errors import ExpressionError
from lsyspipe.spec.modules import (
    Neighbours,
    Pattern,
    match_left,
    match_right,
    parse_modules,
    parse_predecessor,
)


def pattern(symbols):
    return tuple(Pattern(s) for s in symbols)


def left_of(word, i, context, ignore=""):
    found = match_left(Neighbours.of(word, ignore), i, pattern(context))
    return None if found is None else [word[j] for j in reversed(found)]


def right_of(word, i, context, ignore=""):
    found = match_right(Neighbours.of(word, ignore), i, pattern(context))
    return None if found is None else [word[j] for j in found]


# ABOP p. 32: the production BC < S > G[H]M applies to S in this word.
ABOP = "ABC[DE][SG[HI[JK]L]MNO]"


def test_abop_example_left_context_skips_a_finished_branch_and_leaves_its_own():
    # Left of S: the [ S is in is stepped out of, [DE] is a finished branch: C, then B.
    assert left_of(ABOP, ABOP.index("S"), "BC") == ["B", "C"]
    assert left_of(ABOP, ABOP.index("S"), "EC") is None  # E is inside the finished branch


def test_abop_example_right_context_enters_a_named_branch_and_skips_the_rest_of_it():
    # Right of S: G, then the branch [HI[JK]L] entered for its H, the rest of it skipped, M.
    assert right_of(ABOP, ABOP.index("S"), "G[H]M") == ["G", "H", "M"]
    assert right_of(ABOP, ABOP.index("S"), "GM") == ["G", "M"]  # the branch is skipped whole
    assert right_of(ABOP, ABOP.index("S"), "GH") is None  # H is in a branch not named


def test_right_context_never_leaves_the_current_branch():
    # In A[B]C the right neighbour of B would be past its ], so there is none.
    assert right_of("A[B]C", 2, "C") is None
    assert right_of("A[B]C", 0, "C") == ["C"]  # A's right skips the side branch [B]


def test_left_context_of_a_branch_is_the_symbol_before_it():
    assert left_of("A[B]C", 2, "A") == ["A"]
    assert left_of("A[B]C", 4, "A") == ["A"]  # C's left skips back over [B]


def test_ignored_symbols_are_passed_over_both_ways():
    word = "1F+F0-F1"
    assert left_of(word, 4, "1", ignore="F+-") == ["1"]
    assert right_of(word, 4, "1", ignore="F+-") == ["1"]
    assert left_of(word, 4, "1") is None  # without ignore the left neighbour is F


def test_a_context_at_the_ends_of_the_word_does_not_match():
    assert left_of("AB", 0, "B") is None
    assert right_of("AB", 1, "A") is None


def test_modules_are_symbols_with_argument_texts():
    assert parse_modules("F(l * 2, w) [ +(25) ]") == [
        ("F", ["l * 2", "w"]),
        ("[", []),
        ("+", ["25"]),
        ("]", []),
    ]
    assert parse_modules("A(f(g(1)), 2)") == [("A", ["f(g(1))", "2"])]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("F(l", "never closed"),
        ("(l)", "follows no symbol"),
        ("F(1,)", "empty argument"),
    ],
)
def test_malformed_modules_say_what_is_wrong(text, message):
    with pytest.raises(ExpressionError, match=message):
        parse_modules(text)


def test_a_predecessor_has_contexts_parameters_and_a_condition():
    production = parse_predecessor("B(a) < A(l, w) > C(c) : l < a && w > c", parametric=True)
    assert production.left == (Pattern("B", ("a",)),)
    assert production.strict == Pattern("A", ("l", "w"))
    assert production.right == (Pattern("C", ("c",)),)
    assert production.variables == ("a", "l", "w", "c")
    assert production.condition is not None
    assert production.condition(2.0, 1.0, 3.0, 2.0) is True
    assert production.condition(2.0, 3.0, 3.0, 2.0) is False


def test_star_means_any_context():
    production = parse_predecessor("* < + > *", parametric=False)
    assert not production.has_context
    assert production.strict.symbol == "+"


def test_a_lone_angle_bracket_is_a_symbol():
    assert parse_predecessor("<", parametric=False).strict.symbol == "<"


@pytest.mark.parametrize(
    ("key", "message"),
    [
        ("A<BC", "must be one module"),
        ("A>B<C", "write contexts as"),
        ("[A<B", "cannot hold brackets"),
        ("A>B]C", "cannot leave its own branch"),
    ],
)
def test_malformed_predecessors_say_what_is_wrong(key, message):
    with pytest.raises(ExpressionError, match=message):
        parse_predecessor(key, parametric=False)
