"""The turtle's sums inside brackets: a ``]`` must bring the turtle back to the state of
its ``[``, and both the heading and the position are running sums, so the ``]`` is given a
correction, minus what its branch added at the branch's own depth. Those sums are taken in
whole numbers (heading units, and positions in quanta) so that the correction is exact;
sorting the brackets stably by depth lines up each branch's own stretches
(:class:`Branches`, :func:`stretch_sums`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["ROW", "Branches", "put_rows", "running_sum", "running_total", "stretch_sums"]

#: Two int64 side by side, as one item: gathering and scattering rows is then one pass.
ROW = np.dtype((np.void, 16))


def put_rows(values: np.ndarray, index: np.ndarray, rows: np.ndarray) -> None:
    """``values[index] = rows``, for 1-d values or rows of two 8-byte numbers."""
    if values.ndim == 1:
        values[index] = rows
        return
    target = values.view(ROW).reshape(-1)
    target[index] = np.ascontiguousarray(rows, dtype=values.dtype).view(ROW).reshape(-1)


class Branches:
    """The ``[`` and ``]`` of a run of operations, and how to make each ``]`` restore.

    Between two brackets the turtle is at one depth: call what it adds to a sum there (turns,
    steps) that stretch's *run*, and say the run belongs to the bracket that ends it, at the
    depth before that bracket. A ``]`` must take back what its branch added at its own depth:
    the runs that end at its branch's ``[`` children and at the ``]`` itself. Sorted stably by
    that depth, those are exactly the runs after the ``]`` before it of the same depth, up to
    itself, so one ``cumsum`` in that order gives every branch's total.
    """

    def __init__(self, at: np.ndarray, pops: np.ndarray, depth: np.ndarray) -> None:
        """``at``: where each bracket is among the operations; ``pops``: whether it is a
        ``]``; ``depth``: the depth after it, never below 0."""
        self.at = at
        self.is_push = ~pops
        self.depth = depth
        # The depth of the run that ends at each bracket: one less after a [, one more.
        before = depth + (2 * pops.view(np.int8) - 1)
        deepest = int(before.max(initial=0))
        key = before.astype(np.min_scalar_type(deepest))  # bytes or 16-bit: radix sorts
        self.order = np.argsort(key, kind="stable")
        self.pops = np.flatnonzero(pops[self.order])  # in that order
        self.targets = self.order[self.pops]  # the same pops, among the brackets
        # Where each pop's depth begins in that order.
        sizes = np.bincount(key, minlength=deepest + 1)
        starts = np.cumsum(sizes) - sizes
        group = starts[key[self.targets]]
        previous = np.concatenate([[-1], self.pops[:-1]])
        # A branch's runs are (previous pop or group start, pop] in that order; as bounds of
        # a running sum with a leading zero:
        self.first = np.maximum(previous, group - 1) + 1
        self.last = self.pops + 1

    def correct(self, values: np.ndarray, ends: np.ndarray, modulus: int | None = None) -> None:
        """Give each ``]`` of ``values`` minus what its branch added at its own depth, modulo
        ``modulus`` if given, in place: the running sum of ``values`` is then the value each
        operation sees. ``ends[k]`` counts the values up to bracket k: up to and including a
        ``]``, which adds nothing itself, and up to a ``[`` (which may be among them, adding
        nothing, or not).

        Whole numbers are summed by differences of one running sum: exact. Floats are summed
        stretch by stretch (``np.add.reduceat``): a difference of two running sums over the
        whole word would lose the digits that the long sums carry."""
        if values.dtype.kind == "f":
            runs = stretch_sums(values, ends)
            ordered = runs[self.order]
            correction = -stretch_sums(ordered, self.last, self.first)
        else:  # whole units below ``modulus`` sum to at most size * modulus
            small = modulus is not None and values.size * modulus < 2**31
            wide = np.int32 if small else np.int64
            rest = values.shape[1:]  # (2,) for rows of (dx, dy)
            running = np.empty((values.shape[0] + 1, *rest), dtype=wide)
            running[0] = 0
            running_total(values, wide, out=running[1:])
            at = np.take(running, ends, axis=0)  # the running sum at each bracket
            runs = np.empty_like(at)  # what each run added
            runs[0] = at[0]
            np.subtract(at[1:], at[:-1], out=runs[1:])
            totals = np.zeros((ends.size + 1, *rest), dtype=wide)
            # Over the runs in depth order:
            running_total(np.take(runs, self.order, axis=0), wide, out=totals[1:])
            correction = np.take(totals, self.first, axis=0) - np.take(totals, self.last, axis=0)
            if modulus is not None:
                correction %= modulus
        put_rows(values, ends[self.targets] - 1, correction)

    def pushes_so_far(self) -> np.ndarray:
        """How many of the brackets up to each are ``[``: with k brackets, depth d, (k + d) / 2."""
        pushes: np.ndarray = (np.arange(1, self.depth.size + 1) + self.depth) >> 1
        return pushes

    def open(self) -> np.ndarray:
        """The ``[`` never closed (indices among the brackets), first to last."""
        if self.depth[-1] <= 0:
            return np.zeros(0, dtype=np.int64)
        lowest_after = np.minimum.accumulate(self.depth[::-1])[::-1]
        return np.flatnonzero(self.is_push & (lowest_after >= self.depth))


def stretch_sums(
    values: np.ndarray, ends: np.ndarray, starts: np.ndarray | None = None
) -> np.ndarray:
    """The sums of ``values[starts[k]:ends[k]]``; by default each stretch starts where the one
    before ended (the first at 0). Stretches may be empty, never overlap, and go in order."""
    sums = np.zeros(ends.size, dtype=values.dtype)
    if not ends.size or not ends[-1]:
        return sums
    if starts is None:  # back to back: reduceat sums from each start to the next
        starts = np.concatenate([[0], ends[:-1]])
        within = values[: ends[-1]]
        # Stretches that start at the very end are empty, and reduceat cannot take them.
        live = int(np.searchsorted(starts, within.size))
        sums[:live] = np.add.reduceat(within, starts[:live])
    else:  # with gaps: starts and ends interleaved, and a zero so that no index is past it
        bounds = np.empty(2 * ends.size, dtype=np.int64)
        bounds[0::2], bounds[1::2] = starts, ends
        padded = np.concatenate([values, np.zeros(1, values.dtype)])
        sums[:] = np.add.reduceat(padded, bounds)[0::2]
    sums[starts == ends] = 0  # reduceat gives the element itself for an empty stretch
    return sums


def running_sum(turns: np.ndarray, directions: int) -> np.ndarray:
    """The cumulative turn after each operation. In bytes when the directions divide 256
    (they wrap around by themselves); else whole units, each below ``directions``, sum to at
    most ``size * directions``."""
    if turns.dtype.kind == "f":
        return np.cumsum(turns)
    if 256 % directions == 0:
        return running_total(turns, np.uint8)
    wide = np.int32 if turns.size * directions < 2**31 else np.int64
    return running_total(turns, wide)


def running_total(
    values: np.ndarray, dtype: type[np.integer[Any]], out: np.ndarray | None = None
) -> np.ndarray:
    """``np.cumsum(values, axis=0, dtype=dtype, out=out)`` of whole numbers, faster in one
    dimension: numpy carries one running total from element to element, but two side by
    side (rows of two) at nearly the speed of one. So the even and the odd elements are
    summed apart, E and O, and then S[2i + 1] = E[i] + O[i] and S[2i] = S[2i + 1] - a[2i + 1]:
    exact in whole numbers (in bytes too, modulo 256)."""
    if out is None:
        out = np.empty(values.shape, dtype=dtype)
    if values.ndim != 1 or values.size < 2:
        return np.cumsum(values, axis=0, dtype=dtype, out=out)
    pairs = values.size // 2 * 2
    sums = out[:pairs].reshape(-1, 2)
    np.cumsum(values[:pairs].reshape(-1, 2), axis=0, dtype=dtype, out=sums)
    even, odd = sums[:, 0], sums[:, 1]
    np.add(odd, even, out=odd)
    np.subtract(odd, values[1:pairs:2], out=even, casting="unsafe")
    if pairs < values.size:  # as arrays: whole numbers wrap without a warning
        np.add(out[-2:-1], values[-1:], out=out[-1:], casting="unsafe")
    return out
