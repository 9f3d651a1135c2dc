from lsyspipe.growth import alphabet, growth_matrix, max_word_length, symbol_counts, word_length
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
