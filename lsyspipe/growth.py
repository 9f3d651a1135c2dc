"""Growth analysis: exact symbol counts after n iterations, without expanding the word.

For a context-free L-system the growth (substitution) matrix ``M[a][b]``, the number of ``b``
in the successor of ``a``, carries everything about sizes: the counts after n iterations are
the axiom's counts times ``M^n``. Computed in Python integers, so they are exact for any n.
For stochastic rules the entry-wise maximum over a symbol's successors gives an upper bound.

>>> from lsyspipe.spec import loads
>>> koch = loads("name: k\\naxiom: F\\nrules: {F: F+F--F+F}")
>>> symbol_counts(koch, 3)["F"]
64
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from .spec import Spec

__all__ = ["alphabet", "growth_matrix", "max_word_length", "symbol_counts", "word_length"]

Matrix = list[list[int]]


def alphabet(spec: Spec) -> tuple[str, ...]:
    """Every symbol of the axiom and of the rules, sorted."""
    symbols = set(spec.axiom) | set(spec.rules)
    for rule in spec.rules.values():
        for successor in rule.successors:
            symbols |= set(successor)
    return tuple(sorted(symbols))


def growth_matrix(spec: Spec) -> tuple[tuple[str, ...], Matrix]:
    """The alphabet and ``M`` with ``M[i][j]`` = occurrences of symbol j in the successor of i.

    A symbol without a rule maps to itself; for a stochastic rule each entry is the largest
    over its successors, so the counts it gives are upper bounds.
    """
    symbols = alphabet(spec)
    index = {s: i for i, s in enumerate(symbols)}
    matrix = [[0] * len(symbols) for _ in symbols]
    for s in symbols:
        rule = spec.rules.get(s)
        row = matrix[index[s]]
        if rule is None:
            row[index[s]] = 1
            continue
        for successor in rule.successors:
            for t, count in Counter(successor).items():
                row[index[t]] = max(row[index[t]], count)
    return symbols, matrix


def symbol_counts(spec: Spec, n: int) -> dict[str, int]:
    """Exact count of each symbol after ``n`` iterations (an upper bound if stochastic)."""
    symbols, matrix = growth_matrix(spec)
    vector = _axiom_vector(spec, symbols)
    power = _matrix_power(matrix, n)
    counts = _vector_times(vector, power)
    return dict(zip(symbols, counts, strict=True))


def word_length(spec: Spec, n: int) -> int:
    """Exact length of the word after ``n`` iterations (an upper bound if stochastic)."""
    return sum(symbol_counts(spec, n).values())


def max_word_length(spec: Spec, n: int, stop_above: int | None = None) -> tuple[int, int]:
    """The longest word over iterations ``0..n`` and the iteration where it occurs.

    With ``stop_above``, stops at the first iteration whose length exceeds it, so a budget
    check costs a few integer products, however large ``n``.
    """
    symbols, matrix = growth_matrix(spec)
    vector = _axiom_vector(spec, symbols)
    longest, where = sum(vector), 0
    for k in range(1, n + 1):
        vector = _vector_times(vector, matrix)
        length = sum(vector)
        if length > longest:
            longest, where = length, k
        if stop_above is not None and length > stop_above:
            break
    return longest, where


def _axiom_vector(spec: Spec, symbols: Sequence[str]) -> list[int]:
    counts = Counter(spec.axiom)
    return [counts[s] for s in symbols]


def _vector_times(vector: Sequence[int], matrix: Matrix) -> list[int]:
    size = len(vector)
    return [sum(vector[i] * matrix[i][j] for i in range(size) if vector[i]) for j in range(size)]


def _matrix_times(a: Matrix, b: Matrix) -> Matrix:
    return [_vector_times(row, b) for row in a]


def _matrix_power(matrix: Matrix, n: int) -> Matrix:
    """``matrix**n`` by repeated squaring, in exact integers."""
    size = len(matrix)
    result = [[int(i == j) for j in range(size)] for i in range(size)]
    base = matrix
    while n:
        if n & 1:
            result = _matrix_times(result, base)
        n >>= 1
        if n:
            base = _matrix_times(base, base)
    return result
