"""Drawing by composition: the geometry of iteration n built from the geometry of n - 1,
never from the word.

For a deterministic context-free system, the word of a symbol after k iterations is the
words of its successor's symbols after k - 1, laid end to end. So is its drawing: each
symbol's drawing after k - 1 iterations, turned to the heading and moved to the place the
turtle has reached there, if each of those drawings leaves the turtle's stack as it found it
(every rule's successor balanced, as plants' are). A few drawings per level are built, each
from whole arrays (one multiply and add per point to turn and move a part, one copy to lay
them out), so the work is about the size of the drawing: no pass over the word, no sort of
its brackets.

Headings are counted in whole units of the program's angle (see :mod:`lsyspipe.drawing.turtle`), so
they are exact and a part is turned by a complex unit from a table; positions are complex
numbers. :func:`compose` returns None where this does not apply (stochastic, context or
parametric rules, drawing state that the pen keeps, angles without a unit, unbalanced
successors); the word is then drawn (:mod:`lsyspipe.drawing.drawer` chooses).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..rewriting import growth
from ..spec.actions import Action, actions_for, needs_pen, turn
from ..spec.model import Spec
from . import turtle
from .geometry import Geometry

__all__ = [
    "Composition",
    "applies",
    "compose",
    "composition",
]


@dataclass(frozen=True, eq=False)
class _Part:
    """The drawing of one symbol after some iterations, from the origin facing unit 0 with
    step 1: ``vertices`` (complex, the origin first), the vertices that end a drawn segment,
    leaves, and where the turtle ends (position and turn in units)."""

    vertices: np.ndarray
    draws: np.ndarray
    leaves: np.ndarray
    end: complex
    turn: int


#: What a symbol does, as composition needs it: ("draw" | "move" | "push" | "pop" | "leaf",
#: 0) or ("turn", units).
_Steps = dict[str, list[tuple[str, int]]]


class Composition(NamedTuple):
    """What composition needs of a spec: what each symbol does, the directions in a full
    turn, and the start heading in units."""

    steps: _Steps
    directions: int
    first: int


def applies(spec: Spec) -> bool:
    """Whether :func:`compose` can draw ``spec``."""
    return composition(spec) is not None


def compose(spec: Spec, n: int, parts: Composition | None = None) -> Geometry | None:
    """The geometry of iteration ``n`` of ``spec``, the same as interpreting its word, or
    None where composition does not apply; ``parts``, the spec's :func:`composition`, where
    the caller has it already."""
    parts = parts or composition(spec)
    if parts is None:
        return None
    steps, directions, first = parts
    table = np.exp(2j * np.pi * np.arange(directions) / directions)
    table.real[np.abs(table.real) < 1e-15] = 0.0  # cos 90 is 0, not 6e-17
    table.imag[np.abs(table.imag) < 1e-15] = 0.0
    step = spec.step_at(n)
    n = growth.effective_depth(spec, n)
    reachable = set(growth.alphabet(spec, reachable=True))
    rules = {s: r.successors[0] for s, r in spec.rules.items() if s in reachable}
    level = {s: _layout([s], {}, steps, table) for s in rules}  # iteration 0
    for _ in range(n - 1):
        level = {s: _layout(rules[s], level, steps, table) for s in rules}
    word = spec.axiom if n == 0 else "".join(rules.get(c, c) for c in spec.axiom)
    top = _layout(word, level if n else {}, steps, table, heading=first)
    vertices = (top.vertices * step).view(np.float64).reshape(-1, 2)
    leaves = (top.leaves * step).view(np.float64).reshape(-1, 2)
    end = complex(top.end) * step
    end_heading = (first + top.turn) % directions * 360 / directions
    return Geometry(
        vertices,
        top.draws,
        leaves,
        (0.0, 0.0),
        (end.real, end.imag),
        spec.heading.value,
        end_heading,
    )


def composition(spec: Spec) -> Composition | None:
    """What composition needs of ``spec``; None where it does not apply."""
    if not spec.predictable:
        return None
    if needs_pen(spec):
        return None
    actions = actions_for(spec)
    unit = turtle.program_for(spec).unit
    if unit is None:
        return None
    start = spec.heading.value / float(unit)
    if abs(start - round(start)) > 1e-9:
        return None
    successors = [r.successors[0] for r in spec.rules.values()]
    if not all(_balanced(w, actions) for w in successors):
        return None
    if not all(_balanced(s, actions) for s in spec.rules):  # drawn as they are at n = 0
        return None
    if not _balanced(spec.axiom, actions):
        return None
    directions = int(360 / unit)
    steps: _Steps = {}
    for symbol, program in actions.items():
        done = []
        for action in program:
            if action.does == "turn":
                # Exact: the program has a unit, so every turn has an exact value.
                exact = turn(action, spec.angle)[1] or 0
                done.append(("turn", round(exact / unit) % directions))
            else:
                done.append((action.does, 0))
        steps[symbol] = done
    return Composition(steps, directions, round(start) % directions)


def _balanced(word: str, actions: Mapping[str, tuple[Action, ...]]) -> bool:
    """Whether the pushes and pops of ``word`` pair up within it."""
    depth = 0
    for symbol in word:
        for action in actions.get(symbol, ()):
            depth += {"push": 1, "pop": -1}.get(action.does, 0)
            if depth < 0:
                return False
    return depth == 0


def _layout(
    word: Sequence[str],
    parts: Mapping[str, _Part],
    steps: _Steps,
    table: np.ndarray,
    heading: int = 0,
) -> _Part:
    """The drawing of ``word`` from the origin: each symbol with a part is that part turned
    and moved into place; any other symbol is done by its actions."""
    layout = _Layout(table, heading)
    for symbol in word:
        part = parts.get(symbol)
        if part is None:
            layout.act(steps.get(symbol, ()))
        elif part.draws.size:
            layout.place(part)
        else:  # nothing drawn: only the turtle moves
            layout.move(part)
    return layout.part()


class _Layout:
    """A drawing being laid out: where the turtle stands (in units of the table's
    directions), the parts placed so far as arrays, and single steps not yet in one."""

    def __init__(self, table: np.ndarray, heading: int) -> None:
        self.table, self.directions = table, table.size
        self.position, self.heading, self.start = 0j, heading, heading
        self.stack: list[tuple[complex, int]] = []
        self.vertices: list[np.ndarray] = [np.zeros(1, dtype=np.complex128)]
        self.draws: list[np.ndarray] = []
        self.leaves: list[np.ndarray] = []
        self.count = 1  # vertices so far, the origin first
        self.last = 0j  # the last vertex
        self.single: list[complex] = []  # vertices made here, not yet in an array
        self.single_draws: list[int] = []
        self.single_leaves: list[complex] = []

    def move(self, part: _Part) -> None:
        """A part that draws nothing: its leaves, and where it leaves the turtle."""
        rotation = self.table[self.heading % self.directions]
        if part.leaves.size:
            self.flush()
            self.leaves.append(part.leaves * rotation + self.position)
        self.position += part.end * rotation
        self.heading += part.turn

    def place(self, part: _Part) -> None:
        """A part that draws, turned and moved to where the turtle stands."""
        self.flush()
        rotation = self.table[self.heading % self.directions]
        placed = part.vertices * rotation + self.position
        joined = self.last == self.position  # the part's origin is the last vertex: share it
        shift = self.count - 1 if joined else self.count
        self.vertices.append(placed[1:] if joined else placed)
        self.draws.append(part.draws + shift)
        if part.leaves.size:
            self.leaves.append(part.leaves * rotation + self.position)
        self.count += placed.size - (1 if joined else 0)
        if placed.size > 1 or not joined:
            self.last = complex(placed[-1])
        if part.end == part.vertices[-1]:  # the very number, so the next part joins on
            self.position = complex(placed[-1])
        else:
            self.position += part.end * rotation
        self.heading += part.turn

    def act(self, steps: Iterable[tuple[str, int]]) -> None:
        """A symbol without a part: its actions one by one."""
        for does, units in steps:
            if does in ("draw", "move"):
                target = self.position + self.table[self.heading % self.directions]
                if does == "draw":
                    if self.last != self.position:
                        self.single.append(self.position)
                        self.count += 1
                    self.single.append(target)
                    self.single_draws.append(self.count)
                    self.count += 1
                    self.last = target
                self.position = target
            elif does == "turn":
                self.heading += units
            elif does == "push":
                self.stack.append((self.position, self.heading))
            elif does == "pop":
                self.position, self.heading = self.stack.pop()
            elif does == "leaf":
                self.single_leaves.append(self.position)

    def flush(self) -> None:
        """The single steps so far into arrays, before a part's arrays follow them."""
        if self.single:
            self.vertices.append(np.asarray(self.single, dtype=np.complex128))
            self.single.clear()
        if self.single_draws:
            self.draws.append(np.asarray(self.single_draws, dtype=np.int64))
            self.single_draws.clear()
        if self.single_leaves:
            self.leaves.append(np.asarray(self.single_leaves, dtype=np.complex128))
            self.single_leaves.clear()

    def part(self) -> _Part:
        """What was laid out, as a part of the next iteration."""
        self.flush()
        return _Part(
            np.concatenate(self.vertices),
            np.concatenate(self.draws) if self.draws else np.zeros(0, dtype=np.int64),
            np.concatenate(self.leaves) if self.leaves else np.zeros(0, dtype=np.complex128),
            self.position,
            self.heading - self.start,
        )
