"""Hypothesis strategies: random valid L-systems with balanced brackets."""

from __future__ import annotations

from hypothesis import strategies as st

from lsyspipe.numbers import parse_number
from lsyspipe.spec import Rule, Spec

# Symbols that draw, move, turn or do nothing by default; brackets are added by `words`.
SYMBOLS = "FGfgXY+-|"
REWRITABLE = "FGfgXY"


@st.composite
def words(draw: st.DrawFn, max_size: int = 8, depth: int = 2) -> str:
    """A word over SYMBOLS in which every [ is closed by a later ]."""
    parts = draw(st.lists(st.sampled_from(SYMBOLS), max_size=max_size))
    if depth > 0 and draw(st.booleans()):
        inner = draw(words(max_size=max(1, max_size // 2), depth=depth - 1))
        at = draw(st.integers(0, len(parts)))
        parts.insert(at, f"[{inner}]")
    return "".join(parts)


@st.composite
def rule_sets(draw: st.DrawFn) -> dict[str, str]:
    keys = draw(st.lists(st.sampled_from(REWRITABLE), unique=True, max_size=4))
    return {k: draw(words(max_size=6)) for k in keys}


@st.composite
def specs(draw: st.DrawFn, stochastic: bool = False) -> Spec:
    """A valid deterministic (or stochastic) spec with small rules."""
    rules = draw(rule_sets())
    built = {}
    for symbol, successor in rules.items():
        if stochastic and draw(st.booleans()):
            others = draw(st.lists(words(max_size=5), min_size=1, max_size=2))
            weights = draw(
                st.lists(st.floats(0.1, 5), min_size=len(others) + 1, max_size=len(others) + 1)
            )
            built[symbol] = Rule(symbol, (successor, *others), tuple(weights))
        else:
            built[symbol] = Rule(symbol, (successor,), (1.0,))
    axiom = draw(words(max_size=5).filter(bool))
    angle = draw(st.sampled_from(["90", "60", "45", "25.7", "360/7", "85"]))
    scale = draw(st.sampled_from(["1", "1/2", "1/3", "1/sqrt(2)"]))
    return Spec(
        name="generated",
        axiom=axiom,
        rules=built,
        angle=parse_number(angle),
        scale=parse_number(scale),
        heading=parse_number(draw(st.sampled_from([0, 90, 30]))),
        seed=draw(st.integers(0, 2**64 - 1)),
    )
