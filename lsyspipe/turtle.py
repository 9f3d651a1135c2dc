"""The turtle: a word -> :class:`~lsyspipe.geometry.Geometry`, vectorised with numpy.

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

Which words it draws is :func:`lsyspipe.drawer.choose`'s to say: those of plain operations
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
word, where that sum is a difference of one more ``cumsum`` (:class:`_Branches`). Those sums
are taken in whole numbers (heading units, and positions in quanta). No Python loop runs per
symbol. When a full turn is a number of units that divides 256 (4 for the dragon), headings
are bytes, which wrap around by themselves.

:func:`trace` follows a word from any :class:`State`, stack included, and returns the state
it ends in, so a word too long to hold can be followed in pieces (as
:func:`lsyspipe.measure.follow` does); :func:`run` follows a long branched word in pieces
too, so that each piece's passes stay in the processor's cache (the README's Performance
section has the figures).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np

from .actions import Action, actions_for, turn
from .errors import InterpretError
from .geometry import Geometry
from .model import Spec
from .modules import ModuleWord

__all__ = [
    "Program",
    "State",
    "count_segments",
    "primitive",
    "program_for",
    "run",
    "trace",
]

# Operation kinds. JUMP only starts a piece of a word at a carried state (see _carried).
DRAW, MOVE, TURN, PUSH, POP, LEAF, JUMP = range(1, 8)
STEPS = (DRAW, MOVE)
PLACES = (DRAW, MOVE, POP, LEAF, JUMP)  # operations after which the turtle may stand elsewhere
#: The operation kind of what an action does (:data:`lsyspipe.actions.KINDS`).
_OPERATIONS = {"draw": DRAW, "move": MOVE, "turn": TURN, "push": PUSH, "pop": POP, "leaf": LEAF}


#: Whole-number headings are used up to this many directions in a full turn.
MAX_DIRECTIONS = 1 << 16
#: Symbols of a word followed at once by :func:`run`.
PIECE = 1 << 18


class _Ids(NamedTuple):
    """The operations of some kinds in a program: their ids, a ``bytes.translate`` table
    that marks them (1) and the rest (0), and the ids of all the other operations."""

    ids: bytes
    marks: bytes
    others: bytes


@dataclass(frozen=True)
class State:
    """Where the turtle is: position, heading in degrees, and the saved states of open
    branches, innermost last."""

    x: float = 0.0
    y: float = 0.0
    heading: float = 0.0
    stack: tuple[tuple[float, float, float], ...] = ()


@dataclass(frozen=True, eq=False)
class Program:
    """What each byte of a word makes the turtle do.

    Operation i has kind ``kinds[i]`` and turns ``degrees[i]``; ``symbols[b]`` holds the
    operation ids of byte b in order. ``unit`` is the largest angle (degrees) that every turn
    is a whole multiple of and that divides 360, if any.
    """

    symbols: tuple[bytes, ...]
    kinds: np.ndarray
    degrees: np.ndarray
    unit: Fraction | None

    def draws(self, symbol: str) -> int:
        """How many segments one ``symbol`` draws."""
        return sum(1 for i in self.symbols[ord(symbol)] if self.kinds[i] == DRAW)

    def operations(self, word: bytes) -> bytes:
        """The operation ids of ``word``, in order."""
        if self._translation is not None:
            table, silent = self._translation
            return word.translate(table, silent)
        symbols = np.frombuffer(word, dtype=np.uint8)
        counts = self._counts[symbols]
        pool = np.frombuffer(b"".join(self.symbols), dtype=np.uint8)
        starts = np.cumsum(self._counts) - self._counts  # of each byte's ids in the pool
        offsets = np.cumsum(counts) - counts  # of each symbol's ids in the result
        source = np.repeat(starts[symbols] - offsets, counts) + np.arange(int(counts.sum()))
        return pool[source].tobytes()

    def branches(self, word: bytes) -> bool:
        """Whether ``word`` holds a symbol that pushes or pops."""
        brackets = set(self._of((PUSH, POP)).ids)
        return any(
            bytes([b]) in word for b, ids in enumerate(self.symbols) if brackets.intersection(ids)
        )

    def symbol_at(self, word: bytes, operation: int) -> int:
        """The position in ``word`` of the symbol that ``operation`` (an index into
        :meth:`operations`) came from."""
        ends = np.cumsum(self._counts[np.frombuffer(word, dtype=np.uint8)])
        return int(np.searchsorted(ends, operation, side="right"))

    def turns(self, operations: bytes, unit: Fraction | None) -> np.ndarray:
        """Each operation's turn: in units modulo a full turn (bytes when there are at most
        256 directions), or in degrees without a unit."""
        ids = np.frombuffer(operations, dtype=np.uint8)
        if unit is None:
            turns: np.ndarray = self.degrees[ids]
            return turns
        directions, size = _grid(unit)
        units = self._turn_units.get(unit)
        if units is None:
            whole = np.rint(self.degrees / size).astype(np.int64) % directions
            units = self._turn_units[unit] = _table(whole) if directions <= 256 else whole
        if isinstance(units, bytes):  # writable, for the brackets' corrections
            return np.frombuffer(bytearray(operations).translate(units), np.uint8)
        small = np.int16 if directions <= 1 << 15 else np.int32
        turns = units.astype(small)[ids]
        return turns

    def has(self, operations: bytes, kinds: tuple[int, ...]) -> bool:
        """Whether ``operations`` holds one of ``kinds``."""
        return any(bytes((i,)) in operations for i in self._of(kinds).ids)

    def mask(self, operations: bytes, kinds: tuple[int, ...]) -> np.ndarray:
        """Whether each operation is of one of ``kinds``."""
        return np.frombuffer(operations.translate(self._of(kinds).marks), dtype=bool)

    def only(self, operations: bytes, kinds: tuple[int, ...]) -> bytes:
        """The operations of ``kinds``, in order."""
        return operations.translate(None, self._of(kinds).others)

    def ids_of(self, *kinds: int) -> list[int]:
        """The operation ids of ``kinds``."""
        return list(self._of(kinds).ids)

    def _of(self, kinds: tuple[int, ...]) -> _Ids:
        """The ids of ``kinds``, a translate table marking them, and the other ids: made once
        for each ``kinds`` (these are asked for a dozen times for each piece of a word)."""
        found = self._kinds_of.get(kinds)
        if found is None:
            ids = bytes(i for i, kind in enumerate(self.kinds.tolist()) if kind in kinds)
            table = bytes(int(i in ids) for i in range(256))
            others = bytes(i for i in range(len(self.kinds)) if i not in ids)
            found = self._kinds_of[kinds] = _Ids(ids, table, others)
        return found

    @cached_property
    def _kinds_of(self) -> dict[tuple[int, ...], _Ids]:
        return {}

    @cached_property
    def _turn_units(self) -> dict[Fraction, bytes | np.ndarray]:
        """Each operation's turn in units of a grid: a translate table up to 256 directions."""
        return {}

    def id_of(self, kind: int) -> int:
        """The operation id of ``kind`` (PUSH, JUMP: every program has one)."""
        return self._of((kind,)).ids[0]

    @cached_property
    def codes(self) -> bytes:
        """A translate table of each operation to its code for :func:`_drop_idle_branches`."""
        codes = np.zeros(len(self.kinds), dtype=np.uint8)
        codes[np.isin(self.kinds, (TURN, MOVE))] = _IDLE
        codes[self.kinds == PUSH] = _OPEN
        codes[self.kinds == POP] = _CLOSE
        return _table(codes)

    @cached_property
    def _counts(self) -> np.ndarray:
        return np.asarray([len(s) for s in self.symbols], dtype=np.int64)

    @cached_property
    def _translation(self) -> tuple[bytes, bytes] | None:
        """A translate table and the bytes it deletes, when no symbol has two operations."""
        if max(len(s) for s in self.symbols) > 1:
            return None
        table = bytes(s[0] if s else 0 for s in self.symbols)
        silent = bytes(b for b, s in enumerate(self.symbols) if not s)
        return table, silent


def _table(values: np.ndarray) -> bytes:
    """A 256-byte translate table mapping id i to ``values[i]``."""
    table = np.zeros(256, dtype=np.uint8)
    table[: len(values)] = values
    return table.tobytes()


def program_for(spec: Spec) -> Program:
    """The turtle program of ``spec``: the default actions with its ``actions`` applied.
    Symbols standing for a style action are left out: words that use them go to the pen."""
    actions = {
        symbol: program
        for symbol, program in actions_for(spec).items()
        if not any(a.does == "pen" for a in program)
    }
    ids: dict[tuple[int, float], int] = {}
    exact: list[Fraction | None] = [Fraction(180), spec.heading.exact]
    symbols = [b""] * 256
    for symbol, program in actions.items():
        sequence = []
        for action in program:
            kind, turn, turn_exact = primitive(action, spec)
            sequence.append(ids.setdefault((kind, turn), len(ids)))
            if kind == TURN:
                exact.append(turn_exact)
        symbols[ord(symbol)] = bytes(sequence)
    for kind in (PUSH, JUMP):  # what re-entering a carried stack needs (see _reentry)
        ids.setdefault((kind, 0.0), len(ids))
    if len(ids) > 256:
        raise InterpretError(f"{spec.name}: more than 256 different turtle operations")
    kinds = np.asarray([kind for kind, _ in ids], dtype=np.uint8)
    degrees = np.asarray([turn for _, turn in ids], dtype=np.float64)
    return Program(tuple(symbols), kinds, degrees, _unit(exact))


def primitive(action: Action, spec: Spec) -> tuple[int, float, Fraction | None]:
    """What ``action`` is to the turtle: its operation kind, and for a turn its degrees (a
    full turn or more reduced to less) as a float and exactly where rational."""
    kind = _OPERATIONS.get(action.does)
    if kind is None:
        raise ValueError(f"the vectorised turtle does not do {action.kind!r}")
    if kind == TURN:
        return TURN, *turn(action, spec.angle)
    return kind, 0.0, None


@functools.cache
def _grid(unit: Fraction) -> tuple[int, float]:
    """The number of directions of ``unit``'s grid, and the unit as a float."""
    return int(360 / unit), float(unit)


def _unit(angles: Iterable[Fraction | None]) -> Fraction | None:
    """The greatest common divisor of the angles and 360, if they are all rational."""
    unit = Fraction(360)
    for angle in angles:
        if angle is None:
            return None
        unit = Fraction(
            math.gcd(unit.numerator * angle.denominator, angle.numerator * unit.denominator),
            unit.denominator * angle.denominator,
        )
    if unit == 0 or 360 / unit > MAX_DIRECTIONS:
        return None
    return unit


def count_segments(spec: Spec, word: bytes | ModuleWord) -> int:
    """How many segments ``word`` draws, counted from its symbols, without drawing it (a
    ``%`` that cuts branches off is not counted: see :func:`lsyspipe.drawer.segments_in`)."""
    per_symbol = {s: sum(a.kind == "draw" for a in p) for s, p in actions_for(spec).items()}
    symbols = word.symbols.encode("ascii") if isinstance(word, ModuleWord) else word
    tally = np.bincount(np.frombuffer(symbols, dtype=np.uint8), minlength=256)
    return int(sum(int(tally[ord(s)]) * count for s, count in per_symbol.items() if count))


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
        opens = code[:-1] == _OPEN
        empty = opens & (code[1:] == _CLOSE)  # [ ] at i, i + 1
        one = opens[:-1] & (code[1:-1] == _IDLE) & (code[2:] == _CLOSE)  # [ t ] at i .. i + 2
        if not (empty.any() or one.any()):
            return operations
        drop = np.zeros(code.size, dtype=bool)
        drop[:-1] |= empty
        drop[1:] |= empty
        for shift in range(3):
            drop[shift : code.size - 2 + shift] |= one
        operations = np.frombuffer(operations, dtype=np.uint8)[~drop].tobytes()


# Codes of the operations for _drop_idle_branches.
_IDLE, _OPEN, _CLOSE = 1, 2, 3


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
    directions = 0 if unit is None else _grid(unit)[0]
    operations, branches, reentry = _brackets(program, word, operations, start, offset, unit)
    skipped = 0 if reentry is None else len(reentry.operations)

    turns = program.turns(operations, unit)
    if reentry is not None:
        turns[reentry.jumps] = reentry.turns
    if branches is not None:
        branches.correct(turns, branches.at + 1, directions or None)
    headings = _running_sum(turns, directions)  # after each operation, from the start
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
) -> tuple[bytes, _Branches | None, _Reentry | None]:
    """The branches of ``operations``, if it has brackets; where its pops reach into states
    saved before it (``start``'s stack), the operations that re-enter them go first."""
    if not program.has(operations, (PUSH, POP)):
        return operations, None, None
    bracket_at = np.flatnonzero(program.mask(operations, (PUSH, POP)))
    pops = program.mask(program.only(operations, (PUSH, POP)), (POP,))
    depth = _running_total(1 - 2 * pops.view(np.int8), np.int32)  # after each bracket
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
    return operations, _Branches(bracket_at, pops, depth), reentry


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
                _put_rows(delta, steps, np.stack([rounded.real, rounded.imag], axis=1))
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
    branches: _Branches | None,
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


#: Two int64 side by side, as one item: gathering and scattering rows is then one pass.
_ROW = np.dtype((np.void, 16))


def _put_rows(values: np.ndarray, index: np.ndarray, rows: np.ndarray) -> None:
    """``values[index] = rows``, for 1-d values or rows of two 8-byte numbers."""
    if values.ndim == 1:
        values[index] = rows
        return
    target = values.view(_ROW).reshape(-1)
    target[index] = np.ascontiguousarray(rows, dtype=values.dtype).view(_ROW).reshape(-1)


class _Branches:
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
            runs = _stretch_sums(values, ends)
            ordered = runs[self.order]
            correction = -_stretch_sums(ordered, self.last, self.first)
        else:  # whole units below ``modulus`` sum to at most size * modulus
            small = modulus is not None and values.size * modulus < 2**31
            wide = np.int32 if small else np.int64
            rest = values.shape[1:]  # (2,) for rows of (dx, dy)
            running = np.empty((values.shape[0] + 1, *rest), dtype=wide)
            running[0] = 0
            _running_total(values, wide, out=running[1:])
            at = np.take(running, ends, axis=0)  # the running sum at each bracket
            runs = np.empty_like(at)  # what each run added
            runs[0] = at[0]
            np.subtract(at[1:], at[:-1], out=runs[1:])
            totals = np.zeros((ends.size + 1, *rest), dtype=wide)
            # Over the runs in depth order:
            _running_total(np.take(runs, self.order, axis=0), wide, out=totals[1:])
            correction = np.take(totals, self.first, axis=0) - np.take(totals, self.last, axis=0)
            if modulus is not None:
                correction %= modulus
        _put_rows(values, ends[self.targets] - 1, correction)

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


def _stretch_sums(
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
        grid = _grid(unit) if unit else None
        x, y, heading = start.x, start.y, start.heading
        for px, py, ph in [*saved, (start.x, start.y, start.heading)]:
            turn = ph - heading
            # In units, turns are kept in 0 .. directions - 1 like every other.
            turns.append(round(turn / grid[1]) % grid[0] if grid else turn)
            moves.append(complex(px - x, py - y))
            x, y, heading = px, py, ph
        self.turns = np.asarray(turns)
        self.displacement = np.asarray(moves, dtype=np.complex128)


def _running_sum(turns: np.ndarray, directions: int) -> np.ndarray:
    """The cumulative turn after each operation. In bytes when the directions divide 256
    (they wrap around by themselves); else whole units, each below ``directions``, sum to at
    most ``size * directions``."""
    if turns.dtype.kind == "f":
        return np.cumsum(turns)
    if 256 % directions == 0:
        return _running_total(turns, np.uint8)
    wide = np.int32 if turns.size * directions < 2**31 else np.int64
    return _running_total(turns, wide)


def _running_total(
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
    directions, size = _grid(unit)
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
    """A heading of :func:`_running_sum` in degrees."""
    if unit is None:
        return start + float(heading)
    directions, size = _grid(unit)
    return float((round(start / size) + int(heading)) % directions * unit)


def _stack_headings(start: State) -> list[float]:
    return [start.heading, *(h for _, _, h in start.stack)]


def _whole(heading: float, unit: Fraction) -> bool:
    steps = heading / _grid(unit)[1]
    return abs(steps - round(steps)) < 1e-9


def _near(word: bytes, i: int) -> str:
    lo, hi = max(0, i - 10), min(len(word), i + 11)
    return f" (near {word[lo:hi].decode('ascii')!r})"


def _clean(values: np.ndarray) -> np.ndarray:
    """cos and sin of multiples of 90 degrees are exactly 0, not 6e-17."""
    values[np.abs(values) < 1e-15] = 0.0
    return values
