"""The pen: the turtle for words the vectorised one cannot draw, one module at a time.

Two things send a word here. Parameters: ``F(2.5)`` steps 2.5 steps, ``+(30)`` turns 30
degrees, ``!(3)`` sets the line width to 3; each primitive that takes a number takes the
module's first argument in place of its own. And ABOP's drawing symbols, whose state the
turtle carries and ``[ ]`` save and restore: ``!`` line width, ``'`` the next colour of
``render.palette``, ``{ . }`` filled polygons (``.`` records a vertex), ``%`` cut the rest
of the branch, ``{scale_step: r}`` (the step times r), and ``swap_turns`` (Fractint's ``!``:
left and right trade places until it comes again or the branch ends).

Most of these words are followed in bulk, by numpy over all their modules at once
(:mod:`lsyspipe.drawing.bulk`); the loop here follows the rest (a cut, swapped turns, a
scaled step or width), one module at a time, and says what is wrong with a word. Either
gives the same :class:`~lsyspipe.drawing.geometry.Geometry`, with widths, colours and
polygons where the drawing has them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import NamedTuple

import numpy as np

from ..errors import Advice, InterpretError
from ..spec.actions import KINDS, Action, Kind, turn
from ..spec.model import Spec
from ..spec.modules import ModuleWord
from . import bulk
from .geometry import Geometry, Polygon

__all__ = ["loop", "run"]

#: The largest colour index (an index into the palette, counted round it).
MAX_COLOR = 2**31 - 1


def run(
    spec: Spec,
    actions: Mapping[str, tuple[Action, ...]],
    word: bytes | ModuleWord,
    step: float,
    heading: float,
    origin: tuple[float, float] = (0.0, 0.0),
) -> Geometry:
    """Follow ``word`` with the given ``actions`` of its symbols; every ``[`` must close.
    In bulk (:mod:`lsyspipe.drawing.bulk`) where its actions allow, else one module at a
    time (:func:`loop`)."""
    drawn = bulk.run(spec, actions, word, step, heading, origin)
    return drawn if drawn is not None else loop(spec, actions, word, step, heading, origin)


def loop(
    spec: Spec,
    actions: Mapping[str, tuple[Action, ...]],
    word: bytes | ModuleWord,
    step: float,
    heading: float,
    origin: tuple[float, float] = (0.0, 0.0),
) -> Geometry:
    """:func:`run`, one module at a time, whatever the word's actions."""
    if isinstance(word, ModuleWord):
        symbols, args = word.symbols, word.args
    else:
        symbols, args = word.decode("ascii"), ((),) * len(word)
    try:
        return _follow(spec, actions, symbols, args, step, heading, origin)
    except (ValueError, OverflowError) as error:  # math's domain error, an infinite heading
        raise InterpretError(
            f"{spec.name}: the drawing leaves the range of floating-point numbers ({error})",
            Advice("n", other="a step, a scale, an angle or a module's argument"),
        ) from None


def _follow(
    spec: Spec,
    actions: Mapping[str, tuple[Action, ...]],
    symbols: str,
    args: tuple[tuple[float, ...], ...],
    step: float,
    heading: float,
    origin: tuple[float, float],
) -> Geometry:
    """The loop over the word, its state in local names (what a module does most, a step
    or a turn, is a few operations on them); a style action is the pen's to do."""
    pen, start_heading = _Pen(spec, step, heading, origin), heading
    programs = {s: tuple(_Step.of(a, spec) for a in program) for s, program in actions.items()}
    stack, vertices, leaves = pen.stack, pen.vertices, pen.leaves
    draws, widths, colors = pen.draws, pen.widths, pen.colors
    x, y, width, color, swapped = origin[0], origin[1], 1.0, 0, False
    cos, sin, radians = math.cos, math.sin, math.radians
    i, size = 0, len(symbols)
    while i < size:
        values = args[i]
        arg = values[0] if values else None
        for primitive in programs.get(symbols[i], ()):
            does = primitive.does
            if does == "draw" or does == "move":
                length = step * (1.0 if arg is None else arg)
                rad = radians(heading)
                nx, ny = x + length * cos(rad), y + length * sin(rad)
                if does == "draw":
                    if vertices[-1] != (x, y):
                        vertices.append((x, y))
                    vertices.append((nx, ny))
                    draws.append(len(vertices) - 1)
                    widths.append(width)
                    colors.append(color)
                x, y = nx, ny
            elif does == "turn":
                if arg is None and not swapped:
                    heading = heading + primitive.degrees
                else:
                    heading = heading + _degrees(primitive, arg, swapped)
            elif does == "push":
                stack.append((x, y, heading, step, width, color, swapped))
            elif does == "pop":
                if not stack:
                    raise InterpretError(
                        f"{symbols[i]!r} at position {i + 1} of the word pops an empty stack"
                    )
                x, y, heading, step, width, color, swapped = stack.pop()
            elif does == "leaf":
                leaves.append((x, y))
            elif primitive.action.kind == "cut":
                i = _end_of_branch(symbols, actions, i)
                break
            else:  # a style action: the pen's, on the state as it stands
                state = (x, y, heading, step, width, color, swapped)
                step, width, color, swapped = pen.styled(primitive, arg, state)
        i += 1
    pen.x, pen.y, pen.heading = x, y, heading
    return pen.finished(spec.name, origin, start_heading)


def _degrees(step: _Step, arg: float | None, swapped: bool) -> float:
    """A turn's degrees: its own, or the module's argument (against the angle for a turn
    that goes against it); swapped turns change the sign of those that can swap."""
    if arg is None:
        degrees = step.degrees
    elif step.kind.angles < 0:
        degrees = -arg
    else:
        degrees = arg
    return -degrees if swapped and step.kind.swaps else degrees


class _Step(NamedTuple):
    """An action as the pen does it: what it does (its entry in
    :data:`lsyspipe.spec.actions.KINDS`) and, for a turn, its degrees without an argument."""

    action: Action
    kind: Kind
    does: str
    degrees: float

    @classmethod
    def of(cls, action: Action, spec: Spec) -> _Step:
        """``action`` of ``spec`` (whose angle its turns take)."""
        kind = KINDS[action.kind]
        degrees = turn(action, spec.angle)[0] if kind.does == "turn" else 0.0
        return cls(action, kind, kind.does, degrees)


class _Pen:
    """The pen as it follows a word: where it stands (position, heading, step, width,
    colour, whether turns are swapped: changed in place, a tuple of them saved by ``[``),
    its stack, and what it has drawn."""

    def __init__(self, spec: Spec, step: float, heading: float, origin: tuple[float, float]):
        self.factor = spec.style.width_factor
        self.x, self.y, self.heading, self.step = origin[0], origin[1], heading, step
        self.width, self.color, self.swapped = 1.0, 0, False  # swapped: Fractint's !
        self.stack: list[tuple[float, float, float, float, float, int, bool]] = []
        self.vertices = [origin]
        self.draws: list[int] = []
        self.widths: list[float] = []
        self.colors: list[int] = []
        self.leaves: list[tuple[float, float]] = []
        self.polygons: list[Polygon] = []
        self.open_polygons: list[tuple[int, list[tuple[float, float]]]] = []

    def styled(
        self,
        step: _Step,
        arg: float | None,
        state: tuple[float, float, float, float, float, int, bool],
    ) -> tuple[float, float, int, bool]:
        """Do one style action from ``state`` (position, heading, step, width, colour,
        swapped), as :data:`lsyspipe.spec.actions.KINDS` says, a module's argument ``arg``
        over its number; the step, width, colour and swapped turns after it."""
        self.x, self.y, self.heading, self.step, self.width, self.color, self.swapped = state
        value = step.action.value.value if step.action.value is not None else None
        self.style(step.action.kind, value if arg is None else arg, arg)
        return self.step, self.width, self.color, self.swapped

    def finished(self, name: str, origin: tuple[float, float], heading: float) -> Geometry:
        """What the pen drew, refused where a ``[`` is never closed or a colour index is
        out of range."""
        if self.stack:
            raise InterpretError(f"{len(self.stack)} '[' of the word are never closed")
        if self.colors and max(max(self.colors), -min(self.colors)) > MAX_COLOR:
            raise InterpretError(f"{name}: a colour index beyond {MAX_COLOR:,}")
        return self.geometry(origin, heading)

    def style(self, kind: str, given: float | None, arg: float | None) -> None:
        """A style action: width, colour, polygons, the step, swapped turns."""
        if kind == "swap_turns":
            self.swapped = not self.swapped
        elif kind == "width":
            self.width = self.width * self.factor if given is None else given
        elif kind == "next_color":
            self.color = self.color + 1 if arg is None else int(arg)
        elif kind == "begin_polygon":
            self.open_polygons.append((self.color, []))
        elif kind == "vertex" and self.open_polygons:
            self.open_polygons[-1][1].append((self.x, self.y))
        elif kind == "end_polygon" and self.open_polygons:
            color, points = self.open_polygons.pop()
            if len(points) >= 3:
                self.polygons.append(Polygon(np.asarray(points, dtype=np.float64), color))
        elif given is None:  # the schema gives every other action its number
            return
        elif kind == "scale_width":
            self.width = self.width * given
        elif kind == "scale_step":
            self.step = self.step * given
        elif kind == "color":
            self.color = int(given)
        elif kind == "color_shift":
            self.color = self.color + int(given)

    def geometry(self, origin: tuple[float, float], heading: float) -> Geometry:
        """What the pen drew, as a :class:`~lsyspipe.drawing.geometry.Geometry`."""
        return Geometry(
            np.asarray(self.vertices, dtype=np.float64).reshape(-1, 2),
            np.asarray(self.draws, dtype=np.int64),
            np.asarray(self.leaves, dtype=np.float64).reshape(-1, 2),
            origin,
            (self.x, self.y),
            heading,
            self.heading,
            None if self.widths.count(1.0) == len(self.widths) else np.asarray(self.widths),
            None if not any(self.colors) else np.asarray(self.colors, dtype=np.int64),
            tuple(self.polygons),
        )


def _end_of_branch(symbols: str, actions: Mapping[str, tuple[Action, ...]], i: int) -> int:
    """The position before the module that closes the branch holding ``i`` (the end of the
    word at the top level): a cut skips to there, and the closing pop then runs."""
    depth = 0
    for j in range(i + 1, len(symbols)):
        for action in actions.get(symbols[j], ()):
            if action.does == "push":
                depth += 1
            elif action.does == "pop":
                if depth == 0:
                    return j - 1
                depth -= 1
    return len(symbols)
