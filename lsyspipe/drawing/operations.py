"""A word's symbols as the turtle's operations: the program of a spec.

Every distinct operation of a :class:`Program` (a kind and, for a turn, its angle) has a
one-byte id, and a symbol stands for zero or more of them; a word becomes its operations by
one ``bytes.translate`` (when no symbol stands for more than one; else by ``np.repeat``).
Where every turn is a whole multiple of one angle, the *unit*, headings are counted in whole
units and directions come from a table (:func:`grid`).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property
from typing import NamedTuple

import numpy as np

from ..errors import InterpretError
from ..spec.actions import Action, actions_for, turn
from ..spec.model import Spec
from ..spec.modules import ModuleWord
from ..spec.numbers import Number

__all__ = [
    "CLOSE",
    "DRAW",
    "IDLE",
    "JUMP",
    "LEAF",
    "MAX_DIRECTIONS",
    "MOVE",
    "OPEN",
    "PLACES",
    "POP",
    "PUSH",
    "STEPS",
    "TURN",
    "Program",
    "count_segments",
    "grid",
    "primitive",
    "program_for",
]

# Operation kinds. JUMP only starts a piece of a word at a carried state (see _carried).
DRAW, MOVE, TURN, PUSH, POP, LEAF, JUMP = range(1, 8)
STEPS = (DRAW, MOVE)
#: What an operation is to the pass that drops branches doing nothing: a turn or a move, a
#: ``[``, a ``]`` (any other: 0).
IDLE, OPEN, CLOSE = 1, 2, 3
PLACES = (DRAW, MOVE, POP, LEAF, JUMP)  # operations after which the turtle may stand elsewhere

#: The operation kind of what an action does (:data:`lsyspipe.spec.actions.KINDS`).
_OPERATIONS = {"draw": DRAW, "move": MOVE, "turn": TURN, "push": PUSH, "pop": POP, "leaf": LEAF}


#: Whole-number headings are used up to this many directions in a full turn.
MAX_DIRECTIONS = 1 << 16


class _Ids(NamedTuple):
    """The operations of some kinds in a program: their ids, a ``bytes.translate`` table
    that marks them (1) and the rest (0), and the ids of all the other operations."""

    ids: bytes
    marks: bytes
    others: bytes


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
        directions, size = grid(unit)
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
        codes[np.isin(self.kinds, (TURN, MOVE))] = IDLE
        codes[self.kinds == PUSH] = OPEN
        codes[self.kinds == POP] = CLOSE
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
            kind, turn, turn_exact = primitive(action, spec.angle)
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


def primitive(action: Action, angle: Number) -> tuple[int, float, Fraction | None]:
    """What ``action`` is to the turtle: its operation kind, and for a turn its degrees by
    the spec's ``angle`` (a full turn or more reduced to less) as a float and exactly where
    rational."""
    kind = _OPERATIONS.get(action.does)
    if kind is None:
        raise ValueError(f"the vectorised turtle does not do {action.kind!r}")
    if kind == TURN:
        return TURN, *turn(action, angle)
    return kind, 0.0, None


@functools.cache
def grid(unit: Fraction) -> tuple[int, float]:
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
    ``%`` that cuts branches off is not counted: see
    :func:`lsyspipe.drawing.drawer.segments_in`)."""
    per_symbol = {s: sum(a.kind == "draw" for a in p) for s, p in actions_for(spec).items()}
    symbols = word.symbols.encode("ascii") if isinstance(word, ModuleWord) else word
    tally = np.bincount(np.frombuffer(symbols, dtype=np.uint8), minlength=256)
    return int(sum(int(tally[ord(s)]) * count for s, count in per_symbol.items() if count))
