"""Verification: does a spec meet its ``expect`` block?

Each stated property is measured afresh and compared: exact integers for segment counts,
a relative tolerance of 1e-9 for lengths and closed-form dimensions (floats only carry
geometry), the spec's own tolerance for box counting, an extrapolated limit for areas.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from fractions import Fraction

from ..drawing import drawer
from ..limits import DEFAULT, Limits
from ..rewriting import rewrite
from ..spec.model import BoxDimension, Spec
from ..spec.numbers import Expression, Number
from . import measure, predict
from .dimensions import DimensionFit

__all__ = ["SEGMENT_DEPTHS", "Check", "stated_box_fit", "verify", "verify_all"]

#: Segment counts are checked exactly at these depths.
SEGMENT_DEPTHS = range(7)
#: Length ratios are checked at n = 0 .. this (and the spec's iterations, if smaller).
RATIO_DEPTH = 5
RELATIVE = 1e-9


@dataclass(frozen=True)
class Check:
    """One stated expectation of a spec: what was stated, what was measured, and whether
    they agree."""

    spec: str
    check: str
    expected: str
    measured: str
    ok: bool


def verify_all(specs: Iterable[Spec], *, limits: Limits = DEFAULT) -> list[Check]:
    """The checks of every spec in ``specs``, one report each."""
    return [check for spec in specs for check in verify(spec, limits=limits)]


def verify(
    spec: Spec, *, limits: Limits = DEFAULT, drawn: drawer.Drawn | None = None
) -> list[Check]:
    """One :class:`Check` per stated expectation of ``spec``, in the order of the format;
    the drawings they need taken from ``drawn`` where it has them (a gallery's entry drew
    them already), each drawn once otherwise."""
    expect = spec.expect
    drawn = drawn or drawer.Drawn(spec, limits)
    found: list[tuple[str, tuple[str, str, bool]]] = []
    if expect.length_ratio is not None:
        found.append(("length_ratio", _length_ratio(spec, expect.length_ratio, drawn)))
    if expect.segments is not None:
        found.append(("segments", _segments(spec, expect.segments, drawn)))
    if expect.segments_at:
        found.append(("segments", _segments_at(spec, expect.segments_at, drawn)))
    if expect.similarity_dimension is not None:
        found.append(("similarity_dimension", _similarity(spec, expect.similarity_dimension)))
    if expect.box_dimension is not None:
        found.append(("box_dimension", _box(spec, expect.box_dimension, drawn)))
    if expect.closed is not None:
        found.append(("closed", _closed(spec, expect.closed, drawn)))
    if expect.area_ratio is not None:
        found.append(("area_ratio", _area_ratio(spec, expect.area_ratio, drawn)))
    return [Check(spec.name, name, *result) for name, result in found]


def _segments(spec: Spec, stated: Expression, drawn: drawer.Drawn) -> tuple[str, str, bool]:
    """The stated count against the drawn one, exactly, at n = 0..6 (counted in the word
    where it is not drawn already: a count needs no drawing)."""
    wrong = []
    for n in SEGMENT_DEPTHS:
        count = stated.evaluate(n=n)
        found = _segment_count(spec, n, drawn)
        if count != found:
            wrong.append(f"n={n}: {found} (stated {_show(count)})")
    depths = f"n={SEGMENT_DEPTHS.start}..{SEGMENT_DEPTHS.stop - 1}"
    return stated.text, "; ".join(wrong) or f"equal at {depths}", not wrong


def _segments_at(
    spec: Spec, stated_at: Mapping[int, int], drawn: drawer.Drawn
) -> tuple[str, str, bool]:
    """The counts stated at given depths against the drawn ones."""
    stated = dict(sorted(stated_at.items()))
    wrong = [
        f"n={n}: {found} (stated {count})"
        for n, count in stated.items()
        if (found := _segment_count(spec, n, drawn)) != count
    ]
    shown = ", ".join(f"{count} at n={n}" for n, count in stated.items())
    return shown, "; ".join(wrong) or "equal", not wrong


def _segment_count(spec: Spec, n: int, drawn: drawer.Drawn) -> int:
    """The segments drawn at iteration ``n``: of its drawing where it is made already,
    else counted in its word."""
    known = drawn.known(n)
    if known is not None:
        return known[1].segment_count
    return drawer.segments_in(spec, rewrite.expand(spec, n, limits=drawn.limits))


def _similarity(spec: Spec, stated: Number) -> tuple[str, str, bool]:
    """The stated similarity dimension against log N / log(1/scale), where that applies."""
    found = predict.similarity_dimension(spec)
    if found.value is None:
        return _number(stated), f"does not apply: {found.reason}", False
    ok = math.isclose(found.value, stated.value, rel_tol=RELATIVE)
    return _number(stated), f"{found.value:.10g}", ok


def stated_box_fit(spec: Spec, drawn: drawer.Drawn) -> tuple[int, DimensionFit | None] | None:
    """The box-counting fit at the depth the spec's ``expect.box_dimension`` states, with
    its largest box, and that depth (made once for ``drawn``); None where none is stated."""
    box = spec.expect.box_dimension
    if box is None:
        return None
    depth = spec.iterations if box.iterations is None else box.iterations

    def fit() -> DimensionFit | None:
        return measure.spec_box_dimension(spec, drawn.at(depth)[1], largest=box.largest_box)

    return depth, drawn.kept(("box_dimension", depth, box.largest_box), fit)


def _box(spec: Spec, box: BoxDimension, drawn: drawer.Drawn) -> tuple[str, str, bool]:
    """The stated box-counting dimension against the fit, within the stated tolerance."""
    depth, fit = stated_box_fit(spec, drawn) or (0, None)
    expected = f"{_number(box.value)} ± {box.tolerance:g}"
    if fit is None:
        return expected, f"too few box sizes at n={depth}", False
    ok = abs(fit.value - box.value.value) <= box.tolerance and fit.applies
    shown = (
        f"{fit.value:.4f} at n={depth} (r²={fit.r_squared:.4f} over {fit.scales} box sizes, "
        f"{fit.smallest:.3g} to {fit.largest:.3g})"
    )
    if not fit.applies:
        shown += f"; {fit.caveat}"
    return expected, shown, ok


def _closed(spec: Spec, stated: bool, drawn: drawer.Drawn) -> tuple[str, str, bool]:
    """Whether the drawing at the spec's iterations ends where it began, as stated."""
    geometry = drawn.at()[1]
    closed = measure.is_closed(geometry)
    return str(stated).lower(), f"{str(closed).lower()} at n={spec.iterations}", closed == stated


def _length_ratio(spec: Spec, stated: Number, drawn: drawer.Drawn) -> tuple[str, str, bool]:
    last = min(RATIO_DEPTH, max(spec.iterations, 1))
    made = [drawn.known(n) for n in range(last + 2)]
    if all(made):  # drawn already, up to the one after the last
        lengths, drawings = zip(*(m for m in made if m), strict=True)
        rows = measure.measure_drawings(spec, lengths, drawings)
    else:
        rows = measure.measure(spec, last, limits=drawn.limits)
    ratios = [row.length_ratio for row in rows if row.length_ratio is not None]
    if not ratios:
        return _number(stated), "nothing is drawn", False
    ok = all(math.isclose(r, stated.value, rel_tol=RELATIVE) for r in ratios)
    if predict.predictions(spec).lengths and stated.exact is not None:
        predicted = [predict.predicted_length_ratio(spec, row.n) for row in rows]
        ok = ok and all(p is not None and p[0] == stated.exact for p in predicted)
    low, high = f"{min(ratios):.10g}", f"{max(ratios):.10g}"
    spread = low if low == high else f"{low} to {high}"
    return _number(stated), f"{spread} at n=0..{last}", ok


def _area_ratio(spec: Spec, stated: Number, drawn: drawer.Drawn) -> tuple[str, str, bool]:
    """The area of iteration n over that of iteration 0 converges geometrically for the
    island curves; Aitken's delta-squared on the last three depths estimates the limit."""
    last = max(spec.iterations, 2)
    areas = []
    for n in (0, last - 2, last - 1, last):
        geometry = drawn.at(n)[1]
        areas.append(measure.area(geometry))
    if any(a is None or a == 0 for a in areas):
        return _number(stated), "the drawing is not one closed path at every depth", False
    base = areas[0]
    assert base is not None
    r0, r1, r2 = (a / base for a in areas[1:] if a is not None)
    denominator = r2 - 2 * r1 + r0
    limit = r2 - (r2 - r1) ** 2 / denominator if denominator else r2
    ok = math.isclose(limit, stated.value, rel_tol=1e-6)
    return _number(stated), f"{r2:.6f} at n={last}, limit {limit:.9f} (Aitken)", ok


def _number(number: Number) -> str:
    shown = f"{number.value:.10g}"
    return number.text if number.text == shown else f"{number.text} = {shown}"


def _show(value: Fraction | float) -> str:
    if isinstance(value, Fraction) and value.denominator == 1:
        return str(value.numerator)
    return str(value)
