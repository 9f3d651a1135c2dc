"""A spec as a program a learner can read and run: Python's own ``turtle`` draws it.

:func:`python_turtle` writes a standalone program, standard library only, that rewrites the
axiom ``n`` times and follows the word with a turtle, a stack for ``[`` and ``]``. Its data
(axiom, rules, what each symbol does) comes from the spec; its loops are the textbook's.
Stochastic rules draw their choices from the same seeded hash as lsyspipe (SplitMix64 of
seed, iteration and position), so the program draws lsyspipe's plant. What it cannot say is
refused with the reason: parameters, context, and ABOP's drawing state (width, colours,
polygons), which the pen carries.

>>> from lsyspipe.spec import loads
>>> program = python_turtle(loads("name: k\\naxiom: F\\nrules: {F: F+F--F+F}\\nangle: 60"), 1)
>>> "import turtle" in program and "from lsyspipe" not in program
True
"""

from __future__ import annotations

from ..errors import Advice, ExpansionLimitError, LsysError
from ..limits import Limits
from ..rewriting import budget
from ..spec.actions import actions_for, turn
from ..spec.model import Spec

__all__ = ["MAX_EXPORT_SYMBOLS", "check", "program", "python_turtle"]

#: Python's turtle draws a few thousand segments a second: past this, the program would
#: take minutes, so it is refused.
MAX_EXPORT_SYMBOLS = 2_000_000


def python_turtle(
    spec: Spec, n: int, bounds: tuple[float, float, float, float] | None = None
) -> str:
    """The program drawing iteration ``n`` of ``spec``; ``bounds`` (xmin, ymin, xmax, ymax)
    fit the window to the drawing. Raise :class:`LsysError` saying why where it cannot."""
    check(spec, n)
    return program(spec, n, bounds)


def program(spec: Spec, n: int, bounds: tuple[float, float, float, float] | None = None) -> str:
    """:func:`python_turtle` of a spec :func:`check` has let through."""
    actions = _actions(spec)
    rules = {s: r.successors[0] for s, r in spec.rules.items() if not r.stochastic}
    choices = {
        s: [list(pair) for pair in zip(r.successors, r.weights, strict=True)]
        for s, r in spec.rules.items()
        if r.stochastic
    }
    xmin, ymin, xmax, ymax = bounds or (-1.0, -1.0, 1.0, 1.0)
    margin = max(xmax - xmin, ymax - ymin, 1e-9) * 0.05
    window = tuple(
        float(f"{v:.6g}") for v in (xmin - margin, ymin - margin, xmax + margin, ymax + margin)
    )
    rewriting = (
        _STOCHASTIC.format(choices=repr(choices), seed=spec.seed) if choices else _DETERMINISTIC
    )
    return _PROGRAM.format(
        rewriting=rewriting.rstrip("\n"),
        title=spec.display_title,
        name=spec.name,
        n=n,
        axiom=repr(spec.axiom),
        rules=repr(rules),
        step=repr(spec.step_at(n)),
        heading=repr(spec.heading.value),
        actions=repr(actions),
        leaf=repr(spec.style.leaf_size * 2),
        window=repr(window),
        stroke=repr(spec.style.stroke),
        width=repr(spec.style.stroke_width),
        background=repr(spec.style.background),
        leaf_color=repr(spec.style.leaf_color),
    )


def check(spec: Spec, n: int) -> None:
    """Refuse what the program cannot draw as lsyspipe does, or not in reasonable time."""
    if spec.parametric:
        raise LsysError(f"{spec.name}: modules with parameters are not exported (yet)")
    if spec.productions:
        raise LsysError(f"{spec.name}: rules with context are not exported (yet)")
    actions = actions_for(spec)
    used = {a.kind for s in spec.symbols() for a in actions.get(s, ()) if a.does == "pen"}
    if used:
        raise LsysError(
            f"{spec.name}: {', '.join(sorted(used))} need the pen's drawing state (width, "
            "colours, polygons, the step), which the exported turtle does not carry"
        )
    try:
        budget.check_budget(spec, n, limits=Limits(max_symbols=MAX_EXPORT_SYMBOLS))
    except ExpansionLimitError as error:
        raise LsysError(
            f"{spec.name}: n={n} is too deep for Python's turtle: its word would have "
            f"{error.predicted:,} symbols, over {MAX_EXPORT_SYMBOLS:,} (the turtle draws a "
            "few thousand segments a second)",
            Advice("n"),
        ) from None


def _actions(spec: Spec) -> dict[str, list[tuple[str, float] | tuple[str]]]:
    """Each symbol's actions as the program does them: ``("forward", 1.0)`` drawn,
    ``("move", 1.0)``, ``("left", degrees)``, ``("push",)``, ``("pop",)``, ``("leaf",)``."""
    done: dict[str, list[tuple[str, float] | tuple[str]]] = {}
    for symbol in sorted(set(spec.symbols())):
        steps: list[tuple[str, float] | tuple[str]] = []
        for action in actions_for(spec).get(symbol, ()):
            if action.does == "draw":
                steps.append(("forward", 1.0))
            elif action.does == "move":
                steps.append(("move", 1.0))
            elif action.does == "turn":
                steps.append(("left", turn(action, spec.angle)[0]))
            else:
                steps.append((action.does,))
        if steps:
            done[symbol] = steps
    return done


_PROGRAM = '''"""{title}: iteration {n} of the L-system {name}, drawn with Python's turtle.

Exported by lsyspipe. Run it with `python` (it needs only the standard library); close the
window to end it.
"""

import turtle

# The L-system: the start word, and what each symbol is rewritten to at every iteration.
AXIOM = {axiom}
RULES = {rules}
ITERATIONS = {n}

# How to draw it: the length of a step at this depth, the heading to start facing (degrees
# counterclockwise from east), and what each symbol makes the turtle do.
STEP = {step}
HEADING = {heading}
ACTIONS = {actions}
LEAF_SIZE = {leaf}
WINDOW = {window}  # xmin, ymin, xmax, ymax: the drawing, and a margin
# Its colours and the width of its lines, in pixels.
STROKE = {stroke}
WIDTH = {width}
BACKGROUND = {background}
LEAF_COLOR = {leaf_color}


{rewriting}


def draw(word, pen):
    """Follow the word: step, turn, and save ([) or restore (]) where the turtle is."""
    stack = []
    for symbol in word:
        for action, *value in ACTIONS.get(symbol, ()):
            if action == "forward":
                pen.forward(STEP * value[0])
            elif action == "move":
                pen.penup()
                pen.forward(STEP * value[0])
                pen.pendown()
            elif action == "left":
                pen.left(value[0])
            elif action == "push":
                stack.append((pen.position(), pen.heading()))
            elif action == "pop":
                place, heading = stack.pop()
                pen.penup()
                pen.goto(place)
                pen.setheading(heading)
                pen.pendown()
            elif action == "leaf":
                pen.dot(LEAF_SIZE, LEAF_COLOR)


def fit(screen):
    """Show WINDOW in the middle of the window with one scale in x and y, so that the
    drawing keeps its shape whatever the window's."""
    xmin, ymin, xmax, ymax = WINDOW
    screen.setworldcoordinates(xmin, ymin, xmax, ymax)  # sizes the canvas to the window
    width, height = screen.screensize()
    unit = max((xmax - xmin) / width, (ymax - ymin) / height)  # of the drawing, a pixel
    x, y = (xmin + xmax) / 2, (ymin + ymax) / 2
    half_width, half_height = unit * width / 2, unit * height / 2
    screen.setworldcoordinates(x - half_width, y - half_height, x + half_width, y + half_height)


def main():
    word = AXIOM
    for iteration in range(1, ITERATIONS + 1):
        word = rewrite(word, iteration)
    screen = turtle.Screen()
    screen.bgcolor(BACKGROUND)
    fit(screen)
    turtle.tracer(0, 0)  # draw all at once: far faster than step by step
    pen = turtle.Turtle()
    pen.hideturtle()
    pen.pencolor(STROKE)
    pen.pensize(WIDTH)
    pen.setheading(HEADING)
    draw(word, pen)
    turtle.update()
    turtle.done()


if __name__ == "__main__":
    main()
'''

_DETERMINISTIC = '''def rewrite(word, iteration):
    """Every symbol of the word replaced by its successor, all at once."""
    return "".join(RULES.get(symbol, symbol) for symbol in word)
'''

_STOCHASTIC = '''# Symbols with several successors pick one at random, by weight; SEED fixes
# the picks.
CHOICES = {choices}
SEED = {seed}

MASK = (1 << 64) - 1


def splitmix(x):
    """A 64-bit hash (SplitMix64): the same numbers on every machine."""
    x = (x + 0x9E3779B97F4A7C15) & MASK
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & MASK
    return x ^ (x >> 31)


def pick(symbol, iteration, position):
    """The successor a random symbol takes at this iteration and position."""
    key = splitmix((splitmix(SEED & MASK) ^ iteration) & MASK)
    chance = (splitmix((position + key) & MASK) >> 11) / 2**53
    total = sum(weight for _, weight in CHOICES[symbol])
    running = 0.0
    for successor, weight in CHOICES[symbol][:-1]:
        running += weight
        if chance < running / total:
            return successor
    return CHOICES[symbol][-1][0]


def rewrite(word, iteration):
    """Every symbol of the word replaced by its successor, all at once."""
    return "".join(
        pick(s, iteration, i) if s in CHOICES else RULES.get(s, s) for i, s in enumerate(word)
    )
'''
