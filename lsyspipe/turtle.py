"""The turtle: a word -> :class:`~lsyspipe.geometry.Geometry`, vectorised with numpy.

Each symbol becomes zero or more primitive operations (draw, move, turn, push, pop, leaf).
Without brackets the heading is a running sum of the turns and the position a running sum of
the steps, so both are one ``cumsum``. With brackets, a ``]`` must bring the turtle back to
the state of its ``[``. Both the heading and the position are sums, so the ``]`` is given a
correction: minus what was added inside its branch at the branch's own depth (what deeper
branches added they have already taken back). Sorting the operations stably by depth puts
each branch's own operations side by side, where that sum is a difference of one more
``cumsum``. No Python loop runs per symbol.

When every turn is a whole multiple of one angle that divides 360 degrees (90 for the
dragon, 5 for a plant turning 25 degrees from a heading of 65), headings are counted in
integers of that angle and the directions come from a table: exact, and no cos or sin per
step. Otherwise they are floats in degrees.

:func:`trace` follows a word from any :class:`State`, stack included, and returns the state
it ends in, so a word too long to hold can be followed in pieces (:func:`trace_chunks`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .errors import InterpretError
from .geometry import Geometry
from .spec import Action, Spec

__all__ = [
    "DEFAULT_ACTIONS",
    "Program",
    "State",
    "interpret",
    "program_for",
    "run",
    "trace",
    "trace_chunks",
]

# Operation codes; 0 means "does nothing" and is dropped. JUMP only starts a piece of a word
# at a carried state (see _carried_prefix).
NOTHING, DRAW, MOVE, TURN, PUSH, POP, LEAF, JUMP = range(8)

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

#: Whole-number headings are used up to this many directions in a full turn.
MAX_DIRECTIONS = 1 << 16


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
    """Per byte value, the operations it stands for: ``codes`` and ``degrees`` are flat pools,
    ``first[b]``/``count[b]`` locate byte b's operations in them. ``unit`` is the largest
    angle (degrees) that every turn is a whole multiple of and that divides 360, if any."""

    codes: np.ndarray
    degrees: np.ndarray
    first: np.ndarray
    count: np.ndarray
    unit: Fraction | None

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
    codes: list[int] = []
    degrees: list[float] = []
    exact: list[Fraction | None] = [Fraction(180), spec.heading.exact]
    first = np.zeros(256, dtype=np.int64)
    count = np.zeros(256, dtype=np.int64)
    for symbol, program in actions.items():
        b = ord(symbol)
        first[b] = len(codes)
        for action in program:
            code, turn, turn_exact = _primitive(action, spec)
            codes.append(code)
            degrees.append(turn)
            if code == TURN:
                exact.append(turn_exact)
        count[b] = len(codes) - first[b]
    return Program(
        np.asarray(codes, np.int8), np.asarray(degrees, np.float64), first, count, _unit(exact)
    )


def _primitive(action: Action, spec: Spec) -> tuple[int, float, Fraction | None]:
    angle = spec.angle
    match action.kind:
        case "draw":
            return DRAW, 0.0, None
        case "move":
            return MOVE, 0.0, None
        case "left":
            return TURN, angle.value, angle.exact
        case "right":
            return TURN, -angle.value, None if angle.exact is None else -angle.exact
        case "reverse":
            return TURN, 180.0, Fraction(180)
        case "turn" if action.degrees is not None:
            return TURN, action.degrees.value, action.degrees.exact
        case "push":
            return PUSH, 0.0, None
        case "pop":
            return POP, 0.0, None
        case "leaf":
            return LEAF, 0.0, None
    raise ValueError(f"unknown action {action.kind!r}")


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
    """Follow the whole ``word`` from ``origin``, facing ``heading`` degrees; every ``[``
    must be closed."""
    geometry, _ = trace(program, word, step, State(origin[0], origin[1], heading), closed=True)
    return geometry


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
    symbols = np.frombuffer(word, dtype=np.uint8)
    codes, turns, where = _operations(program, symbols)
    push, pop = codes == PUSH, codes == POP
    branched = bool(push.any() or pop.any())
    jumps = None
    carried = 0  # saved states of start.stack that this word re-entered
    if branched:
        depth = np.cumsum(push.astype(np.int64) - pop)
        lowest = int(depth.min())
        if lowest < -len(start.stack):
            i = int(where[np.argmax(depth < -len(start.stack))])
            raise InterpretError(
                f"{chr(word[i])!r} at position {offset + i + 1} of the word "
                f"pops an empty stack{_near(word, i)}"
            )
        if lowest < 0:  # pops reach into states saved before this word
            carried = -lowest
            codes, turns, where, jumps = _carried_prefix(start, carried, codes, turns, where)
            push, pop = codes == PUSH, codes == POP
            depth = np.cumsum(push.astype(np.int64) - pop)
    unit = program.unit
    if unit is not None and not all(_whole(h, unit) for h in _headings(start)):
        unit = None  # a start heading off the unit's grid: count in degrees
    if unit is not None:
        headings = _integer_headings(turns, unit, start, push, pop, depth if branched else None)
        directions = int(360 / unit)
    else:
        if branched:
            turns = turns + _branch_corrections(turns, _order(depth, pop), push, pop)
        headings = start.heading + np.cumsum(turns)
        directions = 0

    # Positions change only at steps; keep the operations that step, mark, branch or jump.
    spatial = np.flatnonzero(codes != TURN)
    s_codes = codes[spatial]
    moves = np.flatnonzero((s_codes == DRAW) | (s_codes == MOVE))
    dx = np.zeros(s_codes.size)
    dy = np.zeros(s_codes.size)
    cos, sin = _directions(headings[spatial[moves]], unit, directions)
    dx[moves] = step * cos
    dy[moves] = step * sin
    if jumps is not None:
        at = np.searchsorted(spatial, jumps[0])
        dx[at], dy[at] = jumps[1], jumps[2]
    if branched:
        s_push, s_pop = s_codes == PUSH, s_codes == POP
        order = _order(depth[spatial], s_pop)
        dx += _branch_corrections(dx, order, s_push, s_pop)
        dy += _branch_corrections(dy, order, s_push, s_pop)
    vertices = np.empty((s_codes.size + 1, 2))
    vertices[0] = (start.x, start.y)
    np.cumsum(dx, out=vertices[1:, 0])
    np.cumsum(dy, out=vertices[1:, 1])
    vertices[1:, 0] += start.x
    vertices[1:, 1] += start.y

    draws = np.flatnonzero(s_codes == DRAW) + 1
    leaves = vertices[np.flatnonzero(s_codes == LEAF) + 1]
    end_heading = _degrees(headings[-1], unit) if headings.size else start.heading
    end = (float(vertices[-1, 0]), float(vertices[-1, 1]))
    stack: tuple[tuple[float, float, float], ...] = start.stack
    if branched:
        kept = start.stack[: len(start.stack) - carried]
        stack = kept + _open_states(
            codes, depth, spatial, vertices, headings, unit, word, where, offset, closed
        )
    geometry = Geometry(
        vertices, draws, leaves, (start.x, start.y), end, start.heading, end_heading
    )
    return geometry, State(end[0], end[1], end_heading, stack)


def trace_chunks(
    program: Program, chunks: Iterable[bytes], step: float, start: State
) -> Iterator[tuple[Geometry, State]]:
    """:func:`trace` over consecutive pieces of one word, each from where the last ended."""
    state, offset = start, 0
    for chunk in chunks:
        geometry, state = trace(program, chunk, step, state, offset=offset)
        offset += len(chunk)
        yield geometry, state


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


def _carried_prefix(
    start: State, needed: int, codes: np.ndarray, turns: np.ndarray, where: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Operations that re-enter the ``needed`` innermost saved states before the word: jump
    to each and push it, then jump back to the current state. A pop of the word that reaches
    below its own pushes then restores one of them, as the stack would."""
    saved = start.stack[-needed:]
    points = [*saved, (start.x, start.y, start.heading)]
    prefix_codes, prefix_turns, jx, jy = [], [], [], []
    x, y, heading = start.x, start.y, start.heading
    for k, (px, py, ph) in enumerate(points):
        prefix_codes.append(JUMP)
        prefix_turns.append(ph - heading)
        jx.append(px - x)
        jy.append(py - y)
        x, y, heading = px, py, ph
        if k < len(saved):
            prefix_codes.append(PUSH)
            prefix_turns.append(0.0)
    size = len(prefix_codes)
    jump_at = np.flatnonzero(np.asarray(prefix_codes) == JUMP)
    return (
        np.concatenate([np.asarray(prefix_codes, np.int8), codes]),
        np.concatenate([np.asarray(prefix_turns), turns]),
        np.concatenate([np.full(size, -1, np.int64), where]),
        (jump_at, np.asarray(jx), np.asarray(jy)),
    )


def _headings(start: State) -> list[float]:
    return [start.heading, *(h for _, _, h in start.stack)]


def _whole(heading: float, unit: Fraction) -> bool:
    steps = heading / float(unit)
    return abs(steps - round(steps)) < 1e-9


def _integer_headings(
    turns: np.ndarray,
    unit: Fraction,
    start: State,
    push: np.ndarray,
    pop: np.ndarray,
    depth: np.ndarray | None,
) -> np.ndarray:
    """Headings after each operation, in whole units, reduced modulo a full turn."""
    directions = int(360 / unit)
    steps = np.rint(turns / float(unit)).astype(np.int64)
    if depth is not None:
        steps += _branch_corrections(steps, _order(depth, pop), push, pop)
    headings = np.cumsum(steps)
    headings += round(start.heading / float(unit))
    headings %= directions
    return headings


def _directions(
    headings: np.ndarray, unit: Fraction | None, directions: int
) -> tuple[np.ndarray, np.ndarray]:
    """cos and sin of the headings: a table of the unit's multiples, or computed."""
    if unit is not None:
        angles = np.arange(directions) * (2 * np.pi / directions)
        return _clean(np.cos(angles))[headings], _clean(np.sin(angles))[headings]
    radians = np.deg2rad(np.mod(headings, 360.0))
    return _clean(np.cos(radians)), _clean(np.sin(radians))


def _degrees(heading: float | np.integer, unit: Fraction | None) -> float:
    return float(heading) * float(unit) if unit is not None else float(heading)


def _order(depth: np.ndarray, pop: np.ndarray) -> np.ndarray:
    """Operations sorted stably by the depth of the branch they belong to (a ``]`` belongs to
    the branch it closes); small integers sort by radix."""
    level = depth + pop
    if level.size and level.max() < (1 << 16) and level.min() >= 0:
        level = level.astype(np.uint16)
    return np.argsort(level, kind="stable")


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


def _open_states(
    codes: np.ndarray,
    depth: np.ndarray,
    spatial: np.ndarray,
    vertices: np.ndarray,
    headings: np.ndarray,
    unit: Fraction | None,
    word: bytes,
    where: np.ndarray,
    offset: int,
    closed: bool,
) -> tuple[tuple[float, float, float], ...]:
    """The states saved at the word's pushes still open at its end, outermost first."""
    suffix_min = np.minimum.accumulate(depth[::-1])[::-1]
    open_pushes = np.flatnonzero((codes == PUSH) & (suffix_min >= depth))
    if closed and open_pushes.size:
        i = int(where[open_pushes[0]])
        raise InterpretError(
            f"{chr(word[i])!r} at position {offset + i + 1} of the word is "
            f"never closed{_near(word, i)}"
        )
    # A push is a spatial operation: its vertex is where the turtle stood.
    at = np.searchsorted(spatial, open_pushes) + 1
    states = [
        (float(vertices[a, 0]), float(vertices[a, 1]), _degrees(headings[p], unit))
        for a, p in zip(at.tolist(), open_pushes.tolist(), strict=True)
    ]
    return tuple(states)


def _near(word: bytes, i: int) -> str:
    lo, hi = max(0, i - 10), min(len(word), i + 11)
    return f" (near {word[lo:hi].decode('ascii')!r})"


def _clean(values: np.ndarray) -> np.ndarray:
    """cos and sin of multiples of 90 degrees are exactly 0, not 6e-17."""
    values[np.abs(values) < 1e-15] = 0.0
    return values
