"""Geometry: what the turtle drew, as numpy arrays in y-up mathematical coordinates."""

from __future__ import annotations

import hashlib
import itertools
from dataclasses import dataclass

import numpy as np

__all__ = ["Bounds", "Geometry"]


@dataclass(frozen=True)
class Bounds:
    xmin: float
    ymin: float
    xmax: float
    ymax: float

    @property
    def width(self) -> float:
        return self.xmax - self.xmin

    @property
    def height(self) -> float:
        return self.ymax - self.ymin

    @property
    def size(self) -> float:
        """The longer side: the scale that tolerances are taken relative to."""
        return max(self.width, self.height)


@dataclass(frozen=True, eq=False)
class Geometry:
    """Drawn segments ``(N, 2, 2)`` (segment, start/end, x/y), leaf points ``(M, 2)``, and
    where the turtle started and ended (position and heading in degrees)."""

    segments: np.ndarray
    leaves: np.ndarray
    start: tuple[float, float] = (0.0, 0.0)
    end: tuple[float, float] = (0.0, 0.0)
    start_heading: float = 0.0
    end_heading: float = 0.0

    @classmethod
    def empty(cls) -> Geometry:
        return cls(np.zeros((0, 2, 2)), np.zeros((0, 2)))

    @property
    def segment_count(self) -> int:
        return int(self.segments.shape[0])

    @property
    def is_empty(self) -> bool:
        return self.segment_count == 0 and self.leaves.shape[0] == 0

    def length(self) -> float:
        """Total drawn length."""
        if self.segment_count == 0:
            return 0.0
        delta = self.segments[:, 1] - self.segments[:, 0]
        return float(np.hypot(delta[:, 0], delta[:, 1]).sum())

    def points(self) -> np.ndarray:
        """Every segment end point and leaf, ``(K, 2)``."""
        return np.concatenate([self.segments.reshape(-1, 2), self.leaves])

    def bounds(self) -> Bounds | None:
        """The smallest axis-aligned box holding every point; None for an empty drawing."""
        points = self.points()
        if points.shape[0] == 0:
            return None
        low, high = points.min(axis=0), points.max(axis=0)
        return Bounds(float(low[0]), float(low[1]), float(high[0]), float(high[1]))

    def runs(self) -> list[np.ndarray]:
        """The segments as polylines ``(K_i, 2)``: a run continues while each segment starts
        exactly where the one before ended."""
        if self.segment_count == 0:
            return []
        seg = self.segments
        breaks = np.flatnonzero(np.any(seg[1:, 0] != seg[:-1, 1], axis=1)) + 1
        bounds = np.concatenate([[0], breaks, [self.segment_count]])
        return [
            np.concatenate([seg[a:b, 0], seg[b - 1 : b, 1]])
            for a, b in itertools.pairwise(bounds.tolist())
        ]

    def fingerprint(self, digits: int = 6) -> str:
        """A hash of the drawing: every segment and leaf, in coordinates relative to the
        drawing's bounds, rounded to ``digits`` decimals of its size. Equal drawings at any
        scale or position give equal fingerprints; float noise far below the rounding does
        not change it."""
        digest = hashlib.sha256(f"{self.segment_count} {self.leaves.shape[0]};".encode())
        bounds = self.bounds()
        if bounds is not None:
            origin = np.asarray([bounds.xmin, bounds.ymin])
            unit = bounds.size or 1.0
            for points in (self.segments.reshape(-1, 2), self.leaves):
                grid = np.rint((points - origin) / unit * 10**digits).astype("<i8")
                digest.update(grid.tobytes())
        return digest.hexdigest()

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
            move(self.segments),
            move(self.leaves),
            (float(start[0]), float(start[1])),
            (float(end[0]), float(end[1])),
            self.start_heading + degrees,
            self.end_heading + degrees,
        )
