"""Plain, obviously correct reference implementations the fast code is tested against."""

from __future__ import annotations

import math

from lsyspipe.spec import Spec
from lsyspipe.turtle import DEFAULT_ACTIONS


def expand_naive(word: str, rules: dict[str, str], n: int) -> str:
    for _ in range(n):
        word = "".join(rules.get(c, c) for c in word)
    return word


MASK = (1 << 64) - 1


def splitmix64(x: int) -> int:
    """SplitMix64's output function (Steele, Lea, Flood 2014), in Python integers."""
    z = (x + 0x9E3779B97F4A7C15) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def expand_stochastic_naive(word, rules, n, seed):
    """The documented choice rule, one symbol at a time: at iteration k (from 1) the symbol at
    position i takes choice j, the first whose cumulative weight share exceeds
    u = (splitmix64(i + splitmix64(splitmix64(seed) ^ k)) >> 11) / 2^53."""
    for k in range(1, n + 1):
        key = splitmix64(splitmix64(seed) ^ k)
        out = []
        for i, c in enumerate(word):
            if c not in rules:
                out.append(c)
                continue
            successors, weights = rules[c]
            u = (splitmix64((i + key) & MASK) >> 11) / 2**53
            total, running, choice = sum(weights), 0.0, len(successors) - 1
            for j, w in enumerate(weights[:-1]):
                running += w
                if u < running / total:
                    choice = j
                    break
            out.append(successors[choice])
        word = "".join(out)
    return word


def turtle_naive(spec: Spec, word: str, step: float) -> tuple[list, list]:
    """A symbol-by-symbol turtle with an explicit stack: segments and leaves as lists."""
    actions = {**DEFAULT_ACTIONS, **spec.actions}
    x, y, heading = 0.0, 0.0, spec.heading.value
    stack, segments, leaves = [], [], []
    for symbol in word:
        for action in actions.get(symbol, ()):
            kind = action.kind
            if kind in ("draw", "move"):
                nx = x + step * math.cos(math.radians(heading))
                ny = y + step * math.sin(math.radians(heading))
                if kind == "draw":
                    segments.append(((x, y), (nx, ny)))
                x, y = nx, ny
            elif kind == "left":
                heading += spec.angle.value
            elif kind == "right":
                heading -= spec.angle.value
            elif kind == "reverse":
                heading += 180
            elif kind == "turn":
                heading += action.degrees.value
            elif kind == "push":
                stack.append((x, y, heading))
            elif kind == "pop":
                x, y, heading = stack.pop()
            elif kind == "leaf":
                leaves.append((x, y))
    return segments, leaves
