from dataclasses import replace

import pytest

from lsyspipe.errors import ExpansionLimitError, ExpressionError, SpecValidationError
from lsyspipe.limits import Limits
from lsyspipe.pipeline import word_pieces
from lsyspipe.rewriting import rewrite
from lsyspipe.rewriting.budget import check_budget
from lsyspipe.rewriting.growth import max_word_length
from lsyspipe.rewriting.rewrite import expand, expand_chunks, expand_word, iterate
from lsyspipe.spec import loads

from ..conftest import SPECS
from ..reference import expand_naive, expand_stochastic_naive

DRAGON = loads("name: d\naxiom: FX\nrules: {X: X+YF+, Y: -FX-Y}")
KOCH = loads("name: k\naxiom: F\nrules: {F: F+F--F+F}")
STOCHASTIC = loads(
    "name: s\naxiom: F\nseed: 3\nrules:\n  F:\n    - {successor: 'F[+F]F', weight: 1}\n"
    "    - {successor: 'F[-F]F', weight: 1}\n    - {successor: 'FF', weight: 2}\n"
)


def test_dragon_words_match_the_character_loop():
    rules = {"X": "X+YF+", "Y": "-FX-Y"}
    for n in range(9):
        assert expand(DRAGON, n).decode() == expand_naive("FX", rules, n)


def test_erasing_rules_and_constants():
    # A is erased, x has no rule: AxB -> xAB -> xAB
    assert expand_word(b"AxB", {"A": "", "B": "AB"}, 1) == b"xAB"
    assert expand_word(b"AxB", {"A": "", "B": "AB"}, 2) == b"xAB"


def test_expand_zero_is_the_axiom():
    assert expand(KOCH, 0) == b"F"


def test_koch_at_thirty_is_refused_with_its_predicted_size():
    with pytest.raises(ExpansionLimitError) as caught:
        expand(KOCH, 30)
    predicted = (7 * 4**30 - 4) // 3
    assert caught.value.predicted == predicted
    assert f"{predicted:,}" in str(caught.value)
    assert "200,000,000" in str(caught.value)


def test_budget_is_settable():
    assert check_budget(KOCH, 3, limits=Limits(max_symbols=148)) == 148
    with pytest.raises(ExpansionLimitError):
        check_budget(KOCH, 3, limits=Limits(max_symbols=147))


def test_stochastic_words_depend_on_the_seed_only():
    first = expand(STOCHASTIC, 6)
    assert expand(STOCHASTIC, 6) == first
    other = loads(
        "name: s\naxiom: F\nseed: 4\nrules:\n  F:\n    - {successor: 'F[+F]F', weight: 1}\n"
        "    - {successor: 'F[-F]F', weight: 1}\n    - {successor: 'FF', weight: 2}\n"
    )
    assert expand(other, 6) != first


def test_stochastic_words_follow_the_documented_choice_rule():
    for seed in (0, 1, 3, 2**64 - 1):
        spec = loads(STOCHASTIC_TEXT.format(seed=seed))
        rule = spec.rules["F"]
        assert expand(spec, 5).decode() == expand_stochastic_naive(
            "F", {"F": (rule.successors, rule.weights)}, 5, seed
        )


def test_a_spec_of_more_choices_than_marker_bytes_follows_the_same_rule():
    choices = "".join(
        f"    - {{successor: 'F{'+' * (i % 7)}F', weight: {1 + i % 5}}}\n" for i in range(200)
    )
    spec = loads(f"name: many\naxiom: F\nseed: 9\nrules:\n  F:\n{choices}")
    rule = spec.rules["F"]
    assert len(rule.successors) == 200 > rewrite.MARKERS  # laid out by the pool's indices
    assert expand(spec, 3).decode() == expand_stochastic_naive(
        "F", {"F": (rule.successors, rule.weights)}, 3, 9
    )


def test_stochastic_word_is_pinned_across_machines_and_versions():
    # The choice rule is part of the format: a change here changes every stochastic picture.
    assert expand(STOCHASTIC, 3) == b"F[+F]F[+F[-F]F]FF[-FF[-FF]FF]F[-F]F[+F[+F]F]F[+F]F"


def test_stochastic_choices_follow_the_weights():
    word = expand(STOCHASTIC, 1)
    spec = loads(STOCHASTIC_TEXT.format(seed=0))  # loaded once: only the seed changes
    choices = [expand(replace(spec, seed=s), 1) for s in range(3000)]
    share = sum(w == b"FF" for w in choices) / len(choices)
    assert word in (b"F[+F]F", b"F[-F]F", b"FF")
    assert share == pytest.approx(0.5, abs=0.04)


STOCHASTIC_TEXT = (
    "name: s\naxiom: F\nseed: {seed}\nrules:\n  F:\n    - {{successor: 'F[+F]F', weight: 1}}\n"
    "    - {{successor: 'F[-F]F', weight: 1}}\n    - {{successor: 'FF', weight: 2}}\n"
)


def test_iterate_gives_every_depth_in_order():
    assert list(iterate(KOCH, 2)) == [expand(KOCH, n) for n in range(3)]


@pytest.mark.parametrize("chunk", [1, 3, 50, 10_000])
def test_chunks_join_to_the_word_and_stay_near_their_size(chunk):
    word = expand(DRAGON, 12)
    pieces = list(expand_chunks(DRAGON, 12, chunk))
    assert b"".join(pieces) == word
    assert all(len(p) < 2 * chunk for p in pieces)
    assert all(len(p) >= chunk for p in pieces[:-1])


def test_chunks_of_an_erasing_system_and_of_the_axiom():
    erasing = loads("name: e\naxiom: AB\nrules: {A: AAB, B: ''}")
    assert b"".join(expand_chunks(erasing, 6, 4)) == expand(erasing, 6)
    assert list(expand_chunks(erasing, 0, 4)) == [b"AB"]


def test_chunks_are_refused_for_stochastic_rules_and_their_word_over_the_budget_before_any():
    with pytest.raises(ValueError, match="deterministic context-free"):
        next(expand_chunks(STOCHASTIC, 3))
    with pytest.raises(ExpansionLimitError):  # the pieces' budget is checked by their caller
        next(word_pieces(DRAGON, 40, limits=Limits(max_symbols=10**9)))


# --- context-sensitive and parametric rules --------------------------------------------

HOGEWEG_B = """name: b
axiom: F1F1F1
ignore: "+-F"
rules:
  "0<0>0": "1"
  "0<0>1": "1[-F1F1]"
  "0<1>0": "1"
  "0<1>1": "1"
  "1<0>0": "0"
  "1<0>1": "1F1"
  "1<1>0": "1"
  "1<1>1": "0"
  "*<+>*": "-"
  "*<->*": "+"
"""


def test_hogeweg_hesper_b_by_hand():
    spec = loads(HOGEWEG_B)
    # n=1: the middle 1 has 1 on both sides (F ignored): 1<1>1 -> 0; the outer ones lack a
    # neighbour on one side and stay.
    # n=2: 1<0>1 -> 1F1.  n=3: in F1F1F1F1 the two inner 1s have 1 both sides -> 0.
    # n=4: F1F0F0F1: the first 0 has 1<0>0 -> 0, the second 0<0>1 -> 1[-F1F1].
    expected = ["F1F1F1", "F1F0F1", "F1F1F1F1", "F1F0F0F1", "F1F0F1[-F1F1]F1"]
    assert [expand(spec, n).decode() for n in range(5)] == expected


def test_a_context_rule_wins_over_a_context_free_one():
    spec = loads("name: c\naxiom: ABA\nrules:\n  B: X\n  A<B: Y\n  C: Z\n")
    assert expand(spec, 1) == b"AYA"
    alone = loads("name: c\naxiom: CB\nrules:\n  B: X\n  A<B: Y\n")
    assert expand(alone, 1) == b"CX"  # the context fails: the context-free rule applies


def test_two_rules_that_can_match_the_same_module_are_refused():
    with pytest.raises(
        SpecValidationError, match="applies wherever the rule 'A<B' \\(line 4\\) does"
    ):
        loads("name: c\naxiom: AB\nrules:\n  A<B: X\n  A<B>C: Y\n")


def test_parametric_rules_from_the_issue():
    spec = loads(
        "name: p\naxiom: A(1, 10)\nrules:\n"
        '  "A(l, w) : l < 8": F(l) [ +(25) A(l * 2, w * 0.5) ] [ -(25) A(l * 2, w * 0.5) ]\n'
    )
    once = expand(spec, 1)
    assert once.symbols == "F[+A][-A]"
    assert once.args == ((1.0,), (), (25.0,), (2.0, 5.0), (), (), (25.0,), (2.0, 5.0), ())
    # l doubles: 1, 2, 4, 8; at l = 8 the condition fails and growth stops.
    assert expand(spec, 3).symbols.count("A") == 8
    assert expand(spec, 4) == expand(spec, 3)


def test_conditions_choose_between_rules_in_file_order():
    spec = loads(
        'name: p\naxiom: A(0)\nrules:\n  "A(x) : x < 2": A(x + 1)\n  "A(x) : x >= 2": B(x)\n'
    )
    assert [expand(spec, n).text() for n in range(4)] == ["A(0)", "A(1)", "A(2)", "B(2)"]


def test_a_module_matches_only_a_pattern_with_as_many_parameters():
    spec = loads('name: p\naxiom: A(1) A(1, 2) A\nrules:\n  "A(x)": B(x)\n')
    assert expand(spec, 1).text() == "B(1)A(1,2)A"


def test_parametric_context_binds_the_neighbours_parameters():
    spec = loads('name: p\naxiom: B(3) A(1) C(5)\nrules:\n  "B(b) < A(a) > C(c)": A(a + b * c)\n')
    assert expand(spec, 1).text() == "B(3)A(16)C(5)"


def test_a_parametric_word_over_the_budget_is_refused_before_it_is_made():
    spec = loads('name: p\naxiom: A(1)\nrules:\n  "A(x)": A(x) A(x)\n')
    expand(spec, 10, limits=Limits(max_symbols=1024))
    with pytest.raises(ExpansionLimitError, match="could have up to 2,048 symbols"):
        expand(spec, 11, limits=Limits(max_symbols=1024))


def test_a_bad_argument_value_is_a_clear_error():
    spec = loads('name: p\naxiom: A(0)\nrules:\n  "A(x)": A(1 / x)\n')
    with pytest.raises(ExpressionError, match="division by zero in '1 / x'"):
        expand(spec, 1)


def test_iterate_gives_the_words_of_expand_for_context_and_parameters():
    for text in (
        HOGEWEG_B,
        'name: p\naxiom: A(1)\nrules:\n  "A(x)": F(x) [ +A(x / 2) ] A(x / 2)\n',
    ):
        spec = loads(text)
        assert list(iterate(spec, 6)) == [expand(spec, n) for n in range(7)]


def test_a_stochastic_word_is_sized_by_its_shortest_words_and_held_to_the_limit_as_made():
    from lsyspipe.spec import load_spec

    plant = load_spec(SPECS / "stochastic-plant.yaml")
    word = expand(plant, 12)  # 9.5 million symbols, where its longest words would be 610 million
    assert len(word) == len(expand(plant, 12, limits=Limits(max_symbols=10**10)))
    least = max_word_length(plant, 12, bound="lower")[0]
    assert least < len(word) < 200_000_000
    with pytest.raises(ExpansionLimitError) as made:  # refused the moment it passes
        expand(plant, 12, limits=Limits(max_symbols=least + (len(word) - least) // 2))
    assert "the word at n=12 reached" in str(made.value) and "as its choices made it" in str(
        made.value
    )
    assert made.value.advice.raised == ("max_symbols",)
    with pytest.raises(ExpansionLimitError, match=r"would have at least .* shortest choices"):
        expand(plant, 12, limits=Limits(max_symbols=least - 1))  # surely over: up front
