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
from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from typing import TypeVar

from ..errors import Advice, ExpansionLimitError
from ..spec.model import Spec

__all__ = [
    "MAX_ITERATIONS",
    "alphabet",
    "effective_depth",
    "expected_counts",
    "fixed_point",
    "growth_matrix",
    "growth_rate",
    "max_word_length",
    "reachable_from",
    "symbol_counts",
    "word_length",
]

Matrix = list[list[int]]
T = TypeVar("T")

#: The most iterations any stage runs; a word that stops changing stops there, for any n.
MAX_ITERATIONS = 10_000


def alphabet(spec: Spec, reachable: bool = False) -> tuple[str, ...]:
    """Every symbol of the axiom and of the rules, sorted; with ``reachable``, only those
    that the axiom can rewrite to."""
    if reachable:
        successors = {s: "".join(rule.successors) for s, rule in spec.rules.items()}
        return tuple(sorted(reachable_from(spec.axiom, successors)))
    symbols = set(spec.axiom) | set(spec.rules)
    for rule in spec.rules.values():
        for successor in rule.successors:
            symbols |= set(successor)
    return tuple(sorted(symbols))


def reachable_from(start: Iterable[T], successors: Mapping[T, Iterable[T]]) -> set[T]:
    """The symbols that ``start`` rewrites to in any number of steps, ``start`` included:
    the rules of the others are never used, so nothing need expand them."""
    found, frontier = set(start), list(start)
    while frontier:
        for c in successors.get(frontier.pop(), ()):
            if c not in found:
                found.add(c)
                frontier.append(c)
    return found


def growth_matrix(spec: Spec, bound: str = "upper") -> tuple[tuple[str, ...], Matrix]:
    """The alphabet and ``M`` with ``M[i][j]`` = occurrences of symbol j in the successor of i.

    A symbol without a rule maps to itself. For a stochastic rule each entry is the largest
    over its successors (``bound="upper"``) or the smallest (``"lower"``), so the counts it
    gives bound every outcome.
    """
    pick = max if bound == "upper" else min
    symbols = alphabet(spec)
    index = {s: i for i, s in enumerate(symbols)}
    matrix = [[0] * len(symbols) for _ in symbols]
    for s in symbols:
        rule = spec.rules.get(s)
        row = matrix[index[s]]
        if rule is None:
            row[index[s]] = 1
            continue
        tallies = [Counter(successor) for successor in rule.successors]
        for t in {t for tally in tallies for t in tally}:
            row[index[t]] = pick(tally[t] for tally in tallies)
    return symbols, matrix


def symbol_counts(spec: Spec, n: int, bound: str = "upper") -> dict[str, int]:
    """Exact count of each symbol after ``n`` iterations (a bound if stochastic)."""
    symbols, matrix = growth_matrix(spec, bound)
    # Only the symbols the axiom reaches: a rule it never uses (B: BBB) would grow its
    # entries of the matrix's powers to 3^n, and count nothing.
    reached = set(alphabet(spec, reachable=True))
    keep = [i for i, s in enumerate(symbols) if s in reached]
    vector = [_axiom_vector(spec, symbols)[i] for i in keep]
    power = _matrix_power([[matrix[i][j] for j in keep] for i in keep], n)
    counts = dict.fromkeys(symbols, 0)
    counts.update(zip((symbols[i] for i in keep), _vector_times(vector, power), strict=True))
    return counts


def word_length(spec: Spec, n: int) -> int:
    """Exact length of the word after ``n`` iterations (an upper bound if stochastic)."""
    return sum(symbol_counts(spec, n).values())


def expected_counts(spec: Spec, n: int) -> dict[str, Fraction]:
    """Expected count of each symbol after ``n`` iterations of a stochastic spec.

    Each occurrence chooses independently, so expectations multiply like counts: the matrix
    of expected successor counts, to the power n. Exact Fractions of the stated weights.
    """
    symbols = alphabet(spec)
    index = {s: i for i, s in enumerate(symbols)}
    matrix = [[Fraction(0)] * len(symbols) for _ in symbols]
    for s in symbols:
        rule = spec.rules.get(s)
        if rule is None:
            matrix[index[s]][index[s]] = Fraction(1)
            continue
        weights = [Fraction(repr(w)) for w in rule.weights]  # the decimal as written
        total = sum(weights)
        for successor, weight in zip(rule.successors, weights, strict=True):
            for t, count in Counter(successor).items():
                matrix[index[s]][index[t]] += weight / total * count
    vector: list[Fraction] = [Fraction(c) for c in _axiom_vector(spec, symbols)]
    for _ in range(n):
        vector = [
            sum((vector[i] * matrix[i][j] for i in range(len(symbols))), Fraction(0))
            for j in range(len(symbols))
        ]
    return dict(zip(symbols, vector, strict=True))


def growth_rate(spec: Spec) -> Fraction | float:
    """The asymptotic ratio of consecutive word lengths: the dominant eigenvalue of the growth
    matrix over the symbols reachable from the axiom (for stochastic rules, of the upper-bound
    matrix). Exact when it is an integer (the only rational eigenvalues an integer matrix can
    have), else a float.

    >>> from lsyspipe.spec import loads
    >>> growth_rate(loads("name: k\\naxiom: F\\nrules: {F: F+F--F+F}"))
    Fraction(4, 1)
    """
    symbols, matrix = growth_matrix(spec)
    reached = set(alphabet(spec, reachable=True))
    reachable = [i for i, s in enumerate(symbols) if s in reached]
    sub = [[matrix[i][j] for j in reachable] for i in reachable]
    import numpy as np  # here only: the counts are Python's integers, validate needs no numpy

    value = float(max(abs(np.linalg.eigvals(np.asarray(sub, dtype=np.float64)))))
    guess = round(value)
    if guess and abs(value - guess) < 1e-9 and _is_eigenvalue(sub, guess):
        return Fraction(guess)
    return value


def _is_eigenvalue(matrix: Matrix, value: int) -> bool:
    """Whether det(M - value I) == 0, by exact Gaussian elimination over Fractions."""
    size = len(matrix)
    rows = [
        [Fraction(matrix[i][j] - (value if i == j else 0)) for j in range(size)]
        for i in range(size)
    ]
    for col in range(size):
        pivot = next((r for r in range(col, size) if rows[r][col] != 0), None)
        if pivot is None:
            return True
        rows[col], rows[pivot] = rows[pivot], rows[col]
        for r in range(col + 1, size):
            factor = rows[r][col] / rows[col][col]
            rows[r] = [a - factor * b for a, b in zip(rows[r], rows[col], strict=True)]
    return False


def max_word_length(
    spec: Spec, n: int, stop_above: int | None = None, bound: str = "upper"
) -> tuple[int, int]:
    """The longest word over iterations ``0..n`` and the iteration where it occurs (for a
    stochastic spec, of the words its ``bound`` of the growth matrix gives).

    With ``stop_above``, stops at the first iteration whose length exceeds it, so a budget
    check costs a few integer products, however large ``n``.
    """
    symbols, matrix = growth_matrix(spec, bound)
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


def fixed_point(spec: Spec) -> int | None:
    """The first iteration from which the word of a deterministic context-free spec no
    longer changes, found from which symbols it holds: once every symbol it holds is
    rewritten to itself (or has no rule), rewriting changes nothing. None if that never
    happens (or the spec is stochastic, or has context or parameters)."""
    if not spec.predictable:
        return None
    rules = {s: r.successors[0] for s, r in spec.rules.items()}
    stable = {s for s, successor in rules.items() if successor == s}
    held, seen = frozenset(spec.axiom), set()
    for k in range(MAX_ITERATIONS + 1):
        if all(s in stable or s not in rules for s in held):
            return k
        if held in seen:  # the symbols held come round again: never fixed
            return None
        seen.add(held)
        held = frozenset("".join(rules.get(s, s) for s in held))
    return None


def effective_depth(spec: Spec, n: int) -> int:
    """The iteration whose word is that of iteration ``n``: ``n`` itself, or the fixed point
    if the word stops changing before; refused past :data:`MAX_ITERATIONS` otherwise."""
    fixed = fixed_point(spec)
    if fixed is not None and fixed < n:
        return fixed
    if n > MAX_ITERATIONS:
        raise ExpansionLimitError(
            f"{spec.name}: n={n:,} is over the limit of {MAX_ITERATIONS:,} iterations (its "
            "word changes at every one)",
            predicted=n,
            budget=MAX_ITERATIONS,
            advice=Advice("n"),
        )
    return n
