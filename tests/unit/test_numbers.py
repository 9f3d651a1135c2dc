from fractions import Fraction

import pytest

from lsyspipe.errors import ExpressionError
from lsyspipe.spec.numbers import parse_expression, parse_number


@pytest.mark.parametrize(
    ("text", "exact"),
    [
        ("1/3", Fraction(1, 3)),
        ("4/3", Fraction(4, 3)),
        ("0.1", Fraction(1, 10)),
        ("2^3^2", Fraction(512)),
        ("-2^2", Fraction(-4)),
        ("(1 + 2) * 3", Fraction(9)),
        ("sqrt(9/4)", Fraction(3, 2)),
        ("360/7", Fraction(360, 7)),
    ],
)
def test_rational_expressions_are_exact(text, exact):
    assert parse_number(text).exact == exact


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("1/sqrt(2)", 0.7071067811865476),
        ("log(4)/log(3)", 1.2618595071429148),
        ("ln(exp(2))", 2.0),
        ("cos(pi/3)", 0.5),
        ("2 ^ 0.5", 2**0.5),
    ],
)
def test_irrational_expressions_are_floats(text, value):
    number = parse_number(text)
    assert number.exact is None
    assert number.value == pytest.approx(value, rel=1e-15)


def test_yaml_numbers_keep_their_decimal_value():
    assert parse_number(25.7).exact == Fraction(257, 10)
    assert parse_number(3).exact == Fraction(3)


def test_expression_in_n_is_exact_for_large_n():
    segments = parse_expression("4^n - 1", variables=("n",))
    assert segments.evaluate(n=40) == 4**40 - 1


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("__import__('os').system('true')", "unknown function"),
        ("x + 1", "unknown name 'x'"),
        ("(1).real", "is not allowed"),
        ("[1, 2]", "is not allowed"),
        ("1 if 1 else 2", "is not allowed"),
        ("lambda: 1", "is not allowed"),
        ("2 +", "is not a valid expression"),
        ("1/0", "division by zero"),
        ("9^9^9", "too large"),
        ("sqrt(1, 2)", "exactly one argument"),
        ("sqrt(-1)", "cannot be evaluated"),
        ("(-8)^(1/3)", "no real value"),
        ("1" * 600, "longer than"),
    ],
)
def test_malformed_or_unsafe_expressions_are_refused(text, message):
    with pytest.raises(ExpressionError, match=message):
        parse_number(text)


def test_booleans_are_not_numbers():
    with pytest.raises(ExpressionError):
        parse_number(True)
