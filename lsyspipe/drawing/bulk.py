"""The pen's words in bulk: numpy over all their modules at once, with the pen's own
numbers, bit for bit.

The pen (:mod:`lsyspipe.drawing.pen`) follows a word one module at a time, which makes a
word of a hundred thousand modules slow (the row of trees at n = 8). :func:`run` makes the
same :class:`~lsyspipe.drawing.geometry.Geometry` from arrays for a word whose symbols
draw, move, turn, branch, mark leaves, set the line width to a number (``!(w)``), take the
next colour (``'``) and make polygons (``{ . }``, none inside another), a module's first
argument in place of an action's number. It says None for any other word (a width scaled,
a colour set by number, a cut, swapped turns, a step scaled, a bracket that does not
close), and the pen follows it.

Every part of the state is summed as the pen sums it, one operation after another, so that
every number is the pen's (``np.cumsum`` adds one after another):

- **Without brackets** the heading is a running sum of the turns from the start heading, the
  position one of the steps from the origin; the width is what the last ``!(w)`` set, the
  colour how many ``'`` came before, the polygon the one the last ``{`` opened.
- **With brackets** a ``]`` restores its ``[``: each branch as the word runs it is an
  *instance*, and the state along it is the state at its ``[``, then what each of its own
  operations adds, one after another, whatever its branches did in between (they are
  instances of their own). So each instance is a row of a table, its start then its
  operations, summed along the rows, level by level (:class:`_Instances`). The turtle's
  corrections at each ``]`` (:mod:`lsyspipe.drawing.branches`) are exact in whole quanta,
  but not the pen's numbers to the last bit.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..spec.actions import KINDS, Action, turn
from ..spec.model import Spec
from ..spec.modules import ModuleWord
from .geometry import Geometry, Polygon

__all__ = ["run"]

NONE, DRAW, MOVE, TURN, PUSH, POP, LEAF, WIDTH, NEXT_COLOR, BEGIN, VERTEX, END = range(12)

#: Each kind of action the bulk pen does, by its code (a module's symbol does at most one).
CODES = {
    "draw": DRAW,
    "move": MOVE,
    "left": TURN,
    "right": TURN,
    "reverse": TURN,
    "turn": TURN,
    "push": PUSH,
    "pop": POP,
    "leaf": LEAF,
    "width": WIDTH,
    "next_color": NEXT_COLOR,
    "begin_polygon": BEGIN,
    "vertex": VERTEX,
    "end_polygon": END,
}


def run(
    spec: Spec,
    actions: Mapping[str, tuple[Action, ...]],
    word: bytes | ModuleWord,
    step: float,
    heading: float,
    origin: tuple[float, float] = (0.0, 0.0),
) -> Geometry | None:
    """What the pen draws of ``word``, made in bulk; None where the pen must follow it (see
    the module's docstring), or where the drawing leaves the range of floating-point
    numbers (the pen says so)."""
    symbols = _symbols(word)
    table = None if symbols is None else _Table.of(spec, actions, symbols)
    if symbols is None or table is None:
        return None
    codes = table.codes[symbols]
    arguments = _first_arguments(word, codes)
    given = ~np.isnan(arguments)
    # A step's length, a turn's degrees, a width: the module's argument or the action's own.
    lengths = step * np.where(given, arguments, 1.0)
    numbers = np.where(given, arguments * table.signs[symbols], table.numbers[symbols])
    numbers = np.where((codes == DRAW) | (codes == MOVE), lengths, numbers)
    if np.isnan(numbers[codes == WIDTH]).any() or given[codes == NEXT_COLOR].any():
        return None  # a width scaled, a colour set by number: the pen's
    try:
        tree = _Instances.of(codes)
    except _Unbalanced:  # the pen says where
        return None
    with np.errstate(all="ignore"):
        if tree is None:
            followed = _straight(codes, numbers, heading, origin)
        else:
            followed = _branched(codes, numbers, heading, origin, tree)
    if not followed.finite():
        return None
    polygons = _polygons(codes, followed.dots, followed.colors)
    if polygons is None:
        return None
    draws = np.flatnonzero(codes == DRAW)
    colors = None if followed.colors is None else followed.colors[draws]
    return Geometry(
        followed.vertices,
        followed.ends,
        followed.leaves,
        origin,
        followed.end,
        heading,
        followed.end_heading,
        None if followed.widths is None or (followed.widths == 1.0).all() else followed.widths,
        colors if colors is not None and colors.any() else None,
        polygons,
    )


@dataclass
class _Followed:
    """What following a word found: the drawn segments' vertices as the pen lays them out
    and the index of each segment's end among them (:func:`_vertices`), where each leaf and
    each polygon's ``.`` stood, where the turtle ends and its heading there, each drawn
    segment's width (None where no ``!`` sets one) and each module's colour index (None
    without any ``'``)."""

    vertices: np.ndarray
    ends: np.ndarray
    leaves: np.ndarray
    dots: np.ndarray
    end: tuple[float, float]
    end_heading: float
    widths: np.ndarray | None
    colors: np.ndarray | None

    def finite(self) -> bool:
        return bool(
            np.isfinite(self.vertices).all()
            and math.isfinite(self.end_heading)
            and math.isfinite(self.end[0] + self.end[1])
        )


def _straight(
    codes: np.ndarray, numbers: np.ndarray, heading: float, origin: tuple[float, float]
) -> _Followed:
    """A word without brackets: the heading after 0, 1, ... turns and the position after
    0, 1, ... steps, each summed from the start one after another, as the pen sums them."""
    steps = np.flatnonzero((codes == DRAW) | (codes == MOVE))
    turns = np.where(codes == TURN, numbers, 0.0)  # adding 0 leaves a sum as it is
    headings = np.cumsum(np.concatenate([[heading], turns]))  # before each module, and the end
    radians = np.radians(headings[steps])
    lengths = numbers[steps]
    moves = np.empty(steps.size + 1, dtype=np.complex128)  # x + iy: each part summed alone
    moves[0] = complex(*origin)
    moves.real[1:] = lengths * np.cos(radians)
    moves.imag[1:] = lengths * np.sin(radians)
    points = np.cumsum(moves).view(np.float64).reshape(-1, 2)  # after 0, 1, ... steps
    xs, ys = points[:, 0], points[:, 1]

    def at(kind: int) -> np.ndarray:  # where each module of ``kind`` stands
        return points[np.searchsorted(steps, np.flatnonzero(codes == kind))]

    drawn = np.flatnonzero(codes[steps] == DRAW)
    draws = steps[drawn]
    widths = None
    sets = np.flatnonzero(codes == WIDTH)
    if sets.size:  # the width the last ! before each drawn segment set, 1 before any
        last = np.searchsorted(sets, draws) - 1
        widths = np.where(last >= 0, numbers[sets][np.maximum(last, 0)], 1.0)
    counted = (codes == NEXT_COLOR).astype(np.int64)
    colors = np.cumsum(counted) - counted if counted.any() else None  # the ' before each
    if drawn.size == steps.size:  # every step draws: one line, its points the vertices
        vertices, ends = points, np.arange(1, steps.size + 1)
    else:
        vertices, ends = _vertices(points[drawn], points[drawn + 1], origin)
    return _Followed(
        vertices,
        ends,
        at(LEAF),
        at(VERTEX),
        (float(xs[-1]), float(ys[-1])),
        float(headings[-1]),
        widths,
        colors,
    )


def _branched(
    codes: np.ndarray,
    numbers: np.ndarray,
    heading: float,
    origin: tuple[float, float],
    tree: _Instances,
) -> _Followed:
    """A word with brackets: each part of the state summed along each instance from the
    state at its ``[`` (:meth:`_Instances.running`), as the pen sums it."""
    headings = tree.running(np.where(codes == TURN, numbers, 0.0), heading)[1]
    steps = (codes == DRAW) | (codes == MOVE)
    radians = np.radians(headings[steps])  # a step turns nothing: the heading it takes
    moves = np.zeros(codes.size, dtype=np.complex128)  # x + iy: each part summed alone
    moves.real[steps] = numbers[steps] * np.cos(radians)
    moves.imag[steps] = numbers[steps] * np.sin(radians)
    before, after = (
        values.view(np.float64).reshape(-1, 2) for values in tree.running(moves, complex(*origin))
    )
    draws = np.flatnonzero(codes == DRAW)
    widths = None
    if (codes == WIDTH).any():
        widths = tree.latest(np.where(codes == WIDTH, numbers, math.nan), 1.0)[draws]
    colors = None
    if (codes == NEXT_COLOR).any():
        counted = (codes == NEXT_COLOR).astype(np.float64)  # whole numbers: summed exactly
        colors = tree.running(counted, 0.0)[1].astype(np.int64)
    last = tree.last_at_top
    end = origin if last < 0 else (float(after[last, 0]), float(after[last, 1]))
    return _Followed(
        *_vertices(before[draws], after[draws], origin),
        after[codes == LEAF],
        after[codes == VERTEX],
        end,
        heading if last < 0 else float(headings[last]),
        widths,
        colors,
    )


class _Unbalanced(Exception):
    """A ``]`` with nothing to close, or a ``[`` never closed."""


class _Instances:
    """The instances of a word with brackets, level by level: each operation belongs to the
    instance it runs in (a ``[`` to the one around the branch it opens, a ``]`` to the
    branch it closes), and within it has a place, 1, 2, ...; place 0 is the instance's
    start, the state at its ``[`` (for the top level, the state the word starts in).

    A part of the state is then, along each instance, its start and then what each of its
    operations adds, summed one after another: rows of a table, one an instance, summed
    along the rows (``np.cumsum`` of a row adds one after another, as the pen does). Level
    by level, each level's starts are read from the level above. Rows are grouped by
    length, each group as wide as its longest row, so that a few long rows do not widen
    every other."""

    def __init__(self, levels: list[list[_Rows]], last_at_top: int) -> None:
        self.levels = levels
        self.last_at_top = last_at_top  # the last operation at the top level, -1 for none

    @classmethod
    def of(cls, codes: np.ndarray) -> _Instances | None:
        """The instances of the operations ``codes``, None without brackets; refused
        (:class:`_Unbalanced`) where a ``]`` has nothing to close or a ``[`` is never
        closed."""
        pushes, pops = codes == PUSH, codes == POP
        if not pushes.any() and not pops.any():
            return None
        change = pushes.astype(np.int64) - pops
        after = np.cumsum(change)
        if after.min() < 0 or after[-1] != 0:
            raise _Unbalanced
        depth = after - change  # the depth each operation runs at
        order = np.argsort(depth, kind="stable")  # level by level, in the word's order
        counts = np.bincount(depth)
        bounds = np.concatenate([[0], np.cumsum(counts)])
        levels, openers = [], np.zeros(0, dtype=np.int64)
        for d in range(counts.size):
            ops = order[bounds[d] : bounds[d + 1]]
            if d == 0:
                rows = np.zeros(ops.size, dtype=np.int64)
                parents = np.asarray([-1])
            else:  # each operation's instance: the last [ before it that opened this level
                rows = np.searchsorted(openers, ops) - 1
                parents = openers
            levels.append(_Rows.grouped(ops, rows, parents))
            openers = ops[pushes[ops]]
        top = order[: counts[0]]
        return cls(levels, int(top[-1]) if top.size else -1)

    def running(self, deltas: np.ndarray, initial: Any) -> tuple[np.ndarray, np.ndarray]:
        """The value before and after each operation of a part of the state that each
        operation adds ``deltas`` to, starting at ``initial``; a ``]`` leaves its branch's
        value, which the instance around it does not see."""
        before, after = np.empty_like(deltas), np.empty_like(deltas)
        for level in self.levels:
            for rows in level:
                stride = rows.width + 1
                table = np.zeros(rows.count * stride, dtype=deltas.dtype)
                table[::stride] = rows.starts(after, initial)
                table[rows.flat] = deltas[rows.ops]
                grid = table.reshape(rows.count, stride)
                np.cumsum(grid, axis=1, out=grid)
                after[rows.ops] = table[rows.flat]
                before[rows.ops] = table[rows.flat - 1]
        return before, after

    def latest(self, values: np.ndarray, initial: float) -> np.ndarray:
        """The value each operation sees of a part of the state that some operations set
        (``values``, NaN where one sets nothing): the last set in its instance up to it,
        else what its instance's ``[`` saw."""
        seen = np.empty_like(values)
        for level in self.levels:
            for rows in level:
                stride = rows.width + 1
                table = np.full(rows.count * stride, math.nan)
                table[::stride] = rows.starts(seen, initial)
                table[rows.flat] = values[rows.ops]
                grid = table.reshape(rows.count, stride)
                columns = np.where(np.isnan(grid), 0, np.arange(stride))
                np.maximum.accumulate(columns, axis=1, out=columns)
                seen[rows.ops] = np.take_along_axis(grid, columns, axis=1).reshape(-1)[rows.flat]
        return seen


@dataclass
class _Rows:
    """Instances of one level as rows of a table, ``width`` places and the start wide:
    the operations (``ops``, in the word's order), each one's index in the table read as
    one line (``flat``: its row times the row's length, plus its place), how many rows,
    and each row's opener (the ``[`` whose state it starts from, -1 for the top level)."""

    ops: np.ndarray
    flat: np.ndarray
    count: int
    width: int
    openers: np.ndarray

    @classmethod
    def grouped(cls, ops: np.ndarray, rows: np.ndarray, openers: np.ndarray) -> list[_Rows]:
        """The level's instances (``rows[k]``: the instance of ``ops[k]``, numbered as
        ``openers``) in groups of rows of about the same length (within a factor of 2)."""
        lengths = np.bincount(rows, minlength=openers.size)
        first = np.cumsum(lengths) - lengths
        place = np.arange(ops.size) - first[rows] + 1
        widest = int(lengths.max(initial=0))
        if widest * lengths.size <= 2 * ops.size + 64:  # one table will do
            return [cls(ops, rows * (widest + 1) + place, lengths.size, widest, openers)]
        group = np.ceil(np.log2(np.maximum(lengths, 1))).astype(np.int64)
        local = np.empty(lengths.size, dtype=np.int64)  # an instance's row in its group
        by_group = np.argsort(group[rows], kind="stable")  # in the word's order within each
        sizes = np.bincount(group[rows])
        bounds = np.concatenate([[0], np.cumsum(sizes)])
        found = []
        for g in np.flatnonzero(sizes).tolist():
            members = np.flatnonzero(group == g)
            local[members] = np.arange(members.size)
            mine = by_group[bounds[g] : bounds[g + 1]]
            width = int(lengths[members].max())
            flat = local[rows[mine]] * (width + 1) + place[mine]
            found.append(cls(ops[mine], flat, members.size, width, openers[members]))
        return found

    def starts(self, values: np.ndarray, initial: Any) -> Any:
        """Each row's start: ``values`` at its opener (found at the level above), or
        ``initial`` for the top level."""
        if self.openers.size and self.openers[0] < 0:
            return initial
        return values[self.openers]


def _symbols(word: bytes | ModuleWord) -> np.ndarray | None:
    """The word's symbols as bytes, None where one is not ASCII."""
    if isinstance(word, bytes):
        return np.frombuffer(word, dtype=np.uint8)
    try:
        return np.frombuffer(word.symbols.encode("ascii"), dtype=np.uint8)
    except UnicodeEncodeError:
        return None


class _Table:
    """What each symbol (a byte) does: an operation's code, its own number (NaN where it
    has none: a turn's degrees, a width) and what a module's argument is multiplied by in
    its place (-1 for a turn against the angle)."""

    def __init__(self) -> None:
        self.codes = np.full(128, NONE, dtype=np.uint8)
        self.numbers = np.full(128, math.nan)
        self.signs = np.ones(128)

    @classmethod
    def of(
        cls, spec: Spec, actions: Mapping[str, tuple[Action, ...]], symbols: np.ndarray
    ) -> _Table | None:
        """The table of the ``symbols`` a word has; None where one does more than one thing
        or anything but what the bulk pen does."""
        table = cls()
        for symbol in np.flatnonzero(np.bincount(symbols, minlength=128)).tolist():
            program = actions.get(chr(symbol), ())
            if len(program) > 1 or (program and program[0].kind not in CODES):
                return None
            if not program:
                continue
            action = program[0]
            table.codes[symbol] = code = CODES[action.kind]
            if code == TURN:
                table.numbers[symbol] = turn(action, spec.angle)[0]
                table.signs[symbol] = -1.0 if KINDS[action.kind].angles < 0 else 1.0
            elif action.value is not None:
                table.numbers[symbol] = action.value.value
        return table


def _first_arguments(word: bytes | ModuleWord, codes: np.ndarray) -> np.ndarray:
    """Each module's first argument, NaN where it has none (a word of symbols has none)."""
    if isinstance(word, bytes):
        return np.full(codes.size, math.nan)
    firsts: np.ndarray = word.first_arguments()
    return firsts


def _polygons(
    codes: np.ndarray, vertices: np.ndarray, colors: np.ndarray | None
) -> tuple[Polygon, ...] | None:
    """The polygons ``{ . }`` make from the points where the ``.`` stood (``vertices``), in
    the order they close, each of at least three points, in the colour at its ``{``; None
    where one opens inside another (the pen's). With none inside another, a ``{`` opens
    one and the next mark closes it where that is a ``}``; a ``}`` after a ``}`` has none
    to close and does nothing, as the pen's."""
    begins = codes == BEGIN
    if not begins.any():
        return ()
    marks = np.flatnonzero(begins | (codes == END))
    opening = begins[marks]
    if (opening[1:] & opening[:-1]).any():
        return None
    closed = opening & np.concatenate([~opening[1:], [False]])  # followed by a }
    mark = np.searchsorted(marks, np.flatnonzero(codes == VERTEX)) - 1  # the last before
    inside = (mark >= 0) & closed[np.maximum(mark, 0)]
    mark, points = mark[inside], vertices[inside]  # a new array: its pieces are theirs
    firsts = np.flatnonzero(np.diff(mark, prepend=-1))  # each polygon's first point
    lasts = np.append(firsts[1:], mark.size)
    shown = lasts - firsts >= 3
    firsts, lasts = firsts[shown].tolist(), lasts[shown].tolist()
    if colors is None:
        return tuple(Polygon(points[a:b]) for a, b in zip(firsts, lasts, strict=True))
    at = colors[marks[mark[firsts]]].tolist()  # the colour at each one's {
    return tuple(Polygon(points[a:b], c) for a, b, c in zip(firsts, lasts, at, strict=True))


def _vertices(
    starts: np.ndarray, ends: np.ndarray, origin: tuple[float, float]
) -> tuple[np.ndarray, np.ndarray]:
    """The vertices of drawn segments from ``starts`` to ``ends`` as the pen lays them out
    (from the origin, each start a vertex of its own only where the segment before did not
    end there), and the index of each segment's end among them."""
    previous = np.concatenate([np.asarray([origin], dtype=np.float64), ends[:-1]])
    apart = (starts != previous).any(axis=1)
    counts = apart.astype(np.int64) + 1
    at = np.cumsum(counts)  # each segment's end
    vertices = np.empty((int(at[-1]) + 1 if at.size else 1, 2))
    vertices[0] = origin
    vertices[at] = ends
    vertices[at[apart] - 1] = starts[apart]
    return vertices, at
