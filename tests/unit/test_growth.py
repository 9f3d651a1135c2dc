from lsyspipe.rewriting.growth import (
    alphabet,
    growth_matrix,
    max_word_length,
    symbol_counts,
    word_length,
)
from lsyspipe.spec import loads

ALGAE = loads("name: a\naxiom: A\nrules: {A: AB, B: A}")
KOCH = loads("name: k\naxiom: F\nrules: {F: F+F--F+F}")


def test_growth_matrix_counts_successor_symbols():
    symbols, matrix = growth_matrix(KOCH)
    assert symbols == ("+", "-", "F")
    assert matrix == [[1, 0, 0], [0, 1, 0], [2, 2, 4]]


def test_algae_lengths_are_fibonacci_numbers():
    fibonacci = [1, 2, 3, 5, 8, 13, 21, 34]
    assert [word_length(ALGAE, n) for n in range(8)] == fibonacci


def test_counts_are_exact_integers_at_large_depth():
    assert symbol_counts(KOCH, 1000)["F"] == 4**1000


def test_stochastic_matrix_bounds_every_choice():
    spec = loads(
        "name: s\naxiom: F\nrules:\n  F:\n    - {successor: FF}\n    - {successor: 'F[+F]'}\n"
    )
    assert symbol_counts(spec, 1)["F"] == 2
    assert symbol_counts(spec, 1)["+"] == 1
    assert alphabet(spec) == ("+", "F", "[", "]")


def test_max_word_length_stops_at_the_budget():
    longest, where = max_word_length(KOCH, 10**6, stop_above=1000)
    assert word_length(KOCH, 4) <= 1000 < word_length(KOCH, 5)
    assert (longest, where) == (word_length(KOCH, 5), 5)


def test_growth_rate_is_exact_for_integer_eigenvalues_and_golden_for_algae():
    from fractions import Fraction

    from lsyspipe.rewriting.growth import growth_rate

    assert growth_rate(KOCH) == Fraction(4)
    assert abs(growth_rate(ALGAE) - (1 + 5**0.5) / 2) < 1e-12


def test_growth_rate_ignores_symbols_the_axiom_never_reaches():
    from fractions import Fraction

    from lsyspipe.rewriting.growth import growth_rate

    spec = loads("name: u\naxiom: F\nrules: {F: FF, X: XXXXX}")
    assert growth_rate(spec) == Fraction(2)


def test_expected_counts_of_a_stochastic_rule_match_the_average_word():
    from fractions import Fraction

    from lsyspipe.rewriting.growth import expected_counts
    from lsyspipe.rewriting.rewrite import expand

    text = (
        "name: s\naxiom: F\nseed: {}\nrules:\n  F:\n    - {{successor: FF, weight: 3}}\n"
        "    - {{successor: F, weight: 1}}\n"
    )
    spec = loads(text.format(0))
    assert expected_counts(spec, 1)["F"] == Fraction(7, 4)
    assert expected_counts(spec, 3)["F"] == Fraction(7, 4) ** 3
    lengths = [len(expand(loads(text.format(seed)), 3)) for seed in range(400)]
    assert abs(sum(lengths) / len(lengths) - (7 / 4) ** 3) < 0.25
    assert symbol_counts(spec, 3, "lower")["F"] == 1 <= min(lengths)
    assert max(lengths) <= symbol_counts(spec, 3)["F"] == 8
