"""Geometry: what the turtle drew, as numpy arrays in y-up mathematical coordinates.

The turtle's path is kept as its vertices, where it stood after each step, and the indices
of the steps that drew: segment i runs from ``vertices[draws[i] - 1]`` to
``vertices[draws[i]]``. A curve of N segments costs N + 1 points, not 2N, and the
``(N, 2, 2)`` array of segments is built only when asked for.

Drawings made with ABOP's drawing symbols carry more: each segment's width (a multiple of
the style's stroke width) and colour (an index into the style's palette), and filled
polygons; plain drawings leave these empty, and measurement never looks at them.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..rewriting.budget import MAX_COORDINATE

__all__ = ["GRID_OFFSET", "Bounds", "Geometry", "Polygon", "fingerprint", "polylines", "run_starts"]


#: Where a fingerprint's grid cells begin, in cells. Drawings are full of coordinates that
#: are exact halves, quarters, ... of their size; rounding those to the nearest cell would
#: put them on a cell's edge, where float noise decides the cell. Shifted by an irrational
#: part of a cell, they lie far from every edge.
GRID_OFFSET = (5**0.5 - 1) / 2


@dataclass(frozen=True)
class Bounds:
    """The smallest box, sides parallel to the axes, that holds a drawing."""

    xmin: float
    ymin: float
    xmax: float
    ymax: float

    @property
    def width(self) -> float:
        """The extent along x."""
        return self.xmax - self.xmin

    @property
    def height(self) -> float:
        """The extent along y."""
        return self.ymax - self.ymin

    @property
    def size(self) -> float:
        """The longer side: the scale that tolerances are taken relative to."""
        return max(self.width, self.height)

    def text(self) -> str:
        """``[xmin, xmax] x [ymin, ymax]``, float noise far below the drawing's size shown
        as 0."""
        values = [self.xmin, self.xmax, self.ymin, self.ymax]
        noise = 1e-12 * max(abs(v) for v in values)
        a, b, c, d = (0.0 if abs(v) <= noise else v for v in values)
        return f"[{a:.4g}, {b:.4g}] x [{c:.4g}, {d:.4g}]"

    def union(self, other: Bounds) -> Bounds:
        """The smallest box holding both."""
        return Bounds(
            min(self.xmin, other.xmin),
            min(self.ymin, other.ymin),
            max(self.xmax, other.xmax),
            max(self.ymax, other.ymax),
        )


@dataclass(frozen=True, eq=False)
class Polygon:
    """A filled polygon, ``points (K, 2)``, in colour ``color`` of the palette."""

    points: np.ndarray
    color: int = 0


@dataclass(frozen=True, eq=False)
class Geometry:
    """Drawn segments (``vertices`` and ``draws``, or :attr:`segments`), leaf points
    ``(M, 2)``, and where the turtle started and ended (position and heading in degrees);
    per segment ``widths`` and ``colors`` where they vary, and ``polygons``."""

    vertices: np.ndarray
    draws: np.ndarray
    leaves: np.ndarray
    start: tuple[float, float] = (0.0, 0.0)
    end: tuple[float, float] = (0.0, 0.0)
    start_heading: float = 0.0
    end_heading: float = 0.0
    widths: np.ndarray | None = None
    colors: np.ndarray | None = None
    polygons: tuple[Polygon, ...] = ()

    def __repr__(self) -> str:
        """One line: what it holds and where, never its arrays.

        >>> Geometry.from_segments([[[0, 0], [1, 0]], [[1, 0], [1, 2]]])
        Geometry(2 segments, 0 leaves, bounds [0, 1] x [0, 2])
        """
        bounds = self.bounds()
        where = "" if bounds is None else f", bounds {bounds.text()}"
        extras = f", {len(self.polygons):,} polygons" if self.polygons else ""
        count = self.segment_count
        leaves = int(self.leaves.shape[0])
        return (
            f"Geometry({count:,} segment{'' if count == 1 else 's'}, {leaves:,} "
            f"lea{'f' if leaves == 1 else 'ves'}{extras}{where})"
        )

    @property
    def styled(self) -> bool:
        """Whether segments differ in width or colour, or there are polygons."""
        return self.widths is not None or self.colors is not None or bool(self.polygons)

    @classmethod
    def from_segments(cls, segments: np.ndarray, leaves: np.ndarray | None = None) -> Geometry:
        """A geometry of the given ``(N, 2, 2)`` segments (and leaves)."""
        segments = np.asarray(segments, dtype=np.float64).reshape(-1, 2, 2)
        vertices = segments.reshape(-1, 2)
        draws = np.arange(1, vertices.shape[0], 2)
        start = (float(vertices[0, 0]), float(vertices[0, 1])) if vertices.size else (0.0, 0.0)
        end = (float(vertices[-1, 0]), float(vertices[-1, 1])) if vertices.size else (0.0, 0.0)
        points = np.zeros((0, 2)) if leaves is None else np.asarray(leaves, dtype=np.float64)
        return cls(vertices, draws, points, start, end)

    @classmethod
    def empty(cls) -> Geometry:
        """A geometry that draws nothing, standing at the origin."""
        return cls(np.zeros((1, 2)), np.zeros(0, dtype=np.int64), np.zeros((0, 2)))

    def within_range(self) -> bool:
        """Whether every point is finite and within :data:`MAX_COORDINATE` of the origin."""
        arrays = [self.vertices, self.leaves]
        if self.polygons:  # their points together: a plant has thousands of small ones
            arrays.append(np.concatenate([p.points for p in self.polygons]))
        return all(
            bool(np.all(np.abs(a) <= MAX_COORDINATE)) for a in arrays if a.size
        )  # NaN compares false, so it fails too

    @property
    def segment_count(self) -> int:
        """How many segments are drawn."""
        return int(self.draws.shape[0])

    @property
    def is_empty(self) -> bool:
        """Whether nothing is drawn: no segment, leaf or polygon."""
        return self.segment_count == 0 and self.leaves.shape[0] == 0 and not self.polygons

    @cached_property
    def _every_step_draws(self) -> bool:
        """Whether ``draws`` is 1..N: each vertex ends the segment from the one before."""
        return self.segment_count == int(self.vertices.shape[0]) - 1

    @property
    def starts(self) -> np.ndarray:
        """Where each segment begins, ``(N, 2)``."""
        if self._every_step_draws:
            return self.vertices[:-1]
        starts: np.ndarray = self.vertices[self.draws - 1]
        return starts

    @property
    def ends(self) -> np.ndarray:
        """Where each segment ends, ``(N, 2)``."""
        if self._every_step_draws:
            return self.vertices[1:]
        ends: np.ndarray = self.vertices[self.draws]
        return ends

    def first_point(self) -> np.ndarray:
        """Where the first segment starts (there must be one)."""
        point: np.ndarray = self.vertices[self.draws[0] - 1]
        return point

    def last_point(self) -> np.ndarray:
        """Where the last segment ends (there must be one)."""
        point: np.ndarray = self.vertices[self.draws[-1]]
        return point

    @cached_property
    def segments(self) -> np.ndarray:
        """The segments as ``(N, 2, 2)``: segment, start/end, x/y."""
        return np.stack([self.starts, self.ends], axis=1)

    def lengths(self) -> np.ndarray:
        """The length of each segment."""
        delta = self.ends - self.starts
        lengths: np.ndarray = np.sqrt(np.einsum("ij,ij->i", delta, delta))
        return lengths

    def length(self) -> float:
        """Total drawn length."""
        return float(self.lengths().sum()) if self.segment_count else 0.0

    def points(self) -> np.ndarray:
        """Every segment end point and leaf, ``(K, 2)``."""
        return np.concatenate([self.starts, self.ends, self.leaves, *self._polygon_points()])

    def _polygon_points(self) -> list[np.ndarray]:
        return [polygon.points for polygon in self.polygons]

    def bounds(self) -> Bounds | None:
        """The smallest axis-aligned box holding every drawn point; None if nothing is drawn."""
        return self._bounds

    @cached_property
    def _bounds(self) -> Bounds | None:
        if self.is_empty:
            return None
        if self._every_step_draws:
            parts = [self.vertices, self.leaves]
        else:
            parts = [self.starts, self.ends, self.leaves]
        if self.polygons:  # all at once: a plant has thousands, of a few points each
            parts.append(np.concatenate(self._polygon_points()))
        # Column by column: numpy reduces a strided column far faster than along axis 0.
        x = [p[:, 0] for p in parts if p.size]
        y = [p[:, 1] for p in parts if p.size]
        return Bounds(
            min(float(c.min()) for c in x),
            min(float(c.min()) for c in y),
            max(float(c.max()) for c in x),
            max(float(c.max()) for c in y),
        )

    @cached_property
    def _run_starts(self) -> np.ndarray:
        """The segments that do not start where the one before ended (segment 0 included)."""
        if self._every_step_draws:
            return np.zeros(min(1, self.segment_count), dtype=np.int64)
        return run_starts(self.starts, self.ends)

    @property
    def run_count(self) -> int:
        """How many polylines :meth:`paths` gives (runs of joined segments)."""
        return int(self._run_starts.size)

    @property
    def path_points(self) -> int:
        """How many points :meth:`paths` gives, without making them."""
        return self.segment_count + self.run_count

    def paths(self) -> tuple[np.ndarray, np.ndarray]:
        """The segments as polylines laid end to end: ``(points (P, 2), firsts)``, where
        polyline k begins at ``points[firsts[k]]`` and runs to the next one's beginning. A
        polyline continues while each segment starts exactly where the one before ended."""
        if self._every_step_draws:
            return self.vertices, self._run_starts.copy()
        return polylines(self.starts, self.ends, self._run_starts)

    def path(self) -> np.ndarray | None:
        """The drawing as one polyline ``(K, 2)`` if its segments join end to end, else None."""
        points, firsts = self.paths()
        return points if firsts.size == 1 else None

    def runs(self) -> list[np.ndarray]:
        """The polylines of :meth:`paths`, each ``(K_i, 2)``."""
        points, firsts = self.paths()
        return np.split(points, firsts[1:]) if firsts.size else []

    def transformed(self, degrees: float, offset: tuple[float, float] = (0.0, 0.0)) -> Geometry:
        """This geometry rotated by ``degrees`` about the origin, then translated."""
        theta = np.deg2rad(degrees)
        rotation = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
        shift = np.asarray(offset, dtype=np.float64)

        def move(p: np.ndarray) -> np.ndarray:
            moved: np.ndarray = p @ rotation.T + shift
            return moved

        start, end = move(np.asarray(self.start)), move(np.asarray(self.end))
        return Geometry(
            move(self.vertices),
            self.draws,
            move(self.leaves),
            (float(start[0]), float(start[1])),
            (float(end[0]), float(end[1])),
            self.start_heading + degrees,
            self.end_heading + degrees,
            self.widths,
            self.colors,
            tuple(Polygon(move(p.points), p.color) for p in self.polygons),
        )


def run_starts(starts: np.ndarray, ends: np.ndarray, cuts: np.ndarray | None = None) -> np.ndarray:
    """The segments (``starts[i] -> ends[i]``) that begin a polyline: the first, each that
    does not start exactly where the one before ended, and each after the first that
    ``cuts`` (a flag for each) marks."""
    breaks = np.any(starts[1:] != ends[:-1], axis=1)
    if cuts is not None:
        breaks |= cuts
    first = np.zeros(min(1, len(starts)), dtype=np.int64)
    return np.concatenate([first, np.flatnonzero(breaks) + 1])


def polylines(
    starts: np.ndarray, ends: np.ndarray, runs: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Segments laid end to end as polylines, each of the segments ``runs`` beginning one
    (:func:`run_starts`): ``(points (P, 2), firsts)`` as :meth:`Geometry.paths` gives them."""
    count = len(starts)
    is_first = np.zeros(count, dtype=bool)
    is_first[runs] = True
    # Segment i's end goes after i ends and as many starts as have begun by then.
    at = np.arange(count) + np.cumsum(is_first)
    points = np.empty((count + runs.size, 2))
    points[at] = ends
    firsts = at[runs] - 1
    points[firsts] = starts[runs]
    return points, firsts


def fingerprint(geometry: Geometry, digits: int = 6) -> str:
    """A hash of the drawing ``geometry``: every segment and leaf, in coordinates relative
    to the drawing's bounds, rounded to ``digits`` decimals of its size. Equal drawings at
    any scale or position give equal fingerprints; float noise far below the rounding
    does not change it."""
    digest = hashlib.sha256(f"{geometry.segment_count} {geometry.leaves.shape[0]};".encode())
    bounds = geometry.bounds()
    if bounds is not None:
        origin = np.asarray([bounds.xmin, bounds.ymin])
        unit = bounds.size or 1.0
        for points in (
            geometry.segments.reshape(-1, 2),
            geometry.leaves,
            *geometry._polygon_points(),
        ):
            grid = np.floor((points - origin) / unit * 10**digits + GRID_OFFSET)
            digest.update(grid.astype("<i8").tobytes())
    if geometry.widths is not None:
        digest.update(b"widths" + np.round(geometry.widths, digits).astype("<f8").tobytes())
    if geometry.colors is not None:
        digest.update(b"colors" + geometry.colors.astype("<i8").tobytes())
    for polygon in geometry.polygons:
        digest.update(f"polygon {len(polygon.points)} {polygon.color};".encode())
    return digest.hexdigest()
