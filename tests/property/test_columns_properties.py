"""Parametric rewriting in bulk (lsyspipe/rewriting/columns.py) against the loop: the same
word, argument for argument and bit for bit, wherever the bulk takes an iteration; and where
it does not (an expression that would raise), the loop says where."""

import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from lsyspipe.errors import ExpressionError
from lsyspipe.rewriting import columns, rewrite
from lsyspipe.spec import loads

CONSTANTS = ["0.5", "2", "3.25", "0.1", "7"]


def expressions(names: list[str]) -> st.SearchStrategy[str]:
    """Arithmetic over ``names``: + - * /, unary minus, sqrt and constants."""
    leaves = st.sampled_from(names + CONSTANTS)
    return st.recursive(
        leaves,
        lambda inner: st.one_of(
            st.tuples(inner, st.sampled_from("+-*/"), inner).map(
                lambda t: f"({t[0]} {t[1]} {t[2]})"
            ),
            inner.map(lambda e: f"-{e}"),
            inner.map(lambda e: f"sqrt({e} * {e})"),
        ),
        max_leaves=4,
    )


def conditions(names: list[str]) -> st.SearchStrategy[str]:
    comparison = st.tuples(
        expressions(names), st.sampled_from(["<", "<=", ">", ">=", "==", "!="]), expressions(names)
    ).map(" ".join)
    return st.recursive(
        comparison,
        lambda inner: st.tuples(inner, st.sampled_from(["&&", "||"]), inner).map(
            lambda t: f"({t[0]} {t[1]} {t[2]})"
        ),
        max_leaves=3,
    )


PARAMETERS = {"A": ["x"], "B": ["x", "y"]}


@st.composite
def successors(draw: st.DrawFn, names: list[str]) -> str:
    """Modules of A, B, F, turns and a branch, their arguments expressions over ``names``."""
    parts = []
    for _ in range(draw(st.integers(1, 4))):
        symbol = draw(st.sampled_from("ABF+["))
        if symbol == "[":
            parts.append("[ + F(1) ]")
        elif symbol == "+":
            parts.append("+")
        else:
            arity = len(PARAMETERS.get(symbol, ["x"]))
            args = ", ".join(draw(expressions(names)) for _ in range(arity))
            parts.append(f"{symbol}({args})")
    return " ".join(parts)


@st.composite
def parametric_specs(draw: st.DrawFn) -> str:
    """A spec of A(x) and B(x, y) rules, some with conditions, one maybe stochastic."""
    rules: dict[str, object] = {}
    for symbol, names in PARAMETERS.items():
        head = f"{symbol}({', '.join(names)})"
        for _ in range(draw(st.integers(0, 2))):
            rules[f"{head} : {draw(conditions(names))}"] = draw(successors(names))
        if draw(st.booleans()):
            rules[head] = [
                {"successor": draw(successors(names)), "weight": 1},
                {"successor": draw(successors(names)), "weight": 2},
            ]
        else:
            rules[head] = draw(successors(names))
    lines = ["name: c", 'axiom: "A(1) B(2, 0.5) F(1) A(-3)"', "seed: 11", "rules:"]
    lines += [f"  {json.dumps(key)}: {json.dumps(value)}" for key, value in rules.items()]
    return "\n".join(lines) + "\n"


@given(parametric_specs(), st.integers(1, 4))
def test_a_parametric_iteration_in_bulk_is_the_loops_word_bit_for_bit(text, n):
    spec = loads(text)
    word = spec.axiom_word
    for k in range(1, n + 1):
        if len(word) > 3000:
            break
        try:
            loop = rewrite._rewrite_loop(spec, word, k)
        except ExpressionError:  # the loop says where; the bulk must not take the iteration
            assert columns.rewritten(spec, word, k) is None
            return
        bulk = columns.rewritten(spec, word, k)
        if bulk is not None:
            assert bulk == loop
            assert all(type(value) is float for module in bulk.args for value in module)
            firsts = [module[0] if module else math.nan for module in bulk.args]
            assert np.array_equal(bulk.firsts, firsts, equal_nan=True)  # what the pen draws
        word = loop


def test_a_division_by_zero_is_the_loops_to_locate():
    spec = loads('name: d\naxiom: "A(1) A(0)"\nrules:\n  "A(x)": "A(1 / x)"\n')
    assert columns.rewritten(spec, spec.axiom_word, 1) is None
    with pytest.raises(ExpressionError, match=r"module 2 of the word at n=0"):
        rewrite._rewrite_loop(spec, spec.axiom_word, 1)


@pytest.mark.parametrize("argument", ["x ^ 2", "exp(x)", "sin(x)"])
def test_a_power_or_a_function_other_than_sqrt_is_left_to_the_loop(argument):
    """numpy's powers and functions are not the math module's to the last bit."""
    spec = loads(f'name: d\naxiom: "A(1)"\nrules:\n  "A(x)": "A({argument})"\n')
    assert columns.rewritten(spec, spec.axiom_word, 1) is None


def test_a_symbol_whose_modules_differ_in_arguments_is_left_to_the_loop():
    spec = loads('name: d\naxiom: "A(1) A(1, 2)"\nrules:\n  "A(x)": "A(x + 1)"\n')
    assert columns.rewritten(spec, spec.axiom_word, 1) is None
    assert rewrite._rewrite_loop(spec, spec.axiom_word, 1).text() == "A(2)A(1,2)"
