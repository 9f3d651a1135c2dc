"""vpype's merging of strokes that meet end to end (``linemerge``), stroke for stroke, its
KD-tree asked about many stroke ends at once rather than one a step.

vpype merges a layer's strokes one at a time. It takes the first stroke left and asks a
KD-tree of the strokes' starts, and one of their ends, for the nearest stroke left within
the tolerance of the stroke's end (then of its start); it joins the one found, reversed
where its end was the nearer, and asks again from the new end. Each question is a call of
scipy's query from Python, tens of microseconds, and a plant's page asks tens of thousands.

Every point it asks about is an end of one of the strokes, so here the same trees (built
from the same points) are asked about the ends of a block of strokes at once, and the walk
only reads the answers: the same candidates in the same order, hence the same choices,
ties between the strokes of a branch point included. Where vpype rebuilds its trees (each
candidate asked for already taken) these are rebuilt too. A test holds the result to
vpype's own, line for line.
"""

from __future__ import annotations

from collections import OrderedDict
from typing import Any

import numpy as np

__all__ = ["CANDIDATES", "merge"]

#: How many candidates vpype's index asks its trees for within the tolerance.
CANDIDATES = 50
#: Strokes whose ends are asked about in one query of the trees.
BLOCK = 1024
#: Blocks of answers kept at once (the walk mostly stays among strokes drawn together).
KEPT = 4

# A point the walk asks about: (the index's generation, stroke position, its end: 0 the
# start, 1 the end, the point itself).
Point = tuple[int, int, int, complex]


def merge(collection: Any, tolerance: float) -> None:
    """Merge in place the strokes of ``collection`` (a vpype ``LineCollection``) whose ends
    are within ``tolerance`` of each other, reversing a stroke where that joins it: what
    ``collection.merge(tolerance, flip=True)`` does, stroke for stroke."""
    if len(collection.lines) < 2:
        return
    index = _Index(collection.lines, tolerance)
    merged = []
    while index.left:
        at = index.pop_front()
        first = index.line(at)
        head, tail = index.point(at, 0), index.point(at, 1)
        before, after = [], []  # the strokes joined at the head and at the tail, in turn
        while True:
            found, reverse = index.nearest(tail)
            if found is not None:
                after.append((index.line(found), reverse))
                tail = index.point(found, 0 if reverse else 1)
                continue
            found, reverse = index.nearest(head)
            if found is not None:  # a start near the head joins reversed, an end as it is
                before.append((index.line(found), not reverse))
                head = index.point(found, 0 if reverse else 1)
                continue
            break
        merged.append(_joined([*reversed(before), (first, False), *after]))
    collection._lines = merged  # vpype's merge replaces the list too


def _joined(pieces: list[tuple[np.ndarray, bool]]) -> np.ndarray:
    """The stroke made of ``pieces`` (each reversed where flagged), one after the other."""
    if len(pieces) == 1 and not pieces[0][1]:
        return pieces[0][0]
    return np.concatenate([line[::-1] if flip else line for line, flip in pieces])


class _Index:
    """vpype's ``LineIndex`` of strokes (a tree of their starts and one of their ends, which
    of them are left), the candidates near each end asked for a block of strokes at once."""

    def __init__(self, lines: list[np.ndarray], tolerance: float) -> None:
        self.tolerance = tolerance
        self.generation = -1
        self._build([line for line in lines if len(line)])

    def _build(self, lines: list[np.ndarray]) -> None:
        """Index ``lines``, all of them left (vpype's ``_make_index``)."""
        from scipy.spatial import KDTree  # vpype's own index

        self.lines = lines
        self.available = [True] * len(lines)
        self.left, self.first = len(lines), 0
        self.ends = np.array([[line[0] for line in lines], [line[-1] for line in lines]])
        self.ends = self.ends.reshape(2, len(lines))
        self.trees = [KDTree(np.stack([e.real, e.imag], axis=1)) for e in self.ends]
        self.generation += 1
        self.blocks: OrderedDict[int, list[_Answers]] = OrderedDict()

    def _reindex(self) -> None:
        """Index again only the strokes left (vpype's ``_reindex``): its trees are rebuilt
        from them, and their positions change."""
        self._build([line for line, left in zip(self.lines, self.available, strict=True) if left])

    def point(self, position: int, end: int) -> Point:
        """The start (``end`` 0) or end (1) of the stroke at ``position``."""
        return (self.generation, position, end, complex(self.ends[end, position]))

    def line(self, position: int) -> np.ndarray:
        """The stroke at ``position``."""
        return self.lines[position]

    def pop_front(self) -> int:
        """The first stroke left, now taken."""
        while not self.available[self.first]:
            self.first += 1
        self._take(self.first)
        return self.first

    def _take(self, position: int) -> None:
        self.available[position] = False
        self.left -= 1

    def nearest(self, point: Point) -> tuple[int | None, bool]:
        """The stroke left to join at ``point`` and whether its end (not its start) is
        what is near, now taken; None where none is within the tolerance (vpype's
        ``find_nearest_within``)."""
        while True:
            row, answers = self._answers(point)
            found = [each.first_left(row, self.available) for each in answers]
            if _FULL not in found:
                break
            self._reindex()  # every candidate asked for in a tree is taken
        start, end = found
        if end is None or (start is not None and not end[1] < start[1]):
            chosen, reverse = start, False
        else:
            chosen, reverse = end, True
        if chosen is None:
            return None, False
        self._take(chosen[0])
        return chosen[0], reverse

    def _answers(self, point: Point) -> tuple[int, list[_Answers]]:
        """The candidates near ``point`` in each tree, as a row of answers: its block's
        where it is an end of a stroke of this index, else asked for alone."""
        generation, position, end, value = point
        if generation != self.generation:
            alone = np.array([[value.real, value.imag]])
            return 0, [self._ask(tree, alone) for tree in self.trees]
        block, row = divmod(position, BLOCK)
        if block not in self.blocks:
            if len(self.blocks) == KEPT:
                self.blocks.popitem(last=False)
            ends = self.ends[:, block * BLOCK : (block + 1) * BLOCK].reshape(-1)
            asked = np.stack([ends.real, ends.imag], axis=1)
            self.blocks[block] = [self._ask(tree, asked) for tree in self.trees]
        self.blocks.move_to_end(block)
        rows = min(BLOCK, len(self.lines) - block * BLOCK)  # the block's starts, then ends
        return row + end * rows, self.blocks[block]

    def _ask(self, tree: Any, points: np.ndarray) -> _Answers:
        """``tree``'s candidates within the tolerance of each of ``points``, nearest first
        (vpype's query: the same ``k`` and bound, so the same candidates in its order)."""
        distances, found = tree.query(points, k=CANDIDATES, distance_upper_bound=self.tolerance)
        within = ~np.isinf(distances)
        counts = np.count_nonzero(within, axis=1)
        offsets = np.concatenate([[0], np.cumsum(counts)]).tolist()
        return _Answers(found[within].tolist(), distances[within].tolist(), offsets)


#: What :meth:`_Answers.first_left` gives where all of as many candidates as were asked for
#: are taken: vpype then rebuilds its index, as others may be further.
_FULL = (-1, 0.0)


class _Answers:
    """Candidates of many points in one tree: point ``i``'s, nearest first, are the
    positions ``found[offsets[i]:offsets[i + 1]]``, at ``distances`` alike."""

    def __init__(self, found: list[int], distances: list[float], offsets: list[int]) -> None:
        self.found, self.distances, self.offsets = found, distances, offsets

    def first_left(self, i: int, available: list[bool]) -> tuple[int, float] | None:
        """Point ``i``'s nearest candidate still ``available`` and its distance; None where
        none is, :data:`_FULL` where none is and all that were asked for were found."""
        start, stop = self.offsets[i], self.offsets[i + 1]
        for j in range(start, stop):
            if available[self.found[j]]:
                return self.found[j], self.distances[j]
        return _FULL if stop - start == CANDIDATES else None
