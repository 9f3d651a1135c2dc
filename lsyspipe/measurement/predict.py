"""What the growth matrix says of a spec before anything is drawn: segment counts, drawn
lengths and their ratio, the similarity dimension, and why nothing is predicted where that
is so. :mod:`~lsyspipe.measurement.measure` puts these beside what it measures;
:mod:`~lsyspipe.measurement.verify`
checks a spec's ``expect`` block against them.

>>> from lsyspipe.spec import loads
>>> koch = loads("name: k\\naxiom: F\\nrules: {F: F+F--F+F}\\nscale: 1/3")
>>> predictions(koch).lengths, drawn_segments(koch, 3), predicted_length_ratio(koch, 0)
(True, 64, (Fraction(4, 3), '4/3'))
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from ..drawing import turtle
from ..rewriting import growth
from ..spec.actions import uses
from ..spec.model import Spec

__all__ = [
    "Predictions",
    "SimilarityDimension",
    "drawn_segments",
    "predicted_length_ratio",
    "predictions",
    "similarity_dimension",
]


@dataclass(frozen=True)
class Predictions:
    """Which figures the growth matrix predicts for a spec: its segment counts (``counts``),
    its drawn lengths (``lengths``); ``reason`` says why one is not (empty when both are)."""

    counts: bool
    lengths: bool
    reason: str = ""


@dataclass(frozen=True)
class SimilarityDimension:
    """log N / log(1/scale) where it applies; otherwise ``value`` is None and ``reason`` says
    why."""

    value: float | None
    reason: str = ""


def predictions(spec: Spec) -> Predictions:
    """What the growth matrix predicts of ``spec``: counts for deterministic context-free
    rules with no ``%`` cutting segments off, lengths too where no ``scale_step`` changes
    the step on the way."""
    counts = spec.predictable and not uses(spec, ("cut",))
    lengths = counts and not uses(spec, ("scale_step",))
    kinds = [
        ("parametric rules" if spec.parametric else ""),
        ("context-sensitive rules" if any(p.has_context for p in spec.productions) else ""),
        ("stochastic rules" if spec.stochastic else ""),
    ]
    found = [k for k in kinds if k]
    if found:
        reason = (
            f"no prediction applies: {' and '.join(found)} decide growth module by module; "
            "every figure is measured from the drawing"
        )
    elif not counts:
        reason = "no prediction applies: a % may cut drawn segments off"
    elif not lengths:
        reason = "no length is predicted: scale_step changes the step as the turtle goes"
    else:
        reason = ""
    return Predictions(counts, lengths, reason)


def drawn_segments(spec: Spec, n: int) -> int:
    """Segments drawn at iteration ``n`` of a deterministic spec, from the growth matrix."""
    program = turtle.program_for(spec)
    counts = growth.symbol_counts(spec, n)
    return sum(count * program.draws(s) for s, count in counts.items())


def predicted_length_ratio(spec: Spec, n: int) -> tuple[Fraction | float, str] | None:
    """L(n+1)/L(n) = segments(n+1)/segments(n) * scale, from the growth matrix; its value and
    its exact form (``"4/3"``, or ``"2 * (1/sqrt(2))"`` when the scale is irrational)."""
    now, after = drawn_segments(spec, n), drawn_segments(spec, n + 1)
    if now == 0:
        return None
    counts = Fraction(after, now)
    if spec.scale.exact is not None:
        exact = counts * spec.scale.exact
        return exact, str(exact)
    return float(counts) * spec.scale.value, f"{counts} * ({spec.scale.text})"


def similarity_dimension(spec: Spec) -> SimilarityDimension:
    """log N / log(1/scale) for an edge-rewriting system: every symbol with a rule draws one
    segment and its successor draws the same number N of segments."""
    if spec.stochastic:
        return SimilarityDimension(None, "stochastic rules have no single generator")
    if spec.general:
        return SimilarityDimension(
            None, "rules with context or parameters have no single generator"
        )
    if not 0 < spec.scale.value < 1:
        return SimilarityDimension(None, f"scale {spec.scale.text} does not shrink")
    program = turtle.program_for(spec)
    silent = sorted(s for s in spec.rules if program.draws(s) != 1)
    if silent:
        return SimilarityDimension(
            None, f"node rewriting: {', '.join(silent)} rewrite but do not draw one segment"
        )
    pieces = {s: sum(program.draws(c) for c in r.successors[0]) for s, r in spec.rules.items()}
    if len(set(pieces.values())) != 1:
        shown = ", ".join(f"{s}: {k}" for s, k in sorted(pieces.items()))
        return SimilarityDimension(None, f"the generators draw different numbers ({shown})")
    pieces_count = next(iter(pieces.values()))
    if pieces_count < 1:
        return SimilarityDimension(None, "the generator draws nothing")
    return SimilarityDimension(math.log(pieces_count) / math.log(1 / spec.scale.value))
