"""Measurement of drawn geometry: length growth, dimensions, closure and area.

Every figure here is measured from the geometry itself; where the growth matrix predicts one
(segments, length ratio), :func:`measure` gives the prediction beside it, so that the two can
be compared. A figure that does not apply (an area of an open curve, a similarity dimension
of a node-rewriting system) is ``None`` with a reason, never an invented number.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..drawing import drawer, turtle
from ..drawing.geometry import Bounds, Geometry
from ..errors import ExpansionLimitError, InterpretError
from ..limits import DEFAULT, Limits
from ..rewriting import growth, rewrite
from ..spec.model import Spec
from . import predict
from .dimensions import (
    MIN_BOX_R_SQUARED,
    MIN_DIVIDER_R_SQUARED,
    DimensionFit,
    box_dimension,
    divider_dimension,
    divider_lengths,
)

__all__ = [
    "CLOSURE_TOLERANCE",
    "MIN_BOX_R_SQUARED",
    "MIN_DIVIDER_R_SQUARED",
    "STREAM_ABOVE",
    "DimensionFit",
    "Measured",
    "Row",
    "area",
    "box_dimension",
    "divider_dimension",
    "divider_lengths",
    "fixed_point_note",
    "follow",
    "is_closed",
    "measure",
    "measure_drawings",
    "notes",
    "spec_box_dimension",
    "table",
]


def spec_box_dimension(
    spec: Spec, geometry: Geometry, largest: float = 1 / 4
) -> DimensionFit | None:
    """The box dimension of a drawing of ``spec``, its box sizes aligned with the spec's
    scale factor where that shrinks the step (the curve then has one shape at every size
    counted), doubling otherwise."""
    return box_dimension(geometry, largest=largest, ratio=spec.scale.value)


#: A curve is closed when its end is within this fraction of its size from its start.
CLOSURE_TOLERANCE = 1e-9

#: Words longer than this are followed in pieces (:func:`follow`), never drawn whole.
STREAM_ABOVE = 1 << 24

#: ``progress(n, symbols followed, symbols in the word)``, called as a long word is followed.
Progress = Callable[[int, int, int], None]


def _finite(value: Any) -> Any:
    """``value`` with every float that is not finite replaced by None, all the way down."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    return value


@dataclass(frozen=True)
class Row:
    """The measurements of one iteration; ``length_ratio`` is L(n+1)/L(n)."""

    n: int
    symbols: int
    segments: int
    length: float
    length_ratio: float | None
    predicted_length_ratio: float | None
    predicted_length_ratio_exact: str | None
    closed: bool
    area: float | None = None
    area_ratio: float | None = None
    box_dimension: DimensionFit | None = None
    divider_dimension: DimensionFit | None = None
    predicted_segments: int | None = None
    predicted_length: float | None = None
    bounds: Bounds | None = None
    streamed: bool = False

    def as_json(self) -> dict[str, object]:
        """The row as JSON data; a value that is not a finite number is null, so the text
        is JSON (which has no NaN or Infinity)."""
        data: dict[str, object] = _finite(self._json())
        return data

    def _json(self) -> dict[str, object]:
        bounds = self.bounds
        data: dict[str, object] = {
            "n": self.n,
            "symbols": self.symbols,
            "segments": self.segments,
            "predicted_segments": self.predicted_segments,
            "length": self.length,
            "predicted_length": self.predicted_length,
            "bounds": None
            if bounds is None
            else [bounds.xmin, bounds.ymin, bounds.xmax, bounds.ymax],
            "streamed": self.streamed,
            "length_ratio": self.length_ratio,
            "predicted_length_ratio": self.predicted_length_ratio,
            "predicted_length_ratio_exact": self.predicted_length_ratio_exact,
            "closed": self.closed,
        }
        if self.area is not None:
            data["area"] = self.area
        if self.area_ratio is not None:
            data["area_ratio"] = self.area_ratio
        for key, fit in (
            ("box_dimension", self.box_dimension),
            ("divider_dimension", self.divider_dimension),
        ):
            if fit is not None:
                data[key] = fit.value
                data[f"{key}_fit"] = {
                    "r_squared": fit.r_squared,
                    "smallest": fit.smallest,
                    "largest": fit.largest,
                    "scales": fit.scales,
                    "applies": fit.applies,
                    "caveat": fit.caveat or None,
                }
        return data


@dataclass(frozen=True)
class Measured:
    """What is measured of one iteration's drawing. ``geometry`` is kept when dimensions are
    to be fitted from it; a ``streamed`` word was never drawn whole (it has an area when it
    is one closed path, and no dimension)."""

    symbols: int
    segments: int
    length: float
    bounds: Bounds | None
    closed: bool
    area: float | None
    geometry: Geometry | None = None
    streamed: bool = False

    @classmethod
    def of(cls, symbols: int, geometry: Geometry) -> Measured:
        """The measures of one iteration's drawing, of a word of ``symbols`` symbols."""
        closed = is_closed(geometry)
        return cls(
            symbols,
            geometry.segment_count,
            geometry.length(),
            geometry.bounds(),
            closed,
            area(geometry) if closed else None,
            geometry,
        )


def measure(
    spec: Spec,
    max_n: int | None = None,
    dimension: bool = False,
    *,
    limits: Limits = DEFAULT,
    progress: Progress | None = None,
) -> list[Row]:
    """One :class:`Row` per iteration 0..max_n (default the spec's ``iterations``).

    Words longer than :data:`STREAM_ABOVE` symbols are followed in pieces in bounded memory
    (deterministic specs); the length ratio of the last row needs iteration max_n + 1, which
    is measured when it is within the limits.
    """
    last = spec.iterations if max_n is None else max_n
    if fixed_point_note(spec, last):  # more rows than lsyspipe iterates, all alike
        max_n = last = growth.fixed_point(spec) + 1  # type: ignore[operator]
    try:  # the last row's length ratio needs the word after it: left out where over
        chosen = drawer.plan(spec, max_n, limits=limits, ahead=1, stream_above=STREAM_ABOVE)
    except (ExpansionLimitError, InterpretError):
        chosen = drawer.plan(spec, max_n, limits=limits, stream_above=STREAM_ABOVE)
    # With context or parameters each word comes from the one before (nothing is streamed).
    rewritten = drawer.drawings(chosen) if spec.general else None
    drawings = []
    for n in range(chosen.depth + chosen.ahead + 1):
        if n in chosen.streamed:
            drawings.append(follow(chosen, n, progress=progress))
            continue
        if rewritten is not None:
            symbols, geometry = next(rewritten)
        else:
            symbols, geometry = drawer.drawing(chosen, n)
        drawing = Measured.of(symbols, geometry)
        # Keep the geometry only to fit dimensions: the rest is measured already.
        drawings.append(drawing if dimension else dataclasses.replace(drawing, geometry=None))
    return _rows(spec, drawings, dimension, last)


def measure_drawings(
    spec: Spec,
    symbols: Sequence[int],
    geometries: Sequence[Geometry],
    dimension: bool = False,
) -> list[Row]:
    """The rows of iterations 0..len(symbols) - 2 from their word lengths and drawings (the
    last one only serves the length ratio of the one before)."""
    drawings = [Measured.of(k, g) for k, g in zip(symbols, geometries, strict=True)]
    return _rows(spec, drawings, dimension, len(symbols) - 2)


def _rows(spec: Spec, drawings: Sequence[Measured], dimension: bool, last: int) -> list[Row]:
    rows: list[Row] = []
    predicted_figures = predict.predictions(spec)
    counts, lengths = predicted_figures.counts, predicted_figures.lengths
    for n in range(last + 1):
        d = drawings[n]
        following = drawings[n + 1] if n + 1 < len(drawings) else None
        predicted = predict.predicted_length_ratio(spec, n) if lengths else None
        segments = predict.drawn_segments(spec, n) if counts else None
        first = rows[0].area if rows else d.area
        geometry = d.geometry if dimension else None
        rows.append(
            Row(
                n=n,
                symbols=d.symbols,
                segments=d.segments,
                length=d.length,
                length_ratio=following.length / d.length if following and d.length else None,
                predicted_length_ratio=None if predicted is None else float(predicted[0]),
                predicted_length_ratio_exact=None if predicted is None else predicted[1],
                closed=d.closed,
                area=d.area,
                area_ratio=d.area / first if d.area is not None and first else None,
                box_dimension=spec_box_dimension(spec, geometry) if geometry else None,
                divider_dimension=divider_dimension(geometry) if geometry else None,
                predicted_segments=segments,
                predicted_length=segments * spec.step_at(n)
                if lengths and segments is not None
                else None,
                bounds=d.bounds,
                streamed=d.streamed,
            )
        )
    return rows


def follow(
    chosen: drawer.Plan,
    n: int,
    *,
    progress: Progress | None = None,
    chunk: int = rewrite.DEFAULT_CHUNK,
) -> Measured:
    """Measure iteration ``n`` of a deterministic spec, a depth its plan streams, without
    holding its word or drawing: the word is expanded in pieces and the turtle follows them
    one after another, carrying its state and stack across, while the totals are added
    up."""
    spec = chosen.spec
    program = chosen.program or turtle.program_for(spec)  # the plan's, where it streams
    total = growth.word_length(spec, n)
    start = turtle.State(0.0, 0.0, spec.heading.value)
    totals = _Totals()
    state, followed = start, 0
    for piece, is_last in _with_last(rewrite.expand_chunks(spec, n, chunk)):
        geometry, state = turtle.trace(
            program, piece, spec.step_at(n), state, closed=is_last, offset=followed
        )
        totals.add(geometry)
        followed += len(piece)
        if progress:
            progress(n, followed, total)
    if state.stack:
        raise InterpretError(f"{len(state.stack)} '[' of the word are never closed")
    return totals.drawing(followed)


def _with_last(pieces: Iterator[bytes]) -> Iterator[tuple[bytes, bool]]:
    current = next(pieces, None)
    while current is not None:
        following = next(pieces, None)
        yield current, following is None
        current = following


class _Totals:
    """Length, bounds, closure and shoelace sum of a drawing met piece by piece."""

    def __init__(self) -> None:
        self.segments = 0
        self.length = 0.0
        self.low = np.full(2, np.inf)
        self.high = np.full(2, -np.inf)
        self.first: np.ndarray | None = None  # where the first segment starts
        self.last: np.ndarray | None = None  # where the last segment ends
        self.one_path = True
        self.shoelace = 0.0

    def add(self, geometry: Geometry) -> None:
        bounds = geometry.bounds()
        if bounds is not None:
            self.low = np.minimum(self.low, [bounds.xmin, bounds.ymin])
            self.high = np.maximum(self.high, [bounds.xmax, bounds.ymax])
        if not geometry.segment_count:
            return
        self.segments += geometry.segment_count
        self.length += geometry.length()
        path = geometry.path()
        if path is None or (self.last is not None and not np.array_equal(path[0], self.last)):
            self.one_path = False
        if self.one_path and path is not None:
            self.shoelace += _shoelace(path)
        if self.first is None:
            self.first = geometry.first_point().copy()
        self.last = geometry.last_point().copy()

    def drawing(self, symbols: int) -> Measured:
        if not np.isfinite(self.low).all():
            return Measured(symbols, 0, 0.0, None, False, None, streamed=True)
        bounds = Bounds(*self.low.tolist(), *self.high.tolist())
        closed = False
        if self.first is not None and self.last is not None:
            closed = _returns(self.first, self.last, bounds)
        enclosed = abs(self.shoelace) / 2 if closed and self.one_path else None
        return Measured(
            symbols, self.segments, self.length, bounds, closed, enclosed, streamed=True
        )


def fixed_point_note(spec: Spec, max_n: int | None = None) -> str:
    """Why the rows of :func:`measure` stop early (empty if they do not): more were asked
    for than :data:`~lsyspipe.rewriting.growth.MAX_ITERATIONS`, and the word stops changing."""
    last = spec.iterations if max_n is None else max_n
    fixed = growth.fixed_point(spec)
    if fixed is None or last <= growth.MAX_ITERATIONS:
        return ""
    return (
        f"the word stops changing at n={fixed} (a fixed point): the rows stop at n={fixed + 1}; "
        f"every later one up to n={last:,} has the same word, its step times {spec.scale.text} "
        "at each iteration"
    )


def is_closed(geometry: Geometry) -> bool:
    """Whether the drawn curve ends where it began: its last point within
    :data:`CLOSURE_TOLERANCE` of its size from its first."""
    bounds = geometry.bounds()
    if bounds is None or geometry.segment_count == 0:
        return False
    return _returns(geometry.first_point(), geometry.last_point(), bounds)


def _returns(first: np.ndarray, last: np.ndarray, bounds: Bounds) -> bool:
    """Whether ``last`` is within :data:`CLOSURE_TOLERANCE` of the size from ``first``."""
    gap = math.hypot(float(last[0] - first[0]), float(last[1] - first[1]))
    return gap <= CLOSURE_TOLERANCE * bounds.size


def area(geometry: Geometry) -> float | None:
    """The area enclosed by a closed drawing made of one run (shoelace formula), else None."""
    path = geometry.path()
    if path is None or not is_closed(geometry):
        return None
    return abs(_shoelace(path)) / 2


def _shoelace(path: np.ndarray) -> float:
    """Twice the signed area swept by a polyline ``(K, 2)`` about the origin."""
    x, y = path[:, 0], path[:, 1]
    return float(np.dot(x[:-1], y[1:]) - np.dot(x[1:], y[:-1]))


def table(rows: Sequence[Row], dimension: bool = False) -> tuple[list[list[str]], list[int]]:
    """The rows as a text table: a header and a line of cells per row (with the areas
    where any row has one, the dimensions with ``dimension``), and which columns hold
    numbers (to be right-aligned)."""
    header = ["n", "symbols", "segments", "predicted", "length", "predicted"]
    header += ["L(n+1)/L(n)", "predicted", "bounds"]
    areas = any(row.area is not None for row in rows)
    if areas:
        header += ["area", "area/area(0)"]
    if dimension:
        header += ["box dim", "divider dim"]
    lines = [header]
    for row in rows:
        cells = [
            f"{row.n}{'*' if row.streamed else ''}",
            f"{row.symbols:,}",
            f"{row.segments:,}",
            "-" if row.predicted_segments is None else f"{row.predicted_segments:,}",
            f"{row.length:.10g}",
            _maybe(row.predicted_length, ".10g"),
            _maybe(row.length_ratio, ".10g"),
            row.predicted_length_ratio_exact or "-",
            "-" if row.bounds is None else row.bounds.text(),
        ]
        if areas:
            cells += [_maybe(row.area, ".6g"), _maybe(row.area_ratio, ".6f")]
        if dimension:
            for fit in (row.box_dimension, row.divider_dimension):
                cells.append("-" if fit is None else fit.shown())
        lines.append(cells)
    return lines, [i for i, name in enumerate(header) if name != "bounds"]


def _maybe(value: float | None, form: str) -> str:
    return "-" if value is None else format(value, form)


def notes(spec: Spec, rows: Sequence[Row], max_n: int | None = None) -> list[str]:
    """What a reader of :func:`measure`'s rows should know, one line each: rows followed in
    pieces, a drawing of nothing, why a figure is not predicted, a fixed point, the
    dimensions' caveats."""
    notes = []
    if any(row.streamed for row in rows):
        notes.append("* followed in pieces, never held whole (no dimensions at that depth)")
    if not rows[-1].segments:
        notes.append(f"note: {spec.name} draws nothing")
    for reason in (predict.predictions(spec).reason, fixed_point_note(spec, max_n)):
        if reason:
            notes.append(f"note: {reason}")
    caveats: dict[str, list[int]] = {}
    for row in rows:
        for what, fit in (("box", row.box_dimension), ("divider", row.divider_dimension)):
            if fit is not None and fit.caveat:
                caveats.setdefault(f"{what} dimension: {fit.caveat}", []).append(row.n)
    for caveat, depths in caveats.items():
        notes.append(f"note: n/a at n = {', '.join(map(str, depths))}: {caveat}")
    return notes
