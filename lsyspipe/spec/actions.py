"""The action vocabulary: what a symbol can make the turtle do, in one place.

An action is a primitive (:class:`Action`) of a ``kind``; some kinds take a number
(``{turn: 85}``). Every symbol has a default program of actions (:data:`DEFAULT_ACTIONS`:
ABOP's 2D set and its drawing symbols); a spec's ``actions`` replace some
(:func:`actions_for`). Which drawer a spec needs follows from its actions alone
(:func:`needs_pen`): the vectorised turtle follows words whose symbols only draw, move,
turn, branch and mark leaves; the pen (a loop over modules) carries the drawing state the
style actions change, and module arguments.

The schema's lists of action names are these (a test keeps them equal).

>>> [a.kind for a in DEFAULT_ACTIONS["F"]], "width" in STYLE_ACTIONS
(['draw'], True)
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING

from .numbers import Number

if TYPE_CHECKING:  # a spec holds actions; only the type is needed here
    from .model import Spec

__all__ = [
    "DEFAULT_ACTIONS",
    "KINDS",
    "NAMED_ACTIONS",
    "PRIMITIVE_ACTIONS",
    "STYLE_ACTIONS",
    "VALUED_ACTIONS",
    "Action",
    "Kind",
    "actions_for",
    "needs_pen",
    "turn",
    "uses",
]


@dataclass(frozen=True)
class Kind:
    """What one kind of action does to the turtle's state: the table every drawer reads.

    ``does`` is the turtle's operation: ``draw`` or ``move`` (a step forward, drawn or
    not), ``turn``, ``push``, ``pop``, ``leaf`` (mark the spot), or ``pen`` (a change of the
    drawing state that only the pen carries: width, colour, polygons, the step, swapped
    turns, a cut branch). A turn turns by ``angles`` times the spec's angle, plus
    ``degrees``, plus the action's own number where it is ``valued``; a module's argument
    replaces the whole turn (its sign kept for a turn against the angle). Swapped turns
    (Fractint's ``!``) change the sign of every turn that follows the angle or a number.
    """

    does: str
    angles: int = 0
    degrees: int = 0
    named: bool = True
    valued: bool = False

    @property
    def swaps(self) -> bool:
        """Whether swapped turns change the sign of this turn."""
        return self.angles != 0 or self.valued


#: Every kind of action, in the order the schema lists them. Adding an action is an entry
#: here (the schema's lists follow it, a test keeps them equal); the drawers read ``does``.
KINDS: Mapping[str, Kind] = {
    "draw": Kind("draw"),
    "move": Kind("move"),
    "left": Kind("turn", angles=1),
    "right": Kind("turn", angles=-1),
    "reverse": Kind("turn", degrees=180),
    "turn": Kind("turn", named=False, valued=True),
    "push": Kind("push"),
    "pop": Kind("pop"),
    "leaf": Kind("leaf"),
    "scale_step": Kind("pen", named=False, valued=True),
    # ``width`` alone multiplies the width by ``render.width_factor``; {width: w} sets it.
    "width": Kind("pen", valued=True),
    "scale_width": Kind("pen", named=False, valued=True),
    "color": Kind("pen", named=False, valued=True),
    "color_shift": Kind("pen", named=False, valued=True),
    "next_color": Kind("pen"),
    "begin_polygon": Kind("pen"),
    "vertex": Kind("pen"),
    "end_polygon": Kind("pen"),
    "cut": Kind("pen"),
    "swap_turns": Kind("pen"),
}

#: Primitives written as a name.
NAMED_ACTIONS = tuple(name for name, kind in KINDS.items() if kind.named)
#: Primitives written as ``{kind: number}``.
VALUED_ACTIONS = tuple(name for name, kind in KINDS.items() if kind.valued)
PRIMITIVE_ACTIONS = tuple(KINDS)
#: Actions only the pen performs: they change the drawing state that the vectorised turtle
#: does not carry (width, colour, polygons, the step, swapped turns) or cut a branch off.
STYLE_ACTIONS = frozenset(name for name, kind in KINDS.items() if kind.does == "pen")


@dataclass(frozen=True)
class Action:
    """One turtle primitive: a ``kind`` of :data:`PRIMITIVE_ACTIONS`, and the number of the
    ``{kind: number}`` forms (degrees for ``turn``)."""

    kind: str
    value: Number | None = None

    @property
    def degrees(self) -> Number | None:
        """The number of a ``{turn: degrees}``."""
        return self.value

    @property
    def does(self) -> str:
        """What the turtle does for it: its kind's entry in :data:`KINDS`."""
        return KINDS[self.kind].does


#: What each symbol does unless a spec says otherwise: ABOP's 2D symbols.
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
    "!": (Action("width"),),
    "'": (Action("next_color"),),
    "{": (Action("begin_polygon"),),
    ".": (Action("vertex"),),
    "}": (Action("end_polygon"),),
    "%": (Action("cut"),),
}


def actions_for(spec: Spec) -> dict[str, tuple[Action, ...]]:
    """What each symbol of ``spec`` does: the default actions with its ``actions`` applied."""
    return {**DEFAULT_ACTIONS, **spec.actions}


def turn(action: Action, angle: Number) -> tuple[float, Fraction | None]:
    """The degrees that a turning ``action`` turns by with the spec's ``angle``, as a float
    and exactly where rational; a full turn or more is its remainder (``1e300`` degrees is
    280, exactly: the same heading, and a number a table of directions can hold).

    >>> turn(Action("right"), Number("60", 60.0, Fraction(60)))
    (-60.0, Fraction(-60, 1))
    """
    kind = KINDS[action.kind]
    value = 0.0
    exact: Fraction | None = Fraction(0)
    parts: list[tuple[float, Fraction | None]] = []
    if kind.degrees:
        parts.append((float(kind.degrees), Fraction(kind.degrees)))
    if kind.angles:
        parts.append(
            (kind.angles * angle.value, None if angle.exact is None else kind.angles * angle.exact)
        )
    if kind.valued and action.value is not None:
        parts.append((action.value.value, action.value.exact))
    for part, part_exact in parts:
        value += part
        exact = None if exact is None or part_exact is None else exact + part_exact
    if abs(value) <= 360:
        return value, exact
    if exact is None:
        return math.fmod(value, 360.0), None
    return float(exact % 360), exact % 360


def uses(spec: Spec, kinds: Iterable[str]) -> bool:
    """Whether a symbol that ``spec`` can produce stands for an action of ``kinds``."""
    wanted = set(kinds)
    actions = actions_for(spec)
    return any(a.kind in wanted for s in spec.symbols() for a in actions.get(s, ()))


def needs_pen(spec: Spec) -> bool:
    """Whether words of ``spec`` must be drawn by the pen: parameters, or a symbol it uses
    that stands for a style action. Everything else the vectorised turtle draws (and, where
    its rules allow, :mod:`lsyspipe.drawing.compose` draws without the word)."""
    return spec.parametric or uses(spec, STYLE_ACTIONS)
