"""The turtle: a word -> :class:`~lsyspipe.drawing.geometry.Geometry`, vectorised with numpy.

Words:

- *operation*: one primitive step of the turtle (draw, move, turn, push, pop, leaf); every
  distinct operation of a :class:`Program` (a kind and, for a turn, its angle) has a
  one-byte id, and a symbol stands for zero or more of them;
- *kind*: what an operation does (DRAW, MOVE, TURN, PUSH, POP, LEAF; JUMP only starts a
  piece at a carried state);
- *unit*: the angle that every turn is a whole multiple of, where there is one (90 for the
  dragon, 5 for a plant turning 25 degrees from a heading of 65): headings are then counted
  in whole units, and directions come from a table;
- *quantum*: the tiny fixed step in which positions inside branches are summed as whole
  numbers, so that a ``]`` takes back exactly what its branch added;
- *piece*: a stretch of a long word followed at once (:data:`PIECE` symbols), the state and
  stack carried to the next;
- *branch*: what stands between a ``[`` and its ``]``.

Which words it draws is :func:`lsyspipe.drawing.drawer.choose`'s to say: those of plain operations
(draw, move, turn, branch, leaf) that composition does not draw without the word.

A word becomes its operations by one ``bytes.translate`` (when no symbol stands for more
than one; else by ``np.repeat``), symbols that do nothing dropped on the way. Without
brackets the heading is a running sum of the turns and the position a running sum of the
steps, so each is one ``cumsum``. Positions are complex numbers x + iy: one ``cumsum`` gives
both coordinates, and its memory is already the ``(N, 2)`` array of vertices (with
brackets, x and y go side by side as rows of whole numbers, see below).

With brackets, a ``]`` must bring the turtle back to the state of its ``[``. Both the heading
and the position are sums, so the ``]`` is given a correction: minus what was added inside
its branch at the branch's own depth (what deeper branches added they have already taken
back). Sorting the brackets stably by depth lines up each branch's own stretches of the
word, where that sum is a difference of one more ``cumsum`` (:class:`Branches`). Those sums
are taken in whole numbers (heading units, and positions in quanta). No Python loop runs per
symbol. When a full turn is a number of units that divides 256 (4 for the dragon), headings
are bytes, which wrap around by themselves.

:func:`trace` follows a word from any :class:`State`, stack included, and returns the state
it ends in, so a word too long to hold can be followed in pieces (as
:func:`lsyspipe.measurement.measure.follow` does); :func:`run` follows a long branched word in
pieces
too, so that each piece's passes stay in the processor's cache (the README's Performance
section has the figures).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..errors import InterpretError
from .branches import Branches, put_rows, running_sum, running_total
from .geometry import Geometry
from .operations import (
    CLOSE,
    DRAW,
    IDLE,
    JUMP,
    LEAF,
    MOVE,
    OPEN,
    PLACES,
    POP,
    PUSH,
    STEPS,
    Program,
    count_segments,
    grid,
    primitive,
    program_for,
)

__all__ = [
    "Program",
    "State",
    "count_segments",
    "primitive",
    "program_for",
    "run",
    "trace",
]


#: Symbols of a word followed at once by :func:`run`.
PIECE = 1 << 18


@dataclass(frozen=True)
class State:
    """Where the turtle is: position, heading in degrees, and the saved states of open
    branches, innermost last."""

    x: float = 0.0
    y: float = 0.0
    heading: float = 0.0
    stack: tuple[tuple[float, float, float], ...] = ()


def run(
    program: Program,
    word: bytes,
    step: float,
    heading: float = 0.0,
    origin: tuple[float, float] = (0.0, 0.0),
    *,
    piece: int | None = None,
) -> Geometry:
    """Follow the whole ``word`` from ``origin``, facing ``heading`` degrees; every ``[``
    must be closed.

    A long branched word is followed in pieces of ``piece`` symbols (default
    :data:`PIECE`), the state and stack carried across (:func:`trace`): each piece's arrays
    fit in the processor's cache, which makes the dozen numpy passes over them faster than
    over the whole word at once. Unbranched words gain nothing by it: running sums are one
    pass each."""
    piece = piece or PIECE
    start = State(origin[0], origin[1], heading)
    if len(word) <= 2 * piece or not program.branches(word):
        geometry, _ = trace(program, word, step, start, closed=True)
        return geometry
    pieces, state = [], start
    for begin in range(0, len(word), piece):
        drawn, state = trace(program, word[begin : begin + piece], step, state, offset=begin)
        pieces.append(drawn)
    if state.stack:  # said with the position of the first [ never closed
        trace(program, word, step, start, closed=True)
    return _joined(pieces)


def _joined(pieces: list[Geometry]) -> Geometry:
    """One geometry of pieces drawn one after another, each starting where the one before
    ended (its first vertex, that same point, is left out)."""
    vertices = [pieces[0].vertices] + [piece.vertices[1:] for piece in pieces[1:]]
    counts = np.cumsum([0] + [v.shape[0] for v in vertices[:-1]])
    draws = [piece.draws + max(count - 1, 0) for piece, count in zip(pieces, counts, strict=True)]
    first, last = pieces[0], pieces[-1]
    return Geometry(
        np.concatenate(vertices),
        np.concatenate(draws),
        np.concatenate([piece.leaves for piece in pieces]),
        first.start,
        last.end,
        first.start_heading,
        last.end_heading,
    )


def trace(
    program: Program,
    word: bytes,
    step: float,
    start: State,
    *,
    closed: bool = False,
    offset: int = 0,
) -> tuple[Geometry, State]:
    """Follow ``word`` from ``start``; return what was drawn and the state at the end.

    Pops may restore states saved before ``word`` (in ``start.stack``); with ``closed``, a
    ``[`` still open at the end is an error. ``offset`` is where ``word`` starts in a longer
    word, for error messages.
    """
    operations = program.operations(word)
    idle = _drop_idle_branches(program, operations)
    if len(idle) == len(operations):
        return _trace(program, word, operations, step, start, closed, offset)
    try:
        return _trace(program, word, idle, step, start, closed, offset)
    except InterpretError:  # said again with the positions of the whole word
        return _trace(program, word, operations, step, start, closed, offset)


def _drop_idle_branches(program: Program, operations: bytes) -> bytes:
    """``operations`` without the branches that only turn and move: a ``[`` of them and
    its ``]`` leave the turtle as it was and draw nothing (plants are full of them: ``[X]``
    where X does nothing). Innermost first, so a branch of idle branches goes too.

    Branches of nothing or of one turn or move are found by comparing shifted codes (numpy
    does that far faster than searching the bytes for each pattern), longer ones are left."""
    if not program.has(operations, (PUSH, POP)):
        return operations
    table = program.codes
    while True:
        code = np.frombuffer(operations.translate(table), dtype=np.uint8)
        opens = code[:-1] == OPEN
        empty = opens & (code[1:] == CLOSE)  # [ ] at i, i + 1
        one = opens[:-1] & (code[1:-1] == IDLE) & (code[2:] == CLOSE)  # [ t ] at i .. i + 2
        if not (empty.any() or one.any()):
            return operations
        drop = np.zeros(code.size, dtype=bool)
        drop[:-1] |= empty
        drop[1:] |= empty
        for shift in range(3):
            drop[shift : code.size - 2 + shift] |= one
        operations = np.frombuffer(operations, dtype=np.uint8)[~drop].tobytes()


# Codes of the operations for _drop_idle_branches.


def _trace(
    program: Program,
    word: bytes,
    operations: bytes,
    step: float,
    start: State,
    closed: bool,
    offset: int,
) -> tuple[Geometry, State]:
    unit = program.unit
    if unit is not None and not all(_whole(h, unit) for h in _stack_headings(start)):
        unit = None  # a start heading off the unit's grid: count in degrees
    directions = 0 if unit is None else grid(unit)[0]
    operations, branches, reentry = _brackets(program, word, operations, start, offset, unit)
    skipped = 0 if reentry is None else len(reentry.operations)

    turns = program.turns(operations, unit)
    if reentry is not None:
        turns[reentry.jumps] = reentry.turns
    if branches is not None:
        branches.correct(turns, branches.at + 1, directions or None)
    headings = running_sum(turns, directions)  # after each operation, from the start
    moves = _Moves(headings[program.mask(operations, STEPS)], unit, start.heading, step)

    places = program.only(operations, PLACES)
    vertices, draws, ends = _vertices(program, operations, places, moves, start, branches, reentry)
    leaves = np.zeros((0, 2))
    if program.has(places, (LEAF,)):
        leaves = vertices[np.flatnonzero(program.mask(places, (LEAF,))) + 1]
    end = (float(vertices[-1, 0]), float(vertices[-1, 1]))
    end_heading = _degrees(headings[-1], unit, start.heading) if headings.size else start.heading

    stack = start.stack
    if branches is not None:
        pushes = branches.open()  # indices among the brackets
        if closed and pushes.size:
            at = program.symbol_at(word, int(branches.at[pushes[0]]) - skipped)
            raise InterpretError(
                f"{chr(word[at])!r} at position {offset + at + 1} of the word is "
                f"never closed{_near(word, at)}"
            )
        where = vertices[ends[pushes]]
        stack = _stack_after(where, headings[branches.at[pushes]], reentry, start, unit)
    if reentry is not None:  # the turtle's jumps to the saved states and back are no vertices
        jumped = reentry.jumps.size  # the last jump is back at the start
        vertices = vertices[jumped:]
        vertices[0] = start.x, start.y
        draws = draws - jumped
    geometry = Geometry(
        vertices, draws, leaves, (start.x, start.y), end, start.heading, end_heading
    )
    return geometry, State(end[0], end[1], end_heading, stack)


def _brackets(
    program: Program,
    word: bytes,
    operations: bytes,
    start: State,
    offset: int,
    unit: Fraction | None,
) -> tuple[bytes, Branches | None, _Reentry | None]:
    """The branches of ``operations``, if it has brackets; where its pops reach into states
    saved before it (``start``'s stack), the operations that re-enter them go first."""
    if not program.has(operations, (PUSH, POP)):
        return operations, None, None
    bracket_at = np.flatnonzero(program.mask(operations, (PUSH, POP)))
    pops = program.mask(program.only(operations, (PUSH, POP)), (POP,))
    depth = running_total(1 - 2 * pops.view(np.int8), np.int32)  # after each bracket
    lowest = int(depth.min())
    if lowest < -len(start.stack):
        first = int(bracket_at[np.argmax(depth < -len(start.stack))])
        where = program.symbol_at(word, first)
        raise InterpretError(
            f"{chr(word[where])!r} at position {offset + where + 1} of the word "
            f"pops an empty stack{_near(word, where)}"
        )
    reentry = None
    if lowest < 0:  # pops reach into states saved before this word
        reentry = _Reentry(program, start, -lowest, unit)
        operations = reentry.operations + operations
        bracket_at = np.concatenate([reentry.pushes, bracket_at + len(reentry.operations)])
        pops = np.concatenate([np.zeros(reentry.needed, dtype=bool), pops])
        depth = np.concatenate([np.arange(1, reentry.needed + 1, dtype=np.int32), depth])
        depth[reentry.needed :] += reentry.needed
    return operations, Branches(bracket_at, pops, depth), reentry


def _stack_after(
    where: np.ndarray,
    headings: np.ndarray,
    reentry: _Reentry | None,
    start: State,
    unit: Fraction | None,
) -> tuple[tuple[float, float, float], ...]:
    """The stack the turtle ends with: what ``start``'s stack keeps, then the state at each
    ``[`` left open (``where`` it stood, its ``headings`` from the start)."""
    kept = start.stack[: len(start.stack) - (reentry.needed if reentry else 0)]
    states = [
        (x, y, _degrees(h, unit, start.heading))
        for (x, y), h in zip(where.tolist(), headings.tolist(), strict=True)
    ]
    return kept + tuple(states)


class _Moves:
    """Each step's displacement: with headings in units, a direction table's entry (scaled
    by the step) for each step's heading, else a complex number per step."""

    def __init__(self, headings: np.ndarray, unit: Fraction | None, start: float, step: float):
        self.step = step
        self.count = headings.size
        if unit is None:
            self.table = None
            self.values = _directions(headings, unit, start) * step
        else:
            self.table, self.index = _direction_table(headings, unit, start)

    def complex(self) -> np.ndarray:
        if self.table is None:
            return self.values
        moves: np.ndarray = self.table[self.index] * self.step
        return moves

    def reach(self) -> float:
        """At least the sum of the steps' |dx| + |dy|."""
        if self.table is None:
            return float(np.abs(self.values.real).sum() + np.abs(self.values.imag).sum())
        return self.count * self.step * math.sqrt(2)  # |cos| + |sin| <= sqrt 2

    def quanta(self, quantum: float, places: int, steps: np.ndarray) -> np.ndarray:
        """(dx, dy) in whole quanta, each rounded once, of each of ``places`` operations
        (``(places, 2)``, int64): the steps' moves at ``steps``, nothing elsewhere."""
        if self.table is None or not self.count:  # no step: the quantum may be far below it
            delta = np.zeros((places, 2), np.int64)
            if self.count:
                rounded = np.rint(self.values / quantum)
                put_rows(delta, steps, np.stack([rounded.real, rounded.imag], axis=1))
            return delta
        # The table's entries in quanta and a last row of zeros; each place's entry in it.
        table = np.zeros((self.table.size + 1, 2), np.int64)
        scale = self.step / quantum
        table[:-1, 0] = np.rint(self.table.real * scale)
        table[:-1, 1] = np.rint(self.table.imag * scale)
        entries = np.full(places, self.table.size, dtype=np.intp)
        entries[steps] = self.index
        return np.take(table, entries, axis=0)


def _vertices(
    program: Program,
    operations: bytes,
    places: bytes,
    moves: _Moves,
    start: State,
    branches: Branches | None,
    reentry: _Reentry | None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where the turtle stands after each of its ``places`` (the operations that may move it:
    a push does not), from its ``moves`` (complex steps); the indices of the vertices that
    end a drawn segment; and for each bracket, how many places come up to it."""
    if branches is None and not program.has(operations, (MOVE, LEAF)):  # all draw
        vertices = _positions(moves.complex(), start).view(np.float64).reshape(-1, 2)
        return vertices, np.arange(1, moves.count + 1), np.zeros(0, dtype=np.int64)
    steps = np.flatnonzero(program.mask(places, STEPS))
    jumps = np.zeros(0, dtype=np.complex128) if reentry is None else reentry.displacement
    vertices = np.empty((len(places) + 1, 2))
    vertices[0] = start.x, start.y
    if branches is None:  # a running sum of the moves, x and y apart
        delta = np.zeros((len(places), 2))
        complex_moves = moves.complex()
        for axis, part in enumerate((complex_moves.real, complex_moves.imag)):
            delta[steps, axis] = part
        delta[: jumps.size, 0], delta[: jumps.size, 1] = jumps.real, jumps.imag
        np.cumsum(delta, axis=0, out=vertices[1:])
        if start.x or start.y:
            vertices[1:] += vertices[0]
        return vertices, np.flatnonzero(program.mask(places, (DRAW,))) + 1, np.zeros(0, np.int64)
    # Whole multiples of a quantum far below the step: sums of them are exact, so each ]
    # takes back exactly what its branch added, however long the running sums (which hold
    # at most `reach`, below 2^61 quanta). Each move is rounded once. x and y go side by
    # side, (dx, dy) rows, so that each gather and scatter of the corrections is one.
    reach = moves.reach() + float(np.abs(jumps.real).sum() + np.abs(jumps.imag).sum())
    quantum = reach / 2**61 or 1.0
    delta = moves.quanta(quantum, len(places), steps)
    delta[: jumps.size, 0] = np.rint(jumps.real / quantum)  # a reentry's first places
    delta[: jumps.size, 1] = np.rint(jumps.imag / quantum)
    with_pushes = program.only(operations, (*PLACES, PUSH))
    brackets = np.flatnonzero(program.mask(with_pushes, (PUSH, POP)))
    ends = brackets + 1 - branches.pushes_so_far()
    branches.correct(delta, ends)
    np.cumsum(delta, axis=0, out=delta)
    np.multiply(delta, quantum, out=vertices[1:])
    if start.x or start.y:  # x + iy: one pass, not a (2,) row broadcast over each vertex
        vertices.view(np.complex128)[1:] += complex(start.x, start.y)
    moved = program.has(places, (MOVE,))
    draws = np.flatnonzero(program.mask(places, (DRAW,))) if moved else steps
    return vertices, draws + 1, ends


class _Reentry:
    """Operations that re-enter the ``needed`` innermost saved states before a word: jump
    to each and push it, then jump back to the current state. A pop of the word that reaches
    below its own pushes then restores one of them, as the stack would."""

    def __init__(self, program: Program, start: State, needed: int, unit: Fraction | None):
        self.needed = needed
        saved = start.stack[-needed:]
        jump, push = program.id_of(JUMP), program.id_of(PUSH)
        self.operations = bytes([jump, push] * needed + [jump])
        self.jumps = np.arange(0, 2 * needed + 1, 2)
        self.pushes = self.jumps[:-1] + 1
        turns, moves = [], []
        units = grid(unit) if unit else None
        x, y, heading = start.x, start.y, start.heading
        for px, py, ph in [*saved, (start.x, start.y, start.heading)]:
            turn = ph - heading
            # In units, turns are kept in 0 .. directions - 1 like every other.
            turns.append(round(turn / units[1]) % units[0] if units else turn)
            moves.append(complex(px - x, py - y))
            x, y, heading = px, py, ph
        self.turns = np.asarray(turns)
        self.displacement = np.asarray(moves, dtype=np.complex128)


def _positions(displacement: np.ndarray, start: State) -> np.ndarray:
    """The start and the position after each displacement, as complex numbers."""
    positions = np.empty(displacement.size + 1, dtype=np.complex128)
    positions[0] = complex(start.x, start.y)
    np.cumsum(displacement, out=positions[1:])
    positions[1:] += positions[0]
    return positions


def _direction_table(
    headings: np.ndarray, unit: Fraction, start: float
) -> tuple[np.ndarray, np.ndarray]:
    """A table of unit vectors (complex) and each heading's entry in it, headings counted in
    units from the ``start`` heading."""
    directions, size = grid(unit)
    first = round(start / size) % directions
    if headings.dtype == np.uint8:  # 256 is a whole number of turns
        return _unit_vectors(directions, first, 256), headings
    return _unit_vectors(directions, first, directions), headings % directions


@functools.lru_cache(maxsize=64)
def _unit_vectors(directions: int, first: int, size: int) -> np.ndarray:
    """``size`` unit vectors (complex), the k-th facing ``first + k`` of ``directions``
    equal turns (read-only: they are shared)."""
    turn = (first + np.arange(size)) % directions * (2 * np.pi / directions)
    table = _clean(np.cos(turn)) + 1j * _clean(np.sin(turn))
    table.setflags(write=False)
    return table


def _directions(headings: np.ndarray, unit: Fraction | None, start: float) -> np.ndarray:
    """Unit vectors (complex) of the headings, counted from the ``start`` heading."""
    if unit is None:
        radians = np.deg2rad(np.mod(start + headings, 360.0))
        return _clean(np.cos(radians)) + 1j * _clean(np.sin(radians))
    table, index = _direction_table(headings, unit, start)
    wrapped: np.ndarray = table[index]
    return wrapped


def _degrees(heading: float, unit: Fraction | None, start: float) -> float:
    """A heading of :func:`running_sum` in degrees."""
    if unit is None:
        return start + float(heading)
    directions, size = grid(unit)
    return float((round(start / size) + int(heading)) % directions * unit)


def _stack_headings(start: State) -> list[float]:
    return [start.heading, *(h for _, _, h in start.stack)]


def _whole(heading: float, unit: Fraction) -> bool:
    steps = heading / grid(unit)[1]
    return abs(steps - round(steps)) < 1e-9


def _near(word: bytes, i: int) -> str:
    lo, hi = max(0, i - 10), min(len(word), i + 11)
    return f" (near {word[lo:hi].decode('ascii')!r})"


def _clean(values: np.ndarray) -> np.ndarray:
    """cos and sin of multiples of 90 degrees are exactly 0, not 6e-17."""
    values[np.abs(values) < 1e-15] = 0.0
    return values
