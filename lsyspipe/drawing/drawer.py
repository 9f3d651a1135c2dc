"""The one place that chooses how a spec is drawn, and the plan of a drawing made once.

Four strategies draw, and know nothing of budgets or of each other:

====================================  ==============================================
words                                 drawn by
====================================  ==============================================
deterministic, context-free, on a     ``compose``: :mod:`lsyspipe.drawing.compose`, from the
unit grid, balanced rules             drawings of the iteration before, no word
any other word of plain operations    ``turtle``: :mod:`lsyspipe.drawing.turtle`, a few numpy
                                      passes per piece of the word
parameters, ABOP's drawing state      ``pen``: :mod:`lsyspipe.drawing.pen`, in bulk where its
                                      actions allow (:mod:`~lsyspipe.drawing.bulk`), else one
                                      module at a time
a word too long to hold, measured     ``stream``: the turtle over the word's pieces
only (:func:`lsyspipe.measurement.measure.follow`)  (deterministic words of plain operations)
====================================  ==============================================

:func:`choose` decides, and nothing else does. :func:`plan` is a drawing's plan: the depth
resolved (the one asked for, or the spec's ``iterations``), checked against the limits once
(:mod:`~lsyspipe.rewriting.budget`: the word's length, the memory, the step's range), refused
with the
deepest depth that fits, and the drawer chosen; :func:`drawing` and :func:`drawings` trust it.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from ..errors import Advice, InterpretError
from ..limits import DEFAULT, Limits
from ..rewriting import budget, growth, rewrite
from ..rewriting.budget import MAX_COORDINATE
from ..spec.actions import Action, actions_for, needs_pen, uses
from ..spec.model import Spec
from ..spec.modules import ModuleWord
from . import compose, pen, turtle
from .geometry import Geometry

__all__ = [
    "DRAWERS",
    "Drawn",
    "Plan",
    "choose",
    "drawing",
    "drawings",
    "in_range",
    "interpret",
    "plan",
    "segments_in",
    "vectorised",
]

#: The strategies, by the names :func:`choose` gives.
DRAWERS = ("compose", "turtle", "pen", "stream")


def vectorised(spec: Spec) -> bool:
    """Whether the vectorised turtle follows the words of ``spec`` (else the pen does)."""
    return not needs_pen(spec)


def choose(spec: Spec, symbols: int | None = None, stream_above: int | None = None) -> str:
    """The drawer of ``spec``'s drawings (:data:`DRAWERS`); ``stream`` where a word of
    ``symbols`` is over ``stream_above`` and can be followed in pieces (asked by a stage
    that keeps no geometry)."""
    return _choice(spec, symbols, stream_above)[0]


def _choice(
    spec: Spec, symbols: int | None = None, stream_above: int | None = None
) -> tuple[str, compose.Composition | None]:
    """:func:`choose`'s drawer, and the composition where it is ``compose``."""
    long = stream_above is not None and symbols is not None and symbols > stream_above
    parts = compose.composition(spec) if spec.predictable else None
    pen = parts is None and needs_pen(spec)
    if long and spec.predictable and not pen:
        return "stream", None
    if parts is not None:
        return "compose", parts
    return ("pen" if pen else "turtle"), None


@dataclass(frozen=True)
class Plan:
    """A drawing checked before any work: the spec, the depth to draw (and ``ahead`` more
    iterations for :func:`drawings`, which a length ratio needs), the longest word on the
    way as the growth matrix predicts it (for stochastic rules the length it surely
    reaches; 0 where context or parameters decide it: the limits are held as those words
    are made), the drawer, and the limits it was checked against; for a deterministic
    context-free spec the length of the word at ``depth``, and what the drawer needs of
    the spec (``compose``: the composition; ``turtle``: the program; ``pen``: the
    actions), and the depths whose words are to be followed in pieces, never held
    (``streamed``, by the turtle's program). The stages that take it trust it."""

    spec: Spec
    depth: int
    symbols: int
    drawer: str
    limits: Limits
    ahead: int = 0
    length: int | None = None
    parts: compose.Composition | None = None
    program: turtle.Program | None = None
    actions: Mapping[str, tuple[Action, ...]] | None = None
    streamed: frozenset[int] = frozenset()


def plan(
    spec: Spec,
    n: int | None = None,
    *,
    limits: Limits = DEFAULT,
    ahead: int = 0,
    stream_above: int | None = None,
) -> Plan:
    """The plan of drawing iteration ``n`` of ``spec`` (default its ``iterations``, refused
    located at that line of the spec), and ``ahead`` iterations more, refused before any
    work where it is over the limits, naming the deepest depth that fits.

    With ``stream_above`` (a stage that keeps no drawing, as measuring does), the depths
    whose words are longer are to be followed in pieces (the plan's ``streamed``): held to
    the symbols' limit, not to the memory, which only the deepest drawn depth is."""
    depth = spec.iterations if n is None else n
    last, named = depth + ahead, n is None
    keeps = stream_above is None  # the drawing of every depth
    symbols = _checked(spec, depth, named, limits, drawing=keeps)
    if ahead:
        symbols = _checked(spec, last, False, limits, drawing=keeps)
    streamed = frozenset() if keeps else _streamed(spec, last, stream_above)
    if not keeps:
        drawn = [k for k in range(last + 1) if k not in streamed]
        budget.check_step(spec, last)
        if drawn:  # the deepest drawing is held to the memory
            _checked(spec, drawn[-1], named and drawn[-1] == depth, limits, drawing=True)
    length = None
    if spec.predictable:  # the longest word on the way need not be the last
        length = growth.word_length(spec, growth.effective_depth(spec, depth))
    drawer, parts = _choice(spec)
    program = turtle.program_for(spec) if drawer == "turtle" or streamed else None
    actions = actions_for(spec) if drawer == "pen" else None
    return Plan(
        spec, depth, symbols, drawer, limits, ahead, length, parts, program, actions, streamed
    )


def _checked(spec: Spec, depth: int, named: bool, limits: Limits, drawing: bool) -> int:
    """The budget's check of ``depth``, located at the spec's ``iterations`` where it is
    the depth it ``named``."""
    if named:
        return budget.check_iterations(spec, limits=limits, drawing=drawing)
    return budget.check_requested(spec, depth, limits=limits, drawing=drawing)


def _streamed(spec: Spec, last: int, stream_above: int | None) -> frozenset[int]:
    """The depths up to ``last`` whose words are over ``stream_above`` symbols and can be
    followed in pieces."""
    if stream_above is None or not spec.predictable or needs_pen(spec):
        return frozenset()
    lengths = (
        (k, growth.word_length(spec, growth.effective_depth(spec, k))) for k in range(last + 1)
    )
    return frozenset(k for k, length in lengths if choose(spec, length, stream_above) == "stream")


def drawing(chosen: Plan, n: int | None = None) -> tuple[int, Geometry]:
    """The length of the word of iteration ``n`` (default the plan's depth, or one below
    it) and its geometry, by the plan's drawer: composed where that applies (the word is
    never made), else the word expanded and followed."""
    spec, depth = chosen.spec, chosen.depth if n is None else n
    if chosen.drawer == "compose":
        composed = compose.compose(spec, depth, chosen.parts)
        assert composed is not None  # choose said it applies
        length = chosen.length if depth == chosen.depth else None
        if length is None:
            length = growth.word_length(spec, growth.effective_depth(spec, depth))
        return length, in_range(spec, depth, composed)
    word = rewrite.expand_checked(spec, depth, chosen.limits, drawing=True)  # as planned
    return len(word), in_range(spec, depth, _follow(chosen, word, depth))


def drawings(chosen: Plan) -> Iterator[tuple[int, Geometry]]:
    """:func:`drawing` of iterations 0 to the plan's depth and those ahead, one at a time;
    with context or parameters each word is rewritten from the one before rather than from
    the axiom."""
    spec, last = chosen.spec, chosen.depth + chosen.ahead
    if not spec.general:
        for n in range(last + 1):
            yield drawing(chosen, n)
        return
    before: tuple[bytes | ModuleWord, float, Geometry] | None = None
    for n, word in enumerate(rewrite.iterate_checked(spec, last, chosen.limits)):
        budget.check_step(spec, n)  # a module's argument may grow the step as it is made
        step = spec.step_at(n)
        if before is not None and before[1] == step and before[0] == word:
            geometry = before[2]  # a word that stopped growing: the same drawing again
        else:
            geometry = in_range(spec, n, _follow(chosen, word, n))
        before = (word, step, geometry)
        yield len(word), geometry


def _follow(chosen: Plan, word: bytes | ModuleWord, n: int) -> Geometry:
    """``word``, of iteration ``n``, followed by the plan's pen, or else its turtle."""
    spec, step, heading = chosen.spec, chosen.spec.step_at(n), chosen.spec.heading.value
    if chosen.actions is not None:
        return pen.run(spec, chosen.actions, word, step, heading)
    assert chosen.program is not None and isinstance(word, bytes)  # the plan's turtle
    return turtle.run(chosen.program, word, step, heading)


class Drawn:
    """The drawings of one spec made so far, so that each depth is drawn once whichever
    stage asks for it first (the gallery's card, its checks, its strip); those not made yet
    are planned and drawn as they are asked for, within ``limits``."""

    def __init__(
        self, spec: Spec, limits: Limits = DEFAULT, made: Iterable[tuple[int, Geometry]] = ()
    ) -> None:
        self.spec, self.limits = spec, limits
        self._made = dict(enumerate(made))  # depth: (the word's length, the drawing)
        self._kept: dict[Hashable, Any] = {}

    def at(self, n: int | None = None) -> tuple[int, Geometry]:
        """The length of the word of iteration ``n`` and its drawing (default the spec's
        ``iterations``, refused located there where it is over the limits)."""
        depth = self.spec.iterations if n is None else n
        if depth not in self._made:
            self._made[depth] = drawing(plan(self.spec, n, limits=self.limits))
        return self._made[depth]

    def known(self, n: int) -> tuple[int, Geometry] | None:
        """:meth:`at` where iteration ``n`` is drawn already, else None."""
        return self._made.get(n)

    def kept(self, key: Hashable, make: Callable[[], Any]) -> Any:
        """``make()``, made once under ``key``: a figure measured from these drawings that
        more than one stage asks for (the gallery's table and its checks)."""
        if key not in self._kept:
            self._kept[key] = make()
        return self._kept[key]


def interpret(
    spec: Spec,
    word: bytes | ModuleWord,
    n: int,
    *,
    heading: float | None = None,
    origin: tuple[float, float] = (0.0, 0.0),
) -> Geometry:
    """Draw ``word``, the word of iteration ``n``, with the step ``spec.step_at(n)``: by the
    pen where :func:`choose` says so, else by the vectorised turtle (a word in hand is not
    composed).

    ``heading`` and ``origin`` override where the turtle starts (the spec's heading, (0, 0)).
    """
    start_heading = spec.heading.value if heading is None else heading
    if isinstance(word, ModuleWord) or choose(spec) == "pen":
        return pen.run(spec, actions_for(spec), word, spec.step_at(n), start_heading, origin)
    return turtle.run(turtle.program_for(spec), word, spec.step_at(n), start_heading, origin)


def segments_in(spec: Spec, word: bytes | ModuleWord) -> int:
    """How many segments ``word`` draws: counted without drawing it, unless a ``%`` may cut
    some of them off."""
    if uses(spec, ("cut",)):
        return interpret(spec, word, 0).segment_count
    return turtle.count_segments(spec, word)


def in_range(spec: Spec, n: int, geometry: Geometry) -> Geometry:
    """``geometry``, refused if a point is not finite or beyond :data:`MAX_COORDINATE`."""
    if not geometry.within_range():
        raise InterpretError(
            f"{spec.name}: the drawing at n={n} reaches coordinates beyond "
            f"{MAX_COORDINATE:g} (or not finite numbers)",
            Advice("n", other="a step, a scale or a module's argument"),
        )
    return geometry
