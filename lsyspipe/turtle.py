"""The turtle: a word -> :class:`~lsyspipe.geometry.Geometry`, vectorised with numpy.

Each symbol becomes zero or more primitive operations (draw, move, turn, push, pop, leaf).
Without brackets the heading is a running sum of the turns and the position a running sum of
the steps, so both are one ``cumsum``. With brackets, a ``]`` must bring the turtle back to
the state of its ``[``. Both the heading and the position are sums, so the ``]`` is given a
correction: minus what was added inside its branch at the branch's own depth (what deeper
branches added they have already taken back). Sorting the operations stably by depth puts
each branch's own operations side by side, where that sum is a difference of one more
``cumsum``. No Python loop runs per symbol.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .errors import InterpretError
from .geometry import Geometry
from .spec import Action, Spec

__all__ = ["DEFAULT_ACTIONS", "Program", "interpret", "program_for"]

# Operation codes; 0 means "does nothing" and is dropped.
NOTHING, DRAW, MOVE, TURN, PUSH, POP, LEAF = range(7)

DEFAULT_ACTIONS: Mapping[str, tuple[Action, ...]] = {
    "F": (Action("draw"),),
    "G": (Action("draw"),),
    "f": (Action("move"),),
    "g": (Action("move"),),
    "+": (Action("left"),),
    "-": (Action("right"),),
    "|": (Action("reverse"),),
    "[": (Action("push"),),
    "]": (Action("pop"),),
}


@dataclass(frozen=True, eq=False)
class Program:
    """Per byte value, the operations it stands for: ``codes`` and ``degrees`` are flat pools,
    ``first[b]``/``count[b]`` locate byte b's operations in them."""

    codes: np.ndarray
    degrees: np.ndarray
    first: np.ndarray
    count: np.ndarray

    def draws(self, symbol: str) -> int:
        """How many segments one ``symbol`` draws."""
        b = ord(symbol)
        ops = self.codes[self.first[b] : self.first[b] + self.count[b]]
        return int(np.count_nonzero(ops == DRAW))

    def segments_in(self, word: bytes) -> int:
        """How many segments ``word`` draws, counted without drawing it."""
        tally = np.bincount(np.frombuffer(word, dtype=np.uint8), minlength=256)
        draws = np.asarray([self.draws(chr(b)) for b in range(256)], dtype=np.int64)
        return int(tally @ draws)


def program_for(spec: Spec) -> Program:
    """The turtle program of ``spec``: the default actions with its ``actions`` applied."""
    actions = {**DEFAULT_ACTIONS, **spec.actions}
    angle = spec.angle.value
    codes: list[int] = []
    degrees: list[float] = []
    first = np.zeros(256, dtype=np.int64)
    count = np.zeros(256, dtype=np.int64)
    for symbol, program in actions.items():
        b = ord(symbol)
        first[b] = len(codes)
        for action in program:
            code, turn = _primitive(action, angle)
            codes.append(code)
            degrees.append(turn)
        count[b] = len(codes) - first[b]
    return Program(np.asarray(codes, np.int8), np.asarray(degrees, np.float64), first, count)


def _primitive(action: Action, angle: float) -> tuple[int, float]:
    match action.kind:
        case "draw":
            return DRAW, 0.0
        case "move":
            return MOVE, 0.0
        case "left":
            return TURN, angle
        case "right":
            return TURN, -angle
        case "reverse":
            return TURN, 180.0
        case "turn":
            return TURN, action.degrees
        case "push":
            return PUSH, 0.0
        case "pop":
            return POP, 0.0
        case "leaf":
            return LEAF, 0.0
    raise ValueError(f"unknown action {action.kind!r}")


def interpret(
    spec: Spec,
    word: bytes,
    n: int,
    *,
    heading: float | None = None,
    origin: tuple[float, float] = (0.0, 0.0),
) -> Geometry:
    """Draw ``word``, the word of iteration ``n``, with the step ``spec.step_at(n)``.

    ``heading`` and ``origin`` override where the turtle starts (the spec's heading, (0, 0)).
    """
    start_heading = spec.heading.value if heading is None else heading
    return run(program_for(spec), word, spec.step_at(n), start_heading, origin)


def run(
    program: Program,
    word: bytes,
    step: float,
    heading: float = 0.0,
    origin: tuple[float, float] = (0.0, 0.0),
) -> Geometry:
    """Follow ``word`` with ``program`` from ``origin``, facing ``heading`` degrees."""
    codes, turns, where = _operations(program, np.frombuffer(word, dtype=np.uint8))
    push, pop = codes == PUSH, codes == POP
    branched = bool(push.any() or pop.any())
    if branched:
        depth = _depth(push, pop, where, word)
        level = depth + pop  # a "]" belongs to the branch it closes
        turns = turns + _branch_corrections(turns, np.argsort(level, kind="stable"), push, pop)
    headings = heading + np.cumsum(turns)  # heading after each operation
    end_heading = float(headings[-1]) if headings.size else heading

    # Positions change only at steps; keep the operations that step, mark or branch.
    spatial = np.flatnonzero(codes != TURN)
    codes, headings = codes[spatial], headings[spatial]
    moves = (codes == DRAW) | (codes == MOVE)
    radians = np.deg2rad(np.mod(headings[moves], 360.0))
    dx = np.zeros(codes.size)
    dy = np.zeros(codes.size)
    dx[moves] = step * _clean(np.cos(radians))
    dy[moves] = step * _clean(np.sin(radians))
    if branched:
        push, pop = codes == PUSH, codes == POP
        order = np.argsort(level[spatial], kind="stable")
        dx += _branch_corrections(dx, order, push, pop)
        dy += _branch_corrections(dy, order, push, pop)
    x = origin[0] + np.cumsum(dx)
    y = origin[1] + np.cumsum(dy)
    after = np.stack([x, y], axis=1)  # position after each operation
    before = np.concatenate([np.asarray([origin], dtype=np.float64), after[:-1]])

    draw = codes == DRAW
    segments = np.stack([before[draw], after[draw]], axis=1)
    leaves = after[codes == LEAF]
    end = (float(x[-1]), float(y[-1])) if x.size else origin
    return Geometry(segments, leaves, origin, end, heading, end_heading)


def _operations(program: Program, symbols: np.ndarray) -> tuple[np.ndarray, ...]:
    """The operation codes and turn degrees of a word, and each operation's symbol index."""
    if program.count.max(initial=0) <= 1:  # one operation a symbol at most: a table look-up
        where = np.flatnonzero(program.count[symbols])
        source = program.first[symbols[where]]
        return program.codes[source], program.degrees[source], where
    counts = program.count[symbols]
    total = int(counts.sum())
    where = np.repeat(np.arange(symbols.size, dtype=np.int64), counts)
    offsets = np.cumsum(counts) - counts
    source = np.repeat(program.first[symbols] - offsets, counts) + np.arange(total, dtype=np.int64)
    return program.codes[source], program.degrees[source], where


def _depth(push: np.ndarray, pop: np.ndarray, where: np.ndarray, word: bytes) -> np.ndarray:
    """Stack depth after each operation; raise on a pop from an empty stack or an open push."""
    depth = np.cumsum(push.astype(np.int64) - pop)
    if depth.size and depth.min() < 0:
        i = int(where[np.argmax(depth < 0)])
        raise InterpretError(
            f"{chr(word[i])!r} at position {i + 1} of the word pops an empty stack{_near(word, i)}"
        )
    if depth.size and depth[-1] > 0:
        suffix_min = np.minimum.accumulate(depth[::-1])[::-1]
        open_pushes = np.flatnonzero(push & (suffix_min >= depth))
        i = int(where[open_pushes[0]])
        raise InterpretError(
            f"{chr(word[i])!r} at position {i + 1} of the word is never closed{_near(word, i)}"
        )
    return depth


def _near(word: bytes, i: int) -> str:
    lo, hi = max(0, i - 10), min(len(word), i + 11)
    return f" (near {word[lo:hi].decode('ascii')!r})"


def _branch_corrections(
    values: np.ndarray, order: np.ndarray, push: np.ndarray, pop: np.ndarray
) -> np.ndarray:
    """For each pop, minus the sum of ``values`` over its branch's own operations."""
    sorted_sum = np.cumsum(values[order])
    is_push = push[order]
    # In depth order each pop's push is the latest push before it.
    positions = np.arange(order.size)
    last_push = np.maximum.accumulate(np.where(is_push, positions, -1))
    pops = np.flatnonzero(pop[order])
    correction = np.zeros_like(values)
    correction[order[pops]] = -(sorted_sum[pops] - sorted_sum[last_push[pops]])
    return correction


def _clean(values: np.ndarray) -> np.ndarray:
    """cos and sin of multiples of 90 degrees are exactly 0, not 6e-17."""
    values[np.abs(values) < 1e-15] = 0.0
    return values
