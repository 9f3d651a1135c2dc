"""Context-sensitive and parametric rewriting against plain rewriting and an independent
reference (tests/reference.py finds neighbours from the branching structure, not by
walking the text)."""

import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from lsyspipe.drawing import drawer
from lsyspipe.rewriting import contexts
from lsyspipe.rewriting.rewrite import expand
from lsyspipe.spec import loads

from ..reference import expand_2l_naive
from ..strategies import rule_sets, words

SIGNALS = "01"


def yaml_spec(axiom, rules, extra=""):
    """A spec's YAML with JSON-quoted strings (JSON is YAML)."""
    lines = [f"name: g\naxiom: {json.dumps(axiom)}\nrules:"]
    lines += [f"  {json.dumps(k)}: {json.dumps(v)}" for k, v in rules.items()]
    if not rules:
        lines[-1] += " {}"
    return "\n".join(lines) + "\n" + extra


@st.composite
def signal_words(draw, max_size=8, depth=2):
    """Words of 0, 1, F, + and - with balanced branches."""
    parts = draw(st.lists(st.sampled_from("01F+-"), min_size=1, max_size=max_size))
    if depth and draw(st.booleans()):
        inner = draw(signal_words(max_size=max(1, max_size // 2), depth=depth - 1))
        parts.insert(draw(st.integers(0, len(parts))), f"[{inner}]")
    return "".join(parts)


@st.composite
def two_l_systems(draw):
    """Rules with a one-symbol context on each side, like ABOP Fig. 1.31's."""
    triples = [(a, b, c) for a in SIGNALS for b in SIGNALS for c in SIGNALS]
    chosen = draw(st.lists(st.sampled_from(triples), unique=True, max_size=8))
    successors = st.sampled_from(["0", "1", "1F1", "1[+F1F1]", "1[-F1F1]", "0F", ""])
    return {t: draw(successors) for t in chosen}


@pytest.mark.parametrize("bulk_from", [contexts.FROM, 0])  # long words in bulk, or all
@given(signal_words(), two_l_systems(), st.booleans(), st.integers(0, 5))
def test_two_l_rewriting_equals_the_reference(bulk_from, axiom, rules, ignore_turns, n):
    ignore = "+-F" if ignore_turns else ""
    written = {f"{a}<{b}>{c}": s for (a, b, c), s in rules.items()}
    written.update({"+": "-", "-": "+"})
    spec = loads(yaml_spec(axiom, written, f"ignore: {json.dumps(ignore)}\n" if ignore else ""))
    expected = expand_2l_naive(axiom, rules, {"+": "-", "-": "+"}, ignore, n)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(contexts, "FROM", bulk_from)
        assert expand(spec, n).decode() == expected


@given(words(max_size=6).filter(bool), rule_sets(), st.integers(0, 4))
def test_context_free_rules_written_with_empty_context_give_the_same_word(axiom, rules, n):
    plain = loads(yaml_spec(axiom, rules))
    as_context = loads(yaml_spec(axiom, {f"*<{s}>*": w for s, w in rules.items()}))
    assert as_context.general == bool(rules) and not plain.general
    assert expand(as_context, n) == expand(plain, n)


def with_parameters(word):
    """Every letter of ``word`` given the constant parameter 1 (turns and brackets not)."""
    return " ".join(f"{c}(1)" if c.isalpha() else c for c in word)


@given(words(max_size=6), rule_sets(), st.integers(0, 4))
def test_parametric_system_with_constant_parameters_equals_its_plain_counterpart(axiom, rules, n):
    plain = loads(yaml_spec(axiom + "P", rules, "angle: 60\n"))
    parametric = loads(
        yaml_spec(
            with_parameters(axiom) + " P(0)",  # P(0): parametric even without rules
            {f"{s}(x)": with_parameters(w) for s, w in rules.items()},
            "angle: 60\n",
        )
    )
    word = expand(parametric, n)
    assert word.symbols == expand(plain, n).decode()
    expected = [(0.0,) if s == "P" else (1.0,) if s.isalpha() else () for s in word.symbols]
    assert list(word.args) == expected
    drawn = drawer.interpret(parametric, word, n)
    reference = drawer.interpret(plain, expand(plain, n), n)
    assert drawn.segment_count == reference.segment_count
    np.testing.assert_allclose(drawn.segments, reference.segments, atol=1e-9)


@given(words(max_size=6).filter(bool), rule_sets(), st.integers(0, 2**64 - 1), st.integers(0, 4))
def test_stochastic_choices_are_the_same_with_context_rules(axiom, rules, seed, n):
    stochastic = {
        s: [{"successor": w, "weight": 1}, {"successor": s + s}] for s, w in rules.items()
    }
    extra = f"seed: {seed}\n"
    plain = loads(yaml_spec(axiom, stochastic, extra))
    as_context = loads(yaml_spec(axiom, {f"*<{s}>*": c for s, c in stochastic.items()}, extra))
    assert expand(as_context, n) == expand(plain, n)
