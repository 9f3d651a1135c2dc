"""Fractal dimensions measured from a drawing: box counting (the slope of log N(eps) against
log 1/eps) and Richardson's divider, each a least-squares fit with its quality, and each
with its cost known before the work (the points times the box sizes, the divider's steps
over all its rulers), kept within a budget.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..drawing.geometry import Geometry

__all__ = [
    "FINEST_BOX",
    "MAX_BOX_WORK",
    "MAX_DIVIDER_STEPS",
    "MAX_SAMPLES",
    "MIN_BOX_R_SQUARED",
    "MIN_DIVIDER_R_SQUARED",
    "DimensionFit",
    "box_dimension",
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


def _samples(lengths: np.ndarray, spacing: float) -> int:
    """How many points :func:`_sample` makes along segments of ``lengths``."""
    return int(np.maximum(1, np.ceil(lengths / spacing)).sum()) + 1


def _sample(segments: np.ndarray, spacing: float) -> np.ndarray:
    """Points along every segment, no further apart than ``spacing``."""
    delta = segments[:, 1] - segments[:, 0]
    lengths = np.hypot(delta[:, 0], delta[:, 1])
    pieces = np.maximum(1, np.ceil(lengths / spacing).astype(np.int64))
    owner = np.repeat(np.arange(len(segments)), pieces)
    first = np.cumsum(pieces) - pieces
    t = (np.arange(owner.size) - first[owner]) / pieces[owner]
    points = segments[owner, 0] + delta[owner] * t[:, None]
    return np.concatenate([points, segments[-1:, 1]])


#: Points sampled along a drawing for box counting, at most (about 16 bytes each).
MAX_SAMPLES = 4_000_000


#: The finest box, as a fraction of the drawing's size: at most 20 sizes are counted.
FINEST_BOX = 1e-6


#: Points times sizes that one box count may take, at most (about 0.6 s).
MAX_BOX_WORK = 12_000_000


#: Steps of all the divider's walks together, at most (each is a few numpy calls, about
#: 10 microseconds: about a second in all).
MAX_DIVIDER_STEPS = 100_000


#: The walks' steps, all rulers together, over the first walk's: 1 + 1/sqrt(2) + 1/2 + ...
_WALKS = 1 / (1 - 1 / math.sqrt(2))


def box_dimension(
    geometry: Geometry, finest: float | None = None, largest: float = 1 / 4
) -> DimensionFit | None:
    """Box-counting dimension: the slope of log N(eps) against log 1/eps.

    The boxes tile the drawing's bounding box from its lower left corner, the last row and
    column closing on its far sides (so a segment is k boxes, not k + 1, and a filled square
    k^2). Their sides run from ``largest`` times the drawing's size down by halves to
    ``finest`` (default the median segment length: below the step a curve looks like
    straight lines). Points are sampled along the segments at half the finest box.
    """
    bounds = geometry.bounds()
    if bounds is None or geometry.segment_count == 0 or bounds.size == 0:
        return None
    delta = geometry.segments[:, 1] - geometry.segments[:, 0]
    lengths = np.hypot(delta[:, 0], delta[:, 1])
    finest = finest or float(np.median(lengths))
    # No finer than the sampling budget allows, nor than a millionth of the drawing: the
    # work is the samples times the box sizes, and a drawing whose steps span six orders of
    # magnitude (a step of 1 beside one of 1e-12) would count 40 sizes of 4 million points.
    finest = max(finest, 2 * float(lengths.sum()) / MAX_SAMPLES, bounds.size * FINEST_BOX)
    sizes = []
    eps = bounds.size * largest
    while eps >= finest * (1 - 1e-9):
        sizes.append(eps)
        eps /= 2
    # The work is the points sampled times the sizes counted: known before counting, and
    # kept within the budget by leaving out the finest sizes (which cost the most points).
    while len(sizes) > 3 and _samples(lengths, sizes[-1] / 2) * len(sizes) > MAX_BOX_WORK:
        sizes.pop()
    if len(sizes) < 3:
        return None
    points = _sample(geometry.segments, sizes[-1] / 2)
    points -= points.min(axis=0)
    extent = points.max(axis=0)
    counts = _box_counts(points, sizes, extent)
    eps_array = np.asarray(sizes)
    slope, r_squared = _fit(-np.log(eps_array), np.log(np.asarray(counts, dtype=float)))
    caveat = _poor_fit(r_squared, MIN_BOX_R_SQUARED)
    return DimensionFit(slope, r_squared, sizes[-1], sizes[0], len(sizes), caveat)


def _box_counts(points: np.ndarray, sizes: list[float], extent: np.ndarray) -> list[int]:
    """How many boxes of each side in ``sizes`` (halving, from the largest) hold a point;
    points on the far sides of the extent belong to the last box, as a closed interval
    would have it.

    The points are put in the finest boxes once; a box twice as large is the finest ones
    shifted right by a bit, exactly (the sides are the finest times powers of two, so
    ``floor(p / 2e) == floor(p / e) // 2`` in floats too), so each coarser count takes
    the distinct finest boxes, far fewer than the points."""
    cells = np.floor(points / sizes[-1]).astype(np.int64)
    columns, rows = (int(c) + 1 for c in cells.max(axis=0))  # a box as one number
    finest = np.stack(
        np.divmod(_distinct(cells[:, 0] * rows + cells[:, 1], columns * rows), rows), axis=1
    )
    counts = []
    for shift, eps in enumerate(reversed(sizes)):
        last = np.maximum(np.ceil(extent / eps * (1 - 1e-12)).astype(np.int64) - 1, 0)
        cells = np.minimum(finest >> shift, last)
        height = int(last[1]) + 1
        keys = cells[:, 0] * height + cells[:, 1]
        counts.append(_distinct(keys, (int(last[0]) + 1) * height).size)
    return counts[::-1]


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
