"""The budgets: what a stage would cost, known before it starts, and the refusals.

Every number here comes from the growth matrix (:mod:`~lsyspipe.rewriting.growth`) and the spec,
never
from doing the work: the longest word on the way to iteration n (exact for deterministic
rules, an upper bound for stochastic ones), the memory a drawing of it takes, the range of
its step. A refusal says what to lower: ``-n`` where the depth was given, or the line of the
spec that names it (:func:`check_iterations`). No numpy is needed to know it, so ``lsyspipe
validate`` stays light.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

from ..errors import (
    Advice,
    ExpansionLimitError,
    InterpretError,
    Problem,
    SpecError,
    SpecValidationError,
)
from ..limits import DEFAULT, Limits
from ..spec.model import Spec
from .growth import MAX_ITERATIONS, effective_depth, max_word_length, word_length

__all__ = [
    "BYTES_PER_SYMBOL",
    "MAX_COORDINATE",
    "check_budget",
    "check_depth",
    "check_iterations",
    "check_made",
    "check_memory",
    "check_spec_depths",
    "check_step",
    "deepest_within_schema",
    "most_symbols",
    "over_symbols",
]

#: Peak bytes of drawing and rendering per symbol of the longest word on the way, measured
#: with ``/usr/bin/time lsyspipe render``: the Koch curve at n = 12 (39.1 million
#: symbols) peaks at 1.0 GB, the Heighway dragon at n = 22 (16.8 million) at 0.5 GB.
BYTES_PER_SYMBOL = 32
#: The largest coordinate a drawing may reach: far beyond any picture, and far enough below
#: the floats' limit (1.8e308) that lengths, areas and squared distances stay finite.
MAX_COORDINATE = 1e100

# Past this depth a refusal names the first iteration over the budget, not the size at n.
_EXACT_REPORT_UP_TO = 10_000


def over_symbols(message: str, predicted: int, limits: Limits) -> ExpansionLimitError:
    """The refusal of a word over the limits' ``max_symbols``: ``message``, what was
    predicted (or made), and the advice (a lower depth, or a higher limit)."""
    return ExpansionLimitError(
        f"{message}, over the budget of {limits.max_symbols:,}",
        predicted=predicted,
        budget=limits.max_symbols,
        advice=Advice("n", raised=("max_symbols",)),
    )


def check_budget(spec: Spec, n: int, *, limits: Limits = DEFAULT) -> int:
    """The predicted longest word up to iteration ``n``; raise if it is over ``max_symbols``
    (or ``n`` over :data:`MAX_ITERATIONS` while the word still changes). Specs with context
    or parameters are checked as they expand instead (returns 0)."""
    if spec.general:
        if n > MAX_ITERATIONS:
            effective_depth(spec, n)
        return 0
    if spec.stochastic:
        return _check_stochastic(spec, n, limits)
    n = effective_depth(spec, n)
    max_symbols = limits.max_symbols
    longest, where = max_word_length(spec, n, stop_above=max_symbols)
    if longest <= max_symbols:
        return longest
    if n <= _EXACT_REPORT_UP_TO and word_length(spec, n) > max_symbols:
        where, longest = n, word_length(spec, n)
    raise over_symbols(
        f"{spec.name}: the word at n={where} would have {shown_count(longest)} symbols "
        "(predicted by the growth matrix)",
        longest,
        limits,
    )


def _check_stochastic(spec: Spec, n: int, limits: Limits) -> int:
    """A stochastic word is refused up front only where it is surely over the budget (its
    shortest possible words are): the limits themselves are held while the word is made
    (:func:`check_made`). The length it surely reaches."""
    max_symbols, n = limits.max_symbols, effective_depth(spec, n)
    least, where = max_word_length(spec, n, stop_above=max_symbols, bound="lower")
    if least > max_symbols:
        raise over_symbols(
            f"{spec.name}: the word at n={where} would have at least {shown_count(least)} "
            "symbols (its shortest choices, by the growth matrix)",
            least,
            limits,
        )
    return least


def check_depth(spec: Spec, n: int, *, limits: Limits = DEFAULT, drawing: bool = True) -> int:
    """Refuse to draw iteration ``n`` (or, without ``drawing``, to expand it) before any
    work where it is over a budget: symbols, memory, the range of its step; the longest
    word on the way, as :func:`check_budget` predicts it."""
    if not drawing:
        return check_budget(spec, n, limits=limits)
    check_step(spec, n)
    return check_memory(spec, n, limits=limits)


def check_requested(spec: Spec, n: int, *, limits: Limits = DEFAULT, drawing: bool = True) -> int:
    """:func:`check_depth` of a depth asked for (``-n``), before any work, the refusal
    naming the deepest depth that fits: so that a stage that makes every iteration up to
    ``n`` (an animation, a strip) never draws the first ones only to refuse a later one.
    The longest word on the way, as :func:`check_budget` predicts it."""
    try:
        return check_depth(spec, n, limits=limits, drawing=drawing)
    except (ExpansionLimitError, InterpretError) as error:
        if error.advice is not None:
            fits = deepest_fitting(spec, n, limits=limits, drawing=drawing)
            error.advice = replace(error.advice, fits=fits)
        raise


def check_iterations(spec: Spec, *, limits: Limits = DEFAULT, drawing: bool = True) -> int:
    """Refuse the spec's ``iterations`` where drawing it (or, without ``drawing``,
    expanding it) is over a budget, located where it is written (or said to be the
    default), naming the deepest that fits; the longest word on the way, as
    :func:`check_budget` predicts it."""
    return _check_named(spec, ("iterations",), spec.iterations, limits, drawing)


def check_spec_depths(spec: Spec, *, limits: Limits = DEFAULT) -> None:
    """Refuse every depth the spec itself names where drawing it is over a budget: its
    ``iterations``, and the depth of its box-dimension check (what ``validate`` reports,
    each a located problem, all of them at once)."""
    depths: list[tuple[tuple[str, ...], int]] = [(("iterations",), spec.iterations)]
    box = spec.expect.box_dimension
    if box is not None and box.iterations is not None:
        depths.append((("expect", "box_dimension", "iterations"), box.iterations))
    problems: list[Problem] = []
    for path, depth in depths:
        try:
            _check_named(spec, path, depth, limits, True)
        except SpecValidationError as error:
            problems += error.problems
    if problems:
        raise SpecValidationError(problems)


def _check_named(
    spec: Spec, path: tuple[str, ...], depth: int, limits: Limits, drawing: bool
) -> int:
    """:func:`check_depth` of a depth the spec names at ``path``, refused as a problem
    located there."""
    try:
        return check_depth(spec, depth, limits=limits, drawing=drawing)
    except (ExpansionLimitError, InterpretError) as error:
        fits = deepest_fitting(spec, depth, limits=limits, drawing=drawing)
        advice = replace(error.advice or Advice("n"), fits=fits, raised=(), other="")
        words = advice.words({"n": ".".join(path)})
        reason = f"{error.message.removeprefix(f'{spec.name}: ')}; {words}"
        if path == ("iterations",) and path not in spec.where:
            reason = f"iterations (by default {depth}): {reason}"
        raise SpecValidationError([spec.problem(path, reason)]) from None


def deepest_fitting(
    spec: Spec, depth: int, *, limits: Limits = DEFAULT, drawing: bool = True
) -> int:
    """The deepest iteration below ``depth`` within the budgets (-1 if none is): found by
    doubling from 0, then halving, so that a depth far past the budget (10^9) costs a few
    checks of small depths, not of huge ones."""

    def fits(n: int) -> bool:
        try:
            check_depth(spec, n, limits=limits, drawing=drawing)
        except (ExpansionLimitError, InterpretError):
            return False
        return True

    low, probe = -1, 0
    while probe < depth and fits(probe):
        low, probe = probe, 2 * probe + 1
    high = min(probe, depth)  # the deepest that fits is in [low, high)
    while high - low > 1:
        middle = (low + high) // 2
        if fits(middle):
            low = middle
        else:
            high = middle
    return low


def shown_count(count: int) -> str:
    """A count for a message: in full with thousands separators, or, past a hundred
    digits, its order of magnitude (Python refuses to print an int of 4,300 digits).

    >>> shown_count(1234567), shown_count(4**1000)
    ('1,234,567', 'about 10^602')
    """
    if count < 10**100:
        return f"{count:,}"
    exponent = int(count.bit_length() * math.log10(2))  # within one of the digits' count
    while 10**exponent > count:
        exponent -= 1
    while 10 ** (exponent + 1) <= count:
        exponent += 1
    return f"about 10^{exponent}"


def most_symbols(limits: Limits, drawing: bool) -> int:
    """The most symbols a word may have as it is made: the limits' ``max_symbols``, and to
    be drawn, what fits in ``max_memory`` too."""
    if drawing:
        return min(limits.max_symbols, limits.max_memory // BYTES_PER_SYMBOL)
    return limits.max_symbols


def check_made(
    spec: Spec, n: int, symbols: int, *, limits: Limits = DEFAULT, drawing: bool = False
) -> None:
    """Refuse a word just made, of ``symbols`` symbols, where it is over the limits (and,
    to be drawn, over the memory): what a stochastic word is held to as it is made, which
    the budget refused up front only where it was surely over."""
    if symbols > limits.max_symbols:
        message = (
            f"{spec.name}: the word at n={n} reached {symbols:,} symbols as its choices made it"
        )
        raise over_symbols(message, symbols, limits)
    needed = symbols * BYTES_PER_SYMBOL
    if drawing and needed > limits.max_memory:
        raise ExpansionLimitError(
            f"{spec.name}: drawing n={n} ({symbols:,} symbols, as its choices made it) would "
            f"take about {needed / 2**30:.1f} GiB, over the memory budget of "
            f"{limits.max_memory / 2**30:.1f} GiB",
            predicted=needed,
            budget=limits.max_memory,
            advice=Advice("n", raised=("max_memory",)),
        )


def check_memory(spec: Spec, n: int, *, limits: Limits = DEFAULT) -> int:
    """Refuse a drawing whose geometry and pictures would take over ``max_memory`` bytes,
    estimated from the longest word on the way (:data:`BYTES_PER_SYMBOL` each; for
    stochastic rules the length it surely reaches, the rest held as it is made, see
    :func:`check_made`); the word's own budget is checked on the way. That length."""
    symbols = check_budget(spec, n, limits=limits)
    needed, max_memory = symbols * BYTES_PER_SYMBOL, limits.max_memory
    if needed > max_memory:
        raise ExpansionLimitError(
            f"{spec.name}: drawing n={n} ({shown_count(symbols)} symbols) would take about "
            f"{needed / 2**30:.1f} GiB, over the memory budget of {max_memory / 2**30:.1f} "
            "GiB",
            predicted=needed,
            budget=max_memory,
            advice=Advice("n", raised=("max_memory",)),
        )
    return symbols


def check_step(spec: Spec, n: int) -> None:
    """Refuse to draw iteration ``n`` where its step, ``step * scale^n``, leaves the range
    a drawing may have (before any work, so no infinity reaches numpy)."""
    step = spec.step_at(n)
    if not 0 <= step <= MAX_COORDINATE:
        raise InterpretError(
            f"{spec.name}: the step at n={n} (step {spec.step.text} times scale "
            f"{spec.scale.text} to the power {n}) is {step:g}, beyond {MAX_COORDINATE:g}",
            Advice("n", other="change step or scale"),
        )


def deepest_within_schema(path: Path, problem: Problem) -> int | None:
    """The deepest iteration of the spec at ``path`` that fits the budgets and the schema,
    its ``iterations`` (where ``problem`` says it is over the schema) read as 0; None
    where the spec has other problems."""
    import re

    from ..spec import loads, schema

    lines = path.read_text("utf-8").split("\n")
    line = lines[problem.line - 1]
    start = problem.column - 1
    lines[problem.line - 1] = line[:start] + re.sub(r"^[^\s#,}]+", "0", line[start:])
    try:
        spec = loads("\n".join(lines), file=str(path), stem=path.stem)
    except SpecError:
        return None
    most = schema()["properties"]["iterations"]["maximum"]
    return deepest_fitting(spec, most + 1)
