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

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .numbers import Number

if TYPE_CHECKING:  # a spec holds actions; only the type is needed here
    from .spec import Spec

__all__ = [
    "DEFAULT_ACTIONS",
    "NAMED_ACTIONS",
    "PRIMITIVE_ACTIONS",
    "STYLE_ACTIONS",
    "VALUED_ACTIONS",
    "Action",
    "actions_for",
    "needs_pen",
    "uses",
]

#: Primitives written as a name; ``width`` sets the width to a module's argument, or
#: multiplies it by ``render.width_factor`` without one.
NAMED_ACTIONS = (
    "draw",
    "move",
    "left",
    "right",
    "reverse",
    "push",
    "pop",
    "leaf",
    "width",
    "next_color",
    "begin_polygon",
    "vertex",
    "end_polygon",
    "cut",
    "swap_turns",
)
#: Primitives written as ``{kind: number}``.
VALUED_ACTIONS = ("turn", "scale_step", "width", "scale_width", "color", "color_shift")
PRIMITIVE_ACTIONS = tuple(dict.fromkeys((*NAMED_ACTIONS, *VALUED_ACTIONS)))

#: Actions only the pen performs: they change the drawing state that the vectorised turtle
#: does not carry (width, colour, polygons, the step, swapped turns) or cut a branch off.
STYLE_ACTIONS = frozenset(
    {
        "swap_turns",
        "width",
        "scale_width",
        "next_color",
        "color",
        "color_shift",
        "begin_polygon",
        "vertex",
        "end_polygon",
        "cut",
        "scale_step",
    }
)


@dataclass(frozen=True)
class Action:
    """One turtle primitive: a ``kind`` of :data:`PRIMITIVE_ACTIONS`, and the number of the
    ``{kind: number}`` forms (degrees for ``turn``)."""

    kind: str
    value: Number | None = None

    @property
    def degrees(self) -> Number | None:
        return self.value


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


def uses(spec: Spec, kinds: Iterable[str]) -> bool:
    """Whether a symbol that ``spec`` can produce stands for an action of ``kinds``."""
    wanted = set(kinds)
    actions = actions_for(spec)
    return any(a.kind in wanted for s in spec.symbols() for a in actions.get(s, ()))


def needs_pen(spec: Spec) -> bool:
    """Whether words of ``spec`` must be drawn by the pen: parameters, or a symbol it uses
    that stands for a style action. Everything else the vectorised turtle draws (and, where
    its rules allow, :mod:`lsyspipe.compose` draws without the word)."""
    return spec.parametric or uses(spec, STYLE_ACTIONS)
