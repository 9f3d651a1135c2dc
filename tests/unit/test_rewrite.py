import pytest

from lsyspipe.errors import ExpansionLimitError
from lsyspipe.rewrite import check_budget, expand, expand_chunks, expand_word, iterate
from lsyspipe.spec import loads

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
    assert check_budget(KOCH, 3, max_symbols=148) == 148
    with pytest.raises(ExpansionLimitError):
        check_budget(KOCH, 3, max_symbols=147)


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


def test_stochastic_word_is_pinned_across_machines_and_versions():
    # The choice rule is part of the format: a change here changes every stochastic picture.
    assert expand(STOCHASTIC, 3) == b"F[+F]F[+F[-F]F]FF[-FF[-FF]FF]F[-F]F[+F[+F]F]F[+F]F"


def test_stochastic_choices_follow_the_weights():
    word = expand(STOCHASTIC, 1)
    choices = [expand(loads(STOCHASTIC_TEXT.format(seed=s)), 1) for s in range(3000)]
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


def test_chunks_are_refused_for_stochastic_rules_and_over_the_budget():
    with pytest.raises(ValueError, match="deterministic context-free"):
        next(expand_chunks(STOCHASTIC, 3))
    with pytest.raises(ExpansionLimitError):
        next(expand_chunks(DRAGON, 40, max_symbols=10**9))
