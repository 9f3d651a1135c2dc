"""The pen's unbranched words in bulk: numpy over all their modules at once, with the
pen's own numbers, bit for bit.

The pen (:mod:`lsyspipe.drawing.pen`) follows a word one module at a time, which makes a
word of a hundred thousand modules slow (the row of trees at n = 8). :func:`run` makes the
same :class:`~lsyspipe.drawing.geometry.Geometry` from arrays for a word without brackets
whose symbols draw, move, turn, mark leaves, set the line width to a number (``!(w)``),
take the next colour (``'``) and make polygons (``{ . }``, none inside another), a
module's first argument in place of an action's number. It says None for any other word
(a bracket, a width scaled, a colour set by number, a cut, swapped turns, a step scaled),
and the pen follows it.

Without brackets, the heading is a running sum of the turns from the start heading, and the
position a running sum of the steps from the origin: ``np.cumsum`` adds them one after
another, as the pen does, so every number is the pen's. (With brackets, a ``]`` restores
its ``[``; the turtle does that by corrections, in whole quanta, and its sums are exact,
but they are not the pen's to the last bit, so branched words stay the pen's.) The rest of
the state is what the last operation of its kind before a module left: the width the last
``!(w)`` set, the colour the ``'`` counted so far, the polygon the last ``{`` opened.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping

import numpy as np

from ..spec.actions import KINDS, Action, turn
from ..spec.model import Spec
from ..spec.modules import ModuleWord
from .geometry import Geometry, Polygon

__all__ = ["run"]

NONE, DRAW, MOVE, TURN, LEAF, WIDTH, NEXT_COLOR, BEGIN, VERTEX, END = range(10)

#: Each kind of action the bulk pen does, by its code (a module's symbol does at most one).
CODES = {
    "draw": DRAW,
    "move": MOVE,
    "left": TURN,
    "right": TURN,
    "reverse": TURN,
    "turn": TURN,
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
    if np.isnan(table.numbers[symbols[(codes == WIDTH) & ~given]]).any():
        return None  # a width scaled: the pen's
    if given[codes == NEXT_COLOR].any():
        return None  # a colour set by number: the pen's
    steps = np.flatnonzero((codes == DRAW) | (codes == MOVE))
    turns = np.flatnonzero(codes == TURN)
    with np.errstate(all="ignore"):
        degrees = np.where(
            given[turns],
            table.signs[symbols[turns]] * arguments[turns],
            table.numbers[symbols[turns]],
        )
        headings = np.cumsum(np.concatenate([[heading], degrees]))  # after 0, 1, ... turns
        radians = np.radians(headings[np.searchsorted(turns, steps)])
        lengths = step * np.where(given[steps], arguments[steps], 1.0)
        xs = np.cumsum(np.concatenate([[origin[0]], lengths * np.cos(radians)]))
        ys = np.cumsum(np.concatenate([[origin[1]], lengths * np.sin(radians)]))
    if not (np.isfinite(xs).all() and np.isfinite(ys).all() and np.isfinite(headings).all()):
        return None
    points = np.stack([xs, ys], axis=1)  # after 0, 1, ... steps

    def at(kind: int) -> np.ndarray:  # where each module of ``kind`` stands
        return points[np.searchsorted(steps, np.flatnonzero(codes == kind))]

    drawn = codes[steps] == DRAW
    draws = steps[drawn]
    colors = _colors(codes)
    polygons = _polygons(codes, at(VERTEX), colors)  # the colour at each { in it
    if polygons is None:
        return None
    vertices, draw_ends = _vertices(points, np.flatnonzero(drawn) + 1)
    return Geometry(
        vertices,
        draw_ends,
        at(LEAF),
        origin,
        (float(xs[-1]), float(ys[-1])),
        heading,
        float(headings[-1]),
        _widths(codes, arguments, table.numbers[symbols], draws),
        None if colors is None or not colors[draws].any() else colors[draws],
        polygons,
    )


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
    """Each module's first argument, NaN where it has none (a word of symbols has none): an
    argument is a finite number (an expression giving another is refused as it is made)."""
    if isinstance(word, bytes):
        return np.full(codes.size, math.nan)
    nan = math.nan
    firsts: np.ndarray = np.asarray([v[0] if v else nan for v in word.args], dtype=np.float64)
    return firsts


def _colors(codes: np.ndarray) -> np.ndarray | None:
    """The colour index at each module: how many ``'`` come before it; None without any."""
    counted = (codes == NEXT_COLOR).astype(np.int64)
    if not counted.any():
        return None
    colors: np.ndarray = np.cumsum(counted) - counted
    return colors


def _widths(
    codes: np.ndarray, arguments: np.ndarray, own: np.ndarray, draws: np.ndarray
) -> np.ndarray | None:
    """Each drawn segment's width, the one the last ``!`` before it set (1 before any);
    None where all are 1, as the pen's."""
    sets = np.flatnonzero(codes == WIDTH)
    if not sets.size:
        return None
    values = np.where(np.isnan(arguments[sets]), own[sets], arguments[sets])
    last = np.searchsorted(sets, draws) - 1
    widths = np.where(last >= 0, values[np.maximum(last, 0)], 1.0)
    return None if bool((widths == 1.0).all()) else widths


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
    mark, points = mark[inside], vertices[inside]
    # Each polygon's first point, and the end of the last one's.
    bounds = [*np.flatnonzero(np.diff(mark, prepend=-1)).tolist(), mark.size]
    polygons = []
    for first, last in itertools.pairwise(bounds):
        if last - first >= 3:
            color = 0 if colors is None else int(colors[marks[mark[first]]])
            polygons.append(Polygon(points[first:last].copy(), color))
    return tuple(polygons)


def _vertices(points: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The vertices of the segments drawn to ``points[ends]`` (each from the point before),
    as the pen lays them out: from the origin (``points[0]``), each segment's start a vertex
    of its own only where the segment before did not end there; and the index of each
    segment's end among them."""
    before = np.concatenate([[0], ends[:-1]])  # the point the segment before ended at
    apart = ends - 1 != before
    if apart.any():  # a move came between: the same point again only by coincidence
        where = np.flatnonzero(apart)
        apart[where] = (points[ends[where] - 1] != points[before[where]]).any(axis=1)
    if not apart.any():  # one unbroken line: the vertices are its points
        if ends.size == points.shape[0] - 1:
            return points, ends
        picked = np.concatenate([[0], ends])
        return points[picked], np.arange(1, ends.size + 1)
    counts = apart.astype(np.int64) + 1
    at = np.cumsum(counts)  # each segment's end among the vertices
    picked = np.repeat(ends, counts)
    picked[at[apart] - 2] -= 1  # a start of its own: the point before the end
    return points[np.concatenate([[0], picked])], at
