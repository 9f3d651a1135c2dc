"""Fractal dimensions measured from a drawing: box counting (the slope of log N(eps) against
log 1/eps) and Richardson's divider, each a least-squares fit with its quality, and each
with its cost known before the work (the segments' pieces times the grids counted, the
divider's steps over all its rulers), kept within a budget.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..drawing.geometry import Geometry

__all__ = [
    "FINEST_BOX",
    "FIT_SIZES",
    "MAX_BOX_WORK",
    "MAX_DIVIDER_STEPS",
    "MAX_SAMPLES",
    "MIN_BOXES",
    "MIN_BOX_R_SQUARED",
    "MIN_DIVIDER_R_SQUARED",
    "OFFSETS",
    "DimensionFit",
    "box_dimension",
    "box_sizes",
    "divider_dimension",
    "divider_lengths",
]

#: A box-counting fit is reported as not applying below this r² ...
MIN_BOX_R_SQUARED = 0.99


#: ... and a divider fit below this one (its points oscillate on self-similar curves).
MIN_DIVIDER_R_SQUARED = 0.95


@dataclass(frozen=True)
class DimensionFit:
    """A least-squares slope over a range of scales, with its quality; ``caveat`` says why
    the number is not a measurement of the dimension, where it is not (:attr:`applies`)."""

    value: float
    r_squared: float
    smallest: float
    largest: float
    scales: int
    caveat: str = ""

    @property
    def applies(self) -> bool:
        """Whether the fit measures the dimension: a good fit of a method that applies."""
        return not self.caveat

    def shown(self, digits: int = 4) -> str:
        """The value to ``digits`` decimals, or ``n/a`` where it does not apply."""
        return f"{self.value:.{digits}f}" if self.applies else "n/a"


def _poor_fit(r_squared: float, least: float) -> str:
    """The caveat of a fit whose points do not fall on a line, or an empty string."""
    if r_squared >= least:
        return ""
    return f"poor fit: r² = {r_squared:.3f}, below {least} (the points do not fall on a line)"


def _fit(log_x: np.ndarray, log_y: np.ndarray) -> tuple[float, float]:
    slope, intercept = np.polyfit(log_x, log_y, 1)
    residual = log_y - (slope * log_x + intercept)
    total = log_y - log_y.mean()
    ss_total = float(np.dot(total, total))
    r_squared = 1.0 - float(np.dot(residual, residual)) / ss_total if ss_total else 1.0
    return float(slope), r_squared


def _pieces(lengths: np.ndarray, longest: float) -> np.ndarray:
    """How many equal pieces each segment of ``lengths`` is cut into, none longer than
    ``longest``."""
    return np.maximum(1, np.ceil(lengths / longest)).astype(np.int64)


def _cut(segments: np.ndarray, pieces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The starts and ends of the segments cut into ``pieces`` equal pieces each."""
    delta = segments[:, 1] - segments[:, 0]
    if int(pieces.max()) == 1:
        return segments[:, 0], segments[:, 1]
    owner = np.repeat(np.arange(len(segments)), pieces)
    first = np.cumsum(pieces) - pieces
    step = (np.arange(owner.size) - first[owner]).astype(np.float64)
    start = segments[owner, 0] + delta[owner] * (step / pieces[owner])[:, None]
    end = segments[owner, 0] + delta[owner] * ((step + 1) / pieces[owner])[:, None]
    return start, end


#: Pieces of segments times box sizes times grid offsets that one fit may count, at most
#: (about 2 s at 40 ns each).
MAX_BOX_WORK = 50_000_000


#: Segments are cut into pieces no longer than the finest box: at most this many pieces
#: (about 32 bytes each).
MAX_SAMPLES = 4_000_000


#: The finest box, as a fraction of the drawing's size.
FINEST_BOX = 1e-6


#: A box size counts towards the fit only where this many boxes, on average, hold the
#: drawing: a count of a few boxes says more about where the grid falls than about the
#: drawing.
MIN_BOXES = 200


#: Consecutive box sizes in the fit: the range where the log-log plot is straightest.
FIT_SIZES = 3


#: The grid's offsets the counts are averaged over, as fractions of a box: the first
#: points of the R2 sequence (the plastic number's low-discrepancy sequence), so that no
#: offset is a simple fraction that a lattice curve's lines fall on.
_PLASTIC = 1.324717957244746
OFFSETS = np.array([((0.5 + i / _PLASTIC) % 1, (0.5 + i / _PLASTIC**2) % 1) for i in range(1, 17)])


def box_sizes(step: float, size: float, ratio: float | None, largest: float) -> list[float]:
    """The box sides counted, from the finest up to ``largest`` times the drawing's
    ``size``: aligned with a self-similar curve's scale factor (``step / ratio**j``,
    ``j = m, 2m, ...``, the least ``m`` that at least doubles the box), or from the step up
    by doubling where there is no ``ratio``."""
    factor, eps = 2.0, step
    if ratio is not None and 0 < ratio < 1:
        factor = (1 / ratio) ** max(1, math.ceil(math.log(2) / -math.log(ratio) - 1e-9))
        eps = step * factor
    sizes = []
    while eps <= size * largest * (1 + 1e-9):
        sizes.append(eps)
        eps *= factor
    return sizes


def box_dimension(
    geometry: Geometry,
    finest: float | None = None,
    largest: float = 1 / 4,
    ratio: float | None = None,
) -> DimensionFit | None:
    """Box-counting dimension: the slope of log N(eps) against log 1/eps.

    The box sides are aligned with the curve's own scale factor where ``ratio`` is given
    and below 1 (a self-similar curve then has the same shape in every box size), and
    double from ``finest`` (default the median segment) otherwise, up to ``largest`` times
    the drawing's size. N(eps) counts the boxes each segment passes through, exactly (no
    points sampled), averaged over 16 offsets of the grid; where each size is a whole
    number of times the one below, an offset's grids nest and its sizes are counted from
    the finest boxes. Sizes held by fewer than :data:`MIN_BOXES` boxes are left out; the
    slope is fitted over the :data:`FIT_SIZES` consecutive sizes where the plot is
    straightest (its local slopes agree best), and reported with that range and its r².
    A drawing whose counts over every size do not fall on a line (r² below
    :data:`MIN_BOX_R_SQUARED`) gets a caveat.
    """
    bounds = geometry.bounds()
    if bounds is None or geometry.segment_count == 0 or bounds.size == 0:
        return None
    segments = geometry.segments - [bounds.xmin, bounds.ymin]
    delta = segments[:, 1] - segments[:, 0]
    lengths = np.hypot(delta[:, 0], delta[:, 1])
    step = finest or float(np.median(lengths))
    # No finer than the pieces' budget allows, nor than a millionth of the drawing: a
    # drawing whose steps span six orders of magnitude (a step of 1 beside one of 1e-12)
    # would be cut into as many pieces.
    step = max(step, float(lengths.sum()) / MAX_SAMPLES, bounds.size * FINEST_BOX)
    sizes = box_sizes(step, bounds.size, ratio, largest)
    factor = sizes[1] / sizes[0] if len(sizes) > 1 else 2.0
    nested = abs(factor - round(factor)) < 1e-9 * factor  # each box whole boxes of the next
    # The work is the pieces times the offsets (and the sizes, where they do not nest):
    # known before counting, and kept within the budget by leaving out the finest sizes
    # (whose pieces are the most).
    while (
        len(sizes) > FIT_SIZES
        and int(_pieces(lengths, sizes[0]).sum()) * (1 if nested else len(sizes)) * len(OFFSETS)
        > MAX_BOX_WORK
    ):
        sizes.pop(0)
    if len(sizes) < FIT_SIZES:
        return None
    boxes = _Boxes(*_cut(segments, _pieces(lengths, sizes[0])))
    if nested:  # one grid origin for all the sizes, moved by a fraction of the largest
        totals = sum(
            np.asarray(boxes.nested(sizes[0], round(factor), len(sizes), offset * sizes[-1]))
            for offset in OFFSETS
        )
    else:
        totals = np.asarray([sum(boxes.crossed(e, o * e) for o in OFFSETS) for e in sizes])
    counts = list(np.asarray(totals, dtype=float) / len(OFFSETS))
    kept = FIT_SIZES + next(
        (i for i, c in enumerate(counts[FIT_SIZES:]) if c < MIN_BOXES), len(counts) - FIT_SIZES
    )
    return _straightest(np.asarray(sizes[:kept]), np.asarray(counts[:kept]))


def _straightest(sizes: np.ndarray, counts: np.ndarray) -> DimensionFit:
    """The fit over the :data:`FIT_SIZES` consecutive sizes whose local slopes agree best
    (the finest of equals), with a caveat where the counts over every size do not fall on
    a line."""
    x, y = -np.log(sizes), np.log(counts)
    local = np.diff(y) / np.diff(x)
    spans = [float(np.ptp(local[i : i + FIT_SIZES - 1])) for i in range(len(sizes) - FIT_SIZES + 1)]
    first = int(np.argmin(spans))
    chosen = slice(first, first + FIT_SIZES)
    slope, r_squared = _fit(x[chosen], y[chosen])
    caveat = _poor_fit(_fit(x, y)[1], MIN_BOX_R_SQUARED)
    if counts[0] < MIN_BOXES:
        caveat = (
            f"too few boxes: {counts[0]:,.0f} of the finest size, below {MIN_BOXES} "
            "(the drawing is too small to count)"
        )
    return DimensionFit(
        slope, r_squared, float(sizes[chosen][0]), float(sizes[chosen][-1]), FIT_SIZES, caveat
    )


class _Boxes:
    """Counts of the boxes a drawing's segments pass through, a grid at a time: the
    segments' ends held as one array of points (``points[i] -> points[i + 1]`` where each
    segment begins where the one before ended, a path; ``points[2i] -> points[2i + 1]``
    otherwise), so that each point's box is found once, a coordinate at a time, in buffers
    made once for every grid (numpy's loops over pairs of coordinates, and a new array of
    millions of points a grid, cost more than the arithmetic)."""

    def __init__(self, starts: np.ndarray, ends: np.ndarray) -> None:
        if np.array_equal(starts[1:], ends[:-1]):
            self.points, self.stride = np.concatenate([starts[:1], ends]), 1
        else:
            self.points, self.stride = np.stack([starts, ends], axis=1).reshape(-1, 2), 2
        self._axes = [np.ascontiguousarray(self.points[:, axis]) for axis in (0, 1)]
        self._scaled = np.empty(len(self.points))
        self._cells = [np.empty(len(self.points), dtype=np.int64) for _ in (0, 1)]
        self._keys = np.empty(len(self.points), dtype=np.int64)

    def crossed(self, eps: float, offset: np.ndarray) -> int:
        """How many boxes of side ``eps`` (the grid moved by ``offset``) the segments (none
        longer than a box, no point negative) pass through."""
        return len(self.boxes(eps, offset)[0])

    def nested(self, eps: float, factor: int, sizes: int, offset: np.ndarray) -> list[int]:
        """How many boxes of sides ``eps * factor**k`` (``k < sizes``) the segments pass
        through, on grids that nest (one origin, moved by ``offset``): a box of a size is
        ``factor`` by ``factor`` boxes of the size below, so the boxes of each size are
        those holding the finest boxes crossed, counted from those, not from the points."""
        columns, rows = self.boxes(eps, offset)
        counts = [len(columns)]
        for _ in range(1, sizes):
            columns, rows = columns // factor, rows // factor
            height = int(rows.max()) + 1
            keys = _distinct(columns * height + rows, (int(columns.max()) + 1) * height)
            columns, rows = np.divmod(keys, height)
            counts.append(len(keys))
        return counts

    def boxes(self, eps: float, offset: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The columns and rows of the boxes of side ``eps`` (the grid moved by ``offset``)
        that the segments pass through, each box once.

        A segment no longer than a box crosses at most one vertical and one horizontal
        line of the grid: it passes through the boxes of its two ends, and where it crosses
        both lines, through the one between, beside the line it crosses first. A box holds
        its lower and left sides (a segment that ends on a line enters the box beyond
        it)."""
        scaled, keys, stride = self._scaled, self._keys, self.stride
        moved: list[np.ndarray] = []
        for axis, cells in enumerate(self._cells):
            np.add(self._axes[axis], offset[axis], out=scaled)
            np.divide(scaled, eps, out=scaled)
            np.floor(scaled, out=scaled)
            np.copyto(cells, scaled, casting="unsafe")
            moved.append(cells[:-1] != cells[1:] if stride == 1 else cells[0::2] != cells[1::2])
        columns, rows = self._cells
        crossing = np.flatnonzero(np.logical_and(moved[0], moved[1], out=moved[0]))
        height = int(rows.max()) + 1
        size = (int(columns.max()) + 1) * height
        np.multiply(columns, height, out=keys)
        keys += rows
        ends = crossing * stride, crossing * stride + 1
        between = _between(self.points, ends, eps, offset, self._cells)
        between = between[:, 0] * height + between[:, 1]
        if size > _MARKED:
            found = np.unique(np.concatenate([keys, between]))
        else:
            marked = np.zeros(size, dtype=bool)
            marked[keys] = True
            marked[between] = True
            found = np.flatnonzero(marked)
        return np.divmod(found, height)


def _between(
    points: np.ndarray,
    ends: tuple[np.ndarray, np.ndarray],
    eps: float,
    offset: np.ndarray,
    cells: list[np.ndarray],
) -> np.ndarray:
    """The boxes between the ends (indices into ``points``, whose boxes' columns and rows
    are ``cells``) of
    segments whose ends' boxes differ in both column and row, beside the line each crosses
    first; none for a segment through a corner of the grid."""
    first, last = ends
    p, q = (points[first] + offset) / eps, (points[last] + offset) / eps
    cp = np.stack([cells[0][first], cells[1][first]], axis=1)
    cq = np.stack([cells[0][last], cells[1][last]], axis=1)
    # The fraction of the way to each line crossed (the larger of the two cells' indices).
    to_x = (np.maximum(cp[:, 0], cq[:, 0]) - p[:, 0]) / (q[:, 0] - p[:, 0])
    to_y = (np.maximum(cp[:, 1], cq[:, 1]) - p[:, 1]) / (q[:, 1] - p[:, 1])
    kept = to_x != to_y
    x_first = (to_x < to_y)[kept]
    cp, cq = cp[kept], cq[kept]
    return np.stack(
        [np.where(x_first, cq[:, 0], cp[:, 0]), np.where(x_first, cp[:, 1], cq[:, 1])], axis=1
    )


#: Steps of all the divider's walks together, at most (each is a few numpy calls, about
#: 10 microseconds: about a second in all).
MAX_DIVIDER_STEPS = 100_000


#: The walks' steps, all rulers together, over the first walk's: 1 + 1/sqrt(2) + 1/2 + ...
_WALKS = 1 / (1 - 1 / math.sqrt(2))


#: The most boxes :func:`_distinct` marks in a table (a byte each), rather than sorting.
_MARKED = 1 << 26


def _distinct(keys: np.ndarray, size: int) -> np.ndarray:
    """The distinct values of ``keys`` (each in ``range(size)``), in order: marked in a
    table where ``size`` is small enough, a pass over the keys and one over the table,
    and found by sorting otherwise."""
    if size > _MARKED:
        return np.unique(keys)
    marked = np.zeros(size, dtype=bool)
    marked[keys] = True
    return np.flatnonzero(marked)


def divider_dimension(
    geometry: Geometry, measured: tuple[np.ndarray, np.ndarray] | None = None
) -> DimensionFit | None:
    """Richardson's divider dimension of a drawing that is one connected path (from its
    :func:`divider_lengths`, if ``measured`` already).

    A divider of opening r walks the curve: each new point is where the curve first leaves
    the circle of radius r around the last one. On a fractal curve the measured length
    L(r) = N(r) r grows as r shrinks, with log L(r) = (1 - D) log r + c: the coastline
    paradox of Richardson's maps, as data. It does not apply to a curve that touches
    itself, where a divider cuts across from one pass to the other (the dragon, the Lévy
    curve), nor where the lengths do not fall on a line (space-filling curves, whose
    divider cuts their folds: about 1.6 for the Hilbert curve, which fills the plane).
    """
    measured = measured or divider_lengths(geometry)
    if measured is None:
        return None
    rulers, lengths = measured
    slope, r_squared = _fit(np.log(rulers), np.log(lengths))
    touching = _touching_points(geometry)
    if touching:
        caveat = (
            f"the curve touches itself at {touching:,} points, where a divider cuts across: "
            "the method does not apply"
        )
    else:
        caveat = _poor_fit(r_squared, MIN_DIVIDER_R_SQUARED)
    return DimensionFit(
        1 - slope, r_squared, float(rulers[0]), float(rulers[-1]), len(rulers), caveat
    )


def _touching_points(geometry: Geometry) -> int:
    """How many points a one-path drawing passes more than once (its ends excepted, where
    a closed curve meets itself), on a grid of a millionth of its size."""
    path, bounds = geometry.path(), geometry.bounds()
    if path is None or bounds is None or len(path) < 3:
        return 0
    cells = np.rint((path - [bounds.xmin, bounds.ymin]) / (bounds.size or 1.0) * 1e6)
    cells = cells.astype(np.int64)
    if np.array_equal(cells[0], cells[-1]):
        cells = cells[:-1]
    _, counts = np.unique(cells, axis=0, return_counts=True)
    return int(np.count_nonzero(counts > 1))


def divider_lengths(geometry: Geometry) -> tuple[np.ndarray, np.ndarray] | None:
    """Rulers r and the lengths L(r) a divider measures with them; None unless the drawing is
    one connected path. Rulers run from twice the median segment to an eighth of the
    drawing's size, by factors of sqrt(2)."""
    path = geometry.path()
    bounds = geometry.bounds()
    if path is None or bounds is None:
        return None
    steps = np.hypot(*np.diff(path, axis=0).T)
    # Each ruler walks about length / ruler steps, one at a time, and the rulers grow by
    # sqrt(2): all the walks together take no more steps than the budget.
    ruler = max(2 * float(np.median(steps)), _WALKS * float(steps.sum()) / MAX_DIVIDER_STEPS)
    if ruler <= 0:
        return None
    rulers, lengths = [], []
    while ruler <= bounds.size / 8:
        rulers.append(ruler)
        lengths.append(_divider_walk(path, ruler) * ruler)
        ruler *= math.sqrt(2)
    if len(rulers) < 3:
        return None
    return np.asarray(rulers), np.asarray(lengths)


def _divider_walk(path: np.ndarray, ruler: float) -> float:
    """How many rulers span ``path``, the last one counted by the fraction it covers."""
    steps = 0
    here = path[0]
    i = 0  # the crossing lies on the segment path[i] -> path[i + 1] or later
    size = len(path)
    while True:
        found = None
        low, window = i + 1, 64
        while low < size and found is None:
            high = min(size, low + window)
            away = np.hypot(path[low:high, 0] - here[0], path[low:high, 1] - here[1]) >= ruler
            hits = np.flatnonzero(away)
            if hits.size:
                found = low + int(hits[0])
            low, window = high, window * 2
        if found is None:
            return steps + math.hypot(*(path[-1] - here)) / ruler
        # Every vertex before `found` is inside the circle, and a disc is convex, so the
        # curve first leaves it on the segment ending at `found`.
        a, b = path[found - 1], path[found]
        d, f = b - a, a - here
        qa, qb, qc = float(d @ d), 2 * float(f @ d), float(f @ f) - ruler * ruler
        t = (-qb + math.sqrt(max(qb * qb - 4 * qa * qc, 0.0))) / (2 * qa)
        here = a + t * d
        i = found - 1
        steps += 1
