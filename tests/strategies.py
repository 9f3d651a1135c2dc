"""Hypothesis strategies: random valid L-systems with balanced brackets."""

from __future__ import annotations

from hypothesis import strategies as st

from lsyspipe.spec.model import Rule, Spec
from lsyspipe.spec.numbers import parse_number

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


def spec_yaml(spec: Spec) -> str:
    """The YAML text of a spec that :func:`specs` made: what a user would write for it."""
    import yaml

    rules: dict[str, object] = {}
    for symbol, rule in spec.rules.items():
        if rule.stochastic:
            rules[symbol] = [
                {"successor": s, "weight": w}
                for s, w in zip(rule.successors, rule.weights, strict=True)
            ]
        else:
            rules[symbol] = rule.successors[0]
    data = {
        "name": spec.name,
        "axiom": spec.axiom,
        "rules": rules,
        "angle": spec.angle.text,
        "scale": spec.scale.text,
        "heading": spec.heading.text,
        "seed": spec.seed,
    }
    return yaml.safe_dump(data, sort_keys=False)


_SCALARS = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(),
    st.floats(),
    st.text(max_size=20),
    st.sampled_from(["F", "F+F", "F[+F]F", "1/3", "#abc", "draw", "koch"]),
)
_VALUES = st.recursive(
    _SCALARS,
    lambda inner: (
        st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=6), inner, max_size=3)
    ),
    max_leaves=10,
)


@st.composite
def documents(draw: st.DrawFn) -> str:
    """YAML text of any mapping over the spec format's fields (and others), with any values
    of any type in them: what the loader must turn into a Spec or located problems."""
    import yaml

    from lsyspipe.spec import schema

    fields = st.sampled_from(sorted(schema()["properties"])) | st.text(max_size=8)
    data = draw(st.dictionaries(fields, _VALUES, max_size=10))
    if draw(st.booleans()):  # often a spec that is nearly right
        data = {"name": "doc", "axiom": "F", "rules": {"F": "F+F"}, **data}
    return yaml.safe_dump(data, allow_unicode=draw(st.booleans()))


@st.composite
def stroke_sets(draw: st.DrawFn, spacing: float = 0.01) -> list[list[complex]]:
    """Strokes (2 to 4 points each) on a small grid of ``spacing``, so that many ends
    coincide or lie within a merging tolerance of a few spacings (ties included)."""
    side = draw(st.integers(1, 6))
    point = st.builds(complex, st.integers(0, side), st.integers(0, side))
    strokes = st.lists(point, min_size=2, max_size=4).map(lambda s: [p * spacing for p in s])
    return draw(st.lists(strokes, min_size=2, max_size=120))
