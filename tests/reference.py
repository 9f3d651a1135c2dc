"""Plain, obviously correct reference implementations the fast code is tested against."""

from __future__ import annotations

import math
from itertools import pairwise

from lsyspipe.spec.actions import DEFAULT_ACTIONS, turn
from lsyspipe.spec.model import Spec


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
            does = action.does  # what the vocabulary's table says it does
            if does in ("draw", "move"):
                nx = x + step * math.cos(math.radians(heading))
                ny = y + step * math.sin(math.radians(heading))
                if does == "draw":
                    segments.append(((x, y), (nx, ny)))
                x, y = nx, ny
            elif does == "turn":
                heading += turn(action, spec.angle)[0]
            elif does == "push":
                stack.append((x, y, heading))
            elif does == "pop":
                x, y, heading = stack.pop()
            elif does == "leaf":
                leaves.append((x, y))
    return segments, leaves


def neighbours_naive(word: str, ignore: str) -> tuple[list, list]:
    """For each position, its left and right neighbour in the branching structure, by the
    tree's definition rather than by walking the text: the left one is the last symbol on
    the path from the root (a branch's first symbol has the symbol before its ``[``); the
    right one is the next symbol on the same axis, never in a side branch or past the end
    of the branch. ``None`` where there is none; ignored symbols and brackets are nobody's
    neighbour."""
    left, right = [None] * len(word), [None] * len(word)
    last, saved = None, []
    for i, c in enumerate(word):
        if c == "[":
            saved.append(last)
        elif c == "]":
            last = saved.pop()
        else:
            left[i] = last
            if c not in ignore:
                last = i
    following, saved = None, []
    for i in range(len(word) - 1, -1, -1):
        c = word[i]
        if c == "]":  # entering a branch from its end: nothing after it is on its axis
            saved.append(following)
            following = None
        elif c == "[":
            following = saved.pop()
        else:
            right[i] = following
            if c not in ignore:
                following = i
    return left, right


def expand_2l_naive(word: str, rules: dict, plain: dict, ignore: str, n: int) -> str:
    """Rewrite by rules ``{(left, symbol, right): successor}`` with one-symbol contexts,
    falling back on context-free ``plain`` rules, n times."""
    for _ in range(n):
        left, right = neighbours_naive(word, ignore)
        out = []
        for i, c in enumerate(word):
            before = word[left[i]] if left[i] is not None else None
            after = word[right[i]] if right[i] is not None else None
            out.append(rules.get((before, c, after), plain.get(c, c)))
        word = "".join(out)
    return word


def boxes_crossed_naive(segments, eps, offset):
    """The boxes of side ``eps`` (a grid moved by ``offset``; a box holds its lower and left
    sides) that segments of any length pass through: each segment cut where it crosses a
    line of the grid, every piece's box found from its midpoint, and the boxes of its
    ends."""
    boxes = set()
    for (x0, y0), (x1, y1) in segments:
        p = ((x0 + offset[0]) / eps, (y0 + offset[1]) / eps)
        q = ((x1 + offset[0]) / eps, (y1 + offset[1]) / eps)
        cuts = {0.0, 1.0}
        for axis in (0, 1):
            low, high = sorted((p[axis], q[axis]))
            for line in range(math.floor(low) + 1, math.floor(high) + 1):
                cuts.add((line - p[axis]) / (q[axis] - p[axis]))
        cuts = sorted(cuts)
        ends = [(0.0, 0.0), (1.0, 1.0), *list(pairwise(cuts))]
        for a, b in ends:
            t = (a + b) / 2
            point = (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]))
            boxes.add((math.floor(point[0]), math.floor(point[1])))
    return len(boxes)
