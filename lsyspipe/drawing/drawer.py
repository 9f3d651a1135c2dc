"""The one place that chooses how a spec is drawn, and the plan of a drawing made once.

Four strategies draw, and know nothing of budgets or of each other:

====================================  ==============================================
words                                 drawn by
====================================  ==============================================
deterministic, context-free, on a     ``compose``: :mod:`lsyspipe.drawing.compose`, from the
unit grid, balanced rules             drawings of the iteration before, no word
any other word of plain operations    ``turtle``: :mod:`lsyspipe.drawing.turtle`, a few numpy
                                      passes per piece of the word
parameters, ABOP's drawing state      ``pen``: :mod:`lsyspipe.drawing.pen`, one module at a
                                      time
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

from collections.abc import Iterator
from dataclasses import dataclass

from ..errors import Advice, InterpretError
from ..limits import DEFAULT, Limits
from ..rewriting import budget, growth, rewrite
from ..rewriting.budget import MAX_COORDINATE
from ..spec.actions import actions_for, needs_pen, uses
from ..spec.model import Spec
from ..spec.modules import ModuleWord
from . import compose, pen, turtle
from .geometry import Geometry

__all__ = [
    "DRAWERS",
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
    long = stream_above is not None and symbols is not None and symbols > stream_above
    if long and spec.predictable and vectorised(spec):
        return "stream"
    if compose.applies(spec):
        return "compose"
    return "turtle" if vectorised(spec) else "pen"


@dataclass(frozen=True)
class Plan:
    """A drawing checked before any work: the spec, the depth to draw (and ``ahead`` more
    iterations for :func:`drawings`, which a length ratio needs), the longest word on the
    way as the growth matrix predicts it (for stochastic rules the length it surely
    reaches; 0 where context or parameters decide it: the limits are held as those words
    are made), the drawer, and the limits it was checked against. The stages that take it
    trust it."""

    spec: Spec
    depth: int
    symbols: int
    drawer: str
    limits: Limits
    ahead: int = 0


def plan(spec: Spec, n: int | None = None, *, limits: Limits = DEFAULT, ahead: int = 0) -> Plan:
    """The plan of drawing iteration ``n`` of ``spec`` (default its ``iterations``, refused
    located at that line of the spec), and ``ahead`` iterations more, refused before any
    work where it is over the limits, naming the deepest depth that fits."""
    if n is None:
        symbols = budget.check_iterations(spec, limits=limits)
        depth = spec.iterations
    else:
        symbols = budget.check_requested(spec, n, limits=limits)
        depth = n
    if ahead:
        symbols = budget.check_requested(spec, depth + ahead, limits=limits)
    return Plan(spec, depth, symbols, choose(spec), limits, ahead)


def drawing(chosen: Plan, n: int | None = None) -> tuple[int, Geometry]:
    """The length of the word of iteration ``n`` (default the plan's depth, or one below
    it) and its geometry, by the plan's drawer: composed where that applies (the word is
    never made), else the word expanded and followed."""
    spec, depth = chosen.spec, chosen.depth if n is None else n
    if chosen.drawer == "compose":
        composed = compose.compose(spec, depth)
        assert composed is not None  # choose said it applies
        length = growth.word_length(spec, budget.effective_depth(spec, depth))  # the same word
        return length, in_range(spec, depth, composed)
    word = rewrite.expand_checked(spec, depth, chosen.limits)  # the plan checked it
    if spec.stochastic:  # planned by its shortest words: drawn only within the memory
        budget.check_made(spec, depth, len(word), limits=chosen.limits, drawing=True)
    return len(word), in_range(spec, depth, interpret(spec, word, depth))


def drawings(chosen: Plan) -> Iterator[tuple[int, Geometry]]:
    """:func:`drawing` of iterations 0 to the plan's depth and those ahead, one at a time;
    with context or parameters each word is rewritten from the one before rather than from
    the axiom."""
    spec, last = chosen.spec, chosen.depth + chosen.ahead
    if not spec.general:
        for n in range(last + 1):
            yield drawing(chosen, n)
        return
    for n, word in enumerate(rewrite.iterate_checked(spec, last, chosen.limits)):
        budget.check_step(spec, n)  # a module's argument may grow the step as it is made
        yield len(word), in_range(spec, n, interpret(spec, word, n))


def interpret(
    spec: Spec,
    word: bytes | ModuleWord,
    n: int,
    *,
    heading: float | None = None,
    origin: tuple[float, float] = (0.0, 0.0),
) -> Geometry:
    """Draw ``word``, the word of iteration ``n``, with the step ``spec.step_at(n)``: by the
    vectorised turtle, or by the pen where the spec needs it (:func:`vectorised`).

    ``heading`` and ``origin`` override where the turtle starts (the spec's heading, (0, 0)).
    """
    start_heading = spec.heading.value if heading is None else heading
    if isinstance(word, ModuleWord) or not vectorised(spec):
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
