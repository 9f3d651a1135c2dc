from collections import Counter

import pytest
from hypothesis import given
from hypothesis import strategies as st

from lsyspipe.rewriting import rewrite
from lsyspipe.rewriting.growth import symbol_counts, word_length
from lsyspipe.rewriting.rewrite import expand, expand_word

from ..reference import expand_naive, expand_stochastic_naive
from ..strategies import rule_sets, specs, words


@given(words(), rule_sets(), st.integers(0, 4), st.integers(0, 3))
def test_expansion_composes(word, rules, n, m):
    once = expand_word(word.encode(), rules, n + m)
    twice = expand_word(expand_word(word.encode(), rules, n), rules, m)
    assert once == twice


@given(words(), rule_sets())
def test_expand_zero_is_identity(word, rules):
    assert expand_word(word.encode(), rules, 0) == word.encode()


@given(words(), rule_sets(), st.integers(0, 5))
def test_expansion_equals_the_character_loop(word, rules, n):
    assert expand_word(word.encode(), rules, n).decode() == expand_naive(word, rules, n)


@given(specs(), st.integers(0, 5))
def test_counts_from_growth_matrix_equal_counts_of_the_word(spec, n):
    word = expand(spec, n).decode()
    predicted = {s: c for s, c in symbol_counts(spec, n).items() if c}
    assert predicted == dict(Counter(word))


@given(specs(stochastic=True), st.integers(0, 5))
def test_stochastic_word_length_is_within_the_growth_bound(spec, n):
    assert len(expand(spec, n)) <= word_length(spec, n)


@given(specs(stochastic=True), st.integers(0, 4))
def test_same_seed_same_word(spec, n):
    assert expand(spec, n) == expand(spec, n)


@given(specs(stochastic=True), st.integers(0, 4), st.integers(1, 40))
def test_stochastic_words_follow_the_documented_choice_rule_by_markers_and_by_index(spec, n, piece):
    """Both ways of laying out a stochastic word give the reference's word, symbol by
    symbol: the marker bytes (at most 128 choices in all), whatever the size of the pieces
    they rewrite at once, and the pool's indices."""
    axiom = expand(spec, 0)
    rules = {s: (r.successors, r.weights) for s, r in spec.rules.items()}
    expected = expand_stochastic_naive(axiom.decode(), rules, n, spec.seed)
    assert rewrite._by_index(axiom, spec.rules, n, spec.seed).decode() == expected
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(rewrite, "PIECE", piece)
        assert rewrite._by_markers(axiom, spec.rules, n, spec.seed).decode() == expected
