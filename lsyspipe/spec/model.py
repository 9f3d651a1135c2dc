"""The data model of a spec: frozen dataclasses, built by :mod:`lsyspipe.spec` from YAML.

A :class:`Spec` is an L-system (axiom, rules or productions, how each symbol draws) with how
it is drawn (:class:`Style`) and what must hold for it (:class:`Expectations`). Every value
has been checked by the loader: symbols are one ASCII character, numbers are finite.
"""

from __future__ import annotations

import math
import types
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from ..errors import Problem
from .actions import Action
from .modules import ModuleWord, Production
from .numbers import Expression, Number, parse_number

__all__ = ["BoxDimension", "Expectations", "Rule", "Spec", "Style", "frozen_map"]


def _cut(text: str, most: int = 60) -> str:
    """``text``, or its first ``most`` characters and an ellipsis."""
    return text if len(text) <= most else text[: most - 1] + "…"


def frozen_map(items: Mapping[Any, Any] | None = None) -> Mapping[Any, Any]:
    """A read-only mapping of ``items``."""
    return types.MappingProxyType(dict(items or {}))


@dataclass(frozen=True)
class Rule:
    """The successors of one symbol; more than one makes the rule stochastic."""

    symbol: str
    successors: tuple[str, ...]
    weights: tuple[float, ...]

    @property
    def stochastic(self) -> bool:
        """Whether the rule chooses among successors."""
        return len(self.successors) > 1


@dataclass(frozen=True)
class Style:
    """How a spec is drawn (``render`` in the YAML)."""

    stroke: str = "#1d3557"
    background: str = "#ffffff"
    stroke_width: float = 1.0
    size: int = 1024
    leaf_color: str = "#2a9d8f"
    leaf_size: float = 3.0
    palette: tuple[str, ...] = ()
    width_factor: float = 0.5**0.5

    @property
    def colors(self) -> tuple[str, ...]:
        """The colours a drawing's colour indices count through (the stroke alone by default)."""
        return self.palette or (self.stroke,)

    def at(self, size: int) -> Style:
        """This style for a picture of ``size`` pixels, its lines and leaves scaled with it
        (never thinner than 0.6 of a pixel, nor leaves under 1)."""
        factor = size / self.size
        return replace(
            self,
            size=size,
            stroke_width=max(0.6, self.stroke_width * factor),
            leaf_size=max(1.0, self.leaf_size * factor),
        )


@dataclass(frozen=True)
class BoxDimension:
    """``expect.box_dimension``: the value, its tolerance, the depth and the largest box."""

    value: Number
    tolerance: float = 0.05
    iterations: int | None = None
    largest_box: float = 0.25


@dataclass(frozen=True)
class Expectations:
    """The ``expect`` block: what must hold, checked by ``lsyspipe verify``."""

    length_ratio: Number | None = None
    segments: Expression | None = None
    segments_at: Mapping[int, int] = field(default_factory=lambda: types.MappingProxyType({}))
    similarity_dimension: Number | None = None
    box_dimension: BoxDimension | None = None
    closed: bool | None = None
    area_ratio: Number | None = None

    @property
    def stated(self) -> bool:
        """Whether anything is stated, so that there is something to check."""
        return self != Expectations()


@dataclass(frozen=True, repr=False)
class Spec:
    """A validated L-system spec; symbols are one ASCII character each."""

    name: str
    axiom: str
    rules: Mapping[str, Rule] = field(default_factory=frozen_map)
    title: str = ""
    description: str = ""
    angle: Number = field(default_factory=lambda: parse_number(90))
    heading: Number = field(default_factory=lambda: parse_number(0))
    step: Number = field(default_factory=lambda: parse_number(1))
    scale: Number = field(default_factory=lambda: parse_number(1))
    iterations: int = 4
    seed: int = 0
    actions: Mapping[str, tuple[Action, ...]] = field(default_factory=frozen_map)
    style: Style = field(default_factory=Style)
    expect: Expectations = field(default_factory=Expectations)
    source: str | None = None
    productions: tuple[Production, ...] = ()
    ignore: str = ""
    parametric: bool = False
    axiom_word: ModuleWord | None = None
    #: The spec's named numbers (``constants``), which its expressions use by name.
    constants: Mapping[str, Number] = field(default_factory=frozen_map)
    #: Where the spec's fields and its rules' keys are written in ``source``: line and
    #: column by path (``("iterations",)``, ``("rules", "F")``), for errors found later.
    where: Mapping[tuple[str, ...], tuple[int, int]] = field(
        default_factory=frozen_map, compare=False, repr=False
    )

    def __repr__(self) -> str:
        """One line: the name, the axiom and rules, the angle and the depth.

        >>> from lsyspipe.spec import loads
        >>> loads("name: koch\\naxiom: F\\nrules: {F: F+F--F+F}\\nangle: 60\\nscale: 1/3")
        Spec('koch', axiom='F', rules={F: F+F--F+F}, angle=60, scale=1/3, iterations=4)
        """
        axiom = self.axiom_word.text() if self.axiom_word is not None else self.axiom
        if self.productions:
            rules = ", ".join(
                f"{p.key}: {' | '.join(p.successor_texts())}" for p in self.productions
            )
        else:
            rules = ", ".join(f"{s}: {' | '.join(r.successors)}" for s, r in self.rules.items())
        shown = f"Spec({self.name!r}, axiom={_cut(axiom)!r}, rules={{{_cut(rules)}}}"
        shown += f", angle={self.angle.text}"
        if self.scale.text != "1":
            shown += f", scale={self.scale.text}"
        return f"{shown}, iterations={self.iterations})"

    @property
    def empty_note(self) -> str:
        """What a picture of a drawing of nothing says instead."""
        return f"{self.display_title}: nothing to draw"

    @property
    def display_title(self) -> str:
        """The title, or the name where there is none."""
        return self.title or self.name

    @property
    def stochastic(self) -> bool:
        """Whether any rule or production chooses among successors."""
        return any(rule.stochastic for rule in self.rules.values()) or any(
            p.stochastic for p in self.productions
        )

    @property
    def general(self) -> bool:
        """Whether the spec has context-sensitive or parametric rules: then ``productions``
        holds every rule (context rules first) and words are rewritten module by module."""
        return self.parametric or bool(self.productions)

    @property
    def predictable(self) -> bool:
        """Whether the growth matrix gives its counts exactly: deterministic and context-free,
        without parameters."""
        return not self.general and not self.stochastic

    def symbols(self) -> str:
        """Every symbol the axiom and the rules can produce, sorted, without repeats."""
        found = set(self.axiom if self.axiom_word is None else self.axiom_word.symbols)
        for rule in self.rules.values():
            found |= {rule.symbol, *"".join(rule.successors)}
        for production in self.productions:
            found.add(production.strict.symbol)
            found |= {t.symbol for successor in production.successors for t in successor}
        return "".join(sorted(found))

    def problem(self, path: tuple[str, ...], message: str) -> Problem:
        """``message`` located where ``path`` is written in the spec's file (unlocated, line
        0, for a spec not read from a file)."""
        line, column = self.where.get(path, (0, 0))
        return Problem(self.source or self.name, line, column, path, message)

    def step_at(self, n: int) -> float:
        """The step length used to draw iteration ``n``: ``step * scale**n`` (infinite
        where that is beyond the floats, which the drawers refuse)."""
        try:
            return self.step.value * self.scale.value**n
        except OverflowError:
            return math.inf
