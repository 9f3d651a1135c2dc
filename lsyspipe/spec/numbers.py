"""Safe numeric expressions: ``"1/3"``, ``"1/sqrt(2)"``, ``"log(4)/log(3)"``, ``"4^n"``.

An expression is parsed with :mod:`ast` and checked against a whitelist of node types, names
and functions; nothing is ever passed to ``eval``. Arithmetic on integers and decimals stays
exact (:class:`~fractions.Fraction`), so ``"4/3"`` is four thirds and ``"4^n"`` at ``n = 30`` is
an exact integer; a function call (``sqrt(2)``, ``cos(...)``) gives a float, except the square
root of a perfect square, which stays exact.

>>> parse_number("1/3").exact
Fraction(1, 3)
>>> parse_expression("4^n", variables=("n",)).evaluate(n=3)
Fraction(64, 1)
>>> round(parse_number("log(4)/log(3)").value, 6)
1.26186

Parametric L-systems need conditions and fast arithmetic over module parameters:
``parse_expression(text, variables, conditions=True)`` also admits comparisons and ``and``,
``or``, ``not`` (``&&`` and ``||`` as ABOP writes them), and :meth:`Expression.compile` turns
a checked expression into a float function of its variables, built once from the same tree.

>>> parse_expression("l < 8 && w > 1", ("l", "w"), conditions=True).compile()(2.0, 3.0)
True
"""

from __future__ import annotations

import ast
import contextlib
import functools
import math
import operator
import re
from collections.abc import Callable, Iterator, Mapping
from contextvars import ContextVar
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from ..errors import ExpressionError
from ..files import excerpt

__all__ = [
    "CONSTANTS",
    "FUNCTIONS",
    "Columns",
    "Compiled",
    "Expression",
    "Number",
    "Value",
    "named_numbers",
    "parse_expression",
    "parse_number",
]

Value = Fraction | float
#: A compiled expression: its variables' values, in order, to a float (a bool for a condition).
Compiled = Callable[..., float]
#: An expression over arrays: the variables' values, each an array (or a number), in,
#: an array (or a number) out (:meth:`Expression.over_columns`).
Columns = Callable[[Any], Any]

#: The most binary digits of an exact value's numerator or denominator (about 1,200 decimal
#: digits, well under Python's 4,300-digit limit for printing one). A power is refused before
#: it is computed when its result would be larger, so that neither ``"9^9^9"`` nor
#: ``"(10^999)^999"`` can make a number with millions of digits, one step at a time.
MAX_EXACT_BITS = 4_000
MAX_TEXT = 500
_TOO_LARGE = (
    f"too large to compute exactly: more than {MAX_EXACT_BITS:,} binary digits "
    f"(about {MAX_EXACT_BITS * 3 // 10:,} decimal digits)"
)
#: How deeply an expression may nest (``-(-(-1))`` is three); evaluation recurses.
MAX_DEPTH = 64


def _sqrt(x: Value) -> Value:
    if isinstance(x, Fraction) and x >= 0:
        num, den = math.isqrt(x.numerator), math.isqrt(x.denominator)
        if num * num == x.numerator and den * den == x.denominator:
            return Fraction(num, den)
    return math.sqrt(x)


FUNCTIONS: Mapping[str, Callable[[Value], Value]] = {
    "sqrt": _sqrt,
    "log": math.log,
    "ln": math.log,
    "exp": math.exp,
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "asin": math.asin,
    "acos": math.acos,
    "atan": math.atan,
}
CONSTANTS: Mapping[str, float] = {"pi": math.pi}

_BINARY: Mapping[type[ast.operator], Callable[[Value, Value], Value]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
}
_COMPARE: Mapping[type[ast.cmpop], Callable[[float, float], bool]] = {
    ast.Lt: operator.lt,
    ast.LtE: operator.le,
    ast.Gt: operator.gt,
    ast.GtE: operator.ge,
    ast.Eq: operator.eq,
    ast.NotEq: operator.ne,
}


@dataclass(frozen=True)
class Expression:
    """A checked expression over the names in ``variables``; call :meth:`evaluate`."""

    text: str
    variables: tuple[str, ...]
    tree: ast.expr = field(repr=False, compare=False)
    source: str = field(repr=False, compare=False)

    def compile(self) -> Compiled:
        """A function of the variables' values (positionally, in the order of
        ``variables``) computing in floats; raises :class:`ExpressionError` on a division by
        zero or a value out of a function's domain."""
        slots = {name: i for i, name in enumerate(self.variables)}
        function = _compile(self.tree, slots)
        text = self.text

        def evaluate(*values: float) -> float:
            try:
                result: float = function(values)
                if result - result != 0:  # inf or nan (a bool or a finite float gives 0)
                    raise ExpressionError(f"{text!r} gives {result}, not a finite number")
                return result
            except ZeroDivisionError:
                raise ExpressionError(f"division by zero in {text!r}") from None
            except (OverflowError, ValueError) as error:
                raise ExpressionError(f"{text!r} cannot be evaluated: {error}") from None

        return evaluate

    def over_columns(self) -> Columns | None:
        """The expression over arrays of the variables' values, all at once (numpy),
        operation for operation as the compiled one computes each, so bit for bit; None
        where it takes a power or a function other than ``sqrt`` (numpy's are not the
        ``math`` module's to the last bit). Run it under ``np.errstate(all="raise")``: what
        would raise in floats raises ``FloatingPointError`` (or, between constants, the
        float's own error)."""
        import numpy as np  # only where words are rewritten in bulk

        slots = {name: i for i, name in enumerate(self.variables)}
        return _columns(self.tree, slots, np)

    def evaluate(self, **values: int | Value) -> Value:
        """The value for the given variables: a Fraction where exact, a float otherwise."""
        missing = set(self.variables) - set(values)
        if missing:
            raise ExpressionError(f"no value for {', '.join(sorted(missing))} in {self.text!r}")
        exact = {k: Fraction(v) if isinstance(v, int) else v for k, v in values.items()}
        try:
            return _evaluate(self.tree, self.source, exact)
        except ZeroDivisionError:
            raise ExpressionError(f"division by zero in {self.text!r}") from None
        except (OverflowError, ValueError) as error:
            raise ExpressionError(f"{self.text!r} cannot be evaluated: {error}") from None
        except ExpressionError as error:
            raise ExpressionError(f"{self.text!r}: {error}") from None


@dataclass(frozen=True)
class Number:
    """A constant as written in a spec, with its float value and its exact value if rational."""

    text: str
    value: float
    exact: Fraction | None

    def __float__(self) -> float:
        return self.value


#: The spec's own named numbers (its ``constants``) while its expressions are parsed.
_NAMED: ContextVar[Mapping[str, Number] | None] = ContextVar("named", default=None)


@contextlib.contextmanager
def named_numbers(named: Mapping[str, Number]) -> Iterator[None]:
    """Within this block every expression parsed may use the names of ``named`` (a spec's
    ``constants``), each standing for its value: exactly, where it is rational."""
    token = _NAMED.set(named)
    try:
        yield
    finally:
        _NAMED.reset(token)


def _with_values(
    tree: ast.expr, named: Mapping[str, Number], variables: tuple[str, ...]
) -> ast.expr:
    """``tree`` with each name of ``named`` (that no variable hides) put as its value."""

    class Put(ast.NodeTransformer):
        def visit_Name(self, node: ast.Name) -> ast.expr:
            number = named.get(node.id)
            if number is None or node.id in variables:
                return node
            exact = number.exact
            if exact is None:
                return ast.Constant(number.value)
            if exact.denominator == 1:
                return ast.Constant(int(exact))
            return ast.BinOp(
                ast.Constant(exact.numerator), ast.Div(), ast.Constant(exact.denominator)
            )

    return Put().visit(tree)  # type: ignore[no-any-return]


def parse_expression(
    text: str, variables: tuple[str, ...] = (), conditions: bool = False
) -> Expression:
    """Parse and check ``text``; raise :class:`ExpressionError` saying what is not allowed.
    With ``conditions``, comparisons and ``and``/``or``/``not`` are allowed too; the names
    of :func:`named_numbers` in force stand for their values."""
    if len(text) > MAX_TEXT:
        raise ExpressionError(f"expression longer than {MAX_TEXT} characters")
    # "^" is written for powers, as mathematicians do; "**" gives it the right precedence
    # and associativity (2^3^2 == 2^9).
    source = text.strip().replace("^", "**")
    if conditions:
        source = source.replace("&&", " and ").replace("||", " or ")
    try:
        tree = ast.parse(source, mode="eval").body
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        raise ExpressionError(f"{_shown(text)} is not a valid expression") from None
    if _depth(tree) > MAX_DEPTH:
        raise ExpressionError(f"{_shown(text)} is nested more than {MAX_DEPTH} levels deep")
    named = _NAMED.get() or {}
    _check(tree, source, text, (*variables, *named), conditions)
    if named:
        tree = _with_values(tree, named, variables)
    return Expression(text=text, variables=variables, tree=tree, source=source)


def parse_number(raw: int | float | str) -> Number:
    """A :class:`Number` from a YAML value: an int, a float or a constant expression."""
    if isinstance(raw, bool):
        raise ExpressionError(f"{raw!r} is not a number")
    if isinstance(raw, int):
        exact = _bounded(Fraction(raw))
        return Number(str(raw), _finite(exact, str(raw)), exact)
    if isinstance(raw, float):
        if not math.isfinite(raw):
            raise ExpressionError(f"{raw!r} is not a finite number")
        return Number(repr(raw), raw, Fraction(repr(raw)))
    value = parse_expression(raw).evaluate()
    if isinstance(value, Fraction):
        return Number(raw, _finite(value, raw), value)
    if not math.isfinite(value):
        raise ExpressionError(f"{raw!r} is not a finite number")
    return Number(raw, value, None)


def _finite(value: Fraction, text: str) -> float:
    """The float nearest ``value``; a value beyond the floats' range is refused."""
    try:
        return float(value)
    except OverflowError:
        raise ExpressionError(f"{_shown(text)} is too large to be a number here") from None


def _shown(text: str) -> str:
    return repr(text) if len(text) <= 40 else f"{text[:20]!r}... ({len(text):,} characters)"


def _bounded(value: Fraction) -> Fraction:
    """``value`` if its numerator and denominator fit :data:`MAX_EXACT_BITS`."""
    if max(value.numerator.bit_length(), value.denominator.bit_length()) > MAX_EXACT_BITS:
        raise ExpressionError(_TOO_LARGE)
    return value


def _depth(tree: ast.AST) -> int:
    """How deeply ``tree`` nests, without recursion."""
    deepest, stack = 0, [(tree, 1)]
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        stack += [(child, depth + 1) for child in ast.iter_child_nodes(node)]
    return deepest


def _check(
    node: ast.expr, source: str, text: str, variables: tuple[str, ...], conditions: bool = False
) -> None:
    """Refuse every node outside the whitelist, naming it; ``text`` is what the user wrote."""

    def check(child: ast.expr) -> None:
        _check(child, source, text, variables, conditions)

    match node:
        case ast.Constant(value=value) if type(value) in (int, float):
            return
        case ast.Name(id=name) if name in CONSTANTS or name in variables:
            return
        case ast.Name(id=name):
            allowed = sorted({*CONSTANTS, *variables})
            raise ExpressionError(
                f"unknown name {name!r} in {text!r} (names allowed: {', '.join(allowed)})"
            )
        case ast.UnaryOp(op=ast.UAdd() | ast.USub(), operand=operand):
            check(operand)
        case ast.BinOp(
            op=ast.Add() | ast.Sub() | ast.Mult() | ast.Div() | ast.Pow(), left=left, right=right
        ):
            check(left)
            check(right)
        case ast.Call(func=ast.Name(id=name), args=[arg], keywords=[]) if name in FUNCTIONS:
            check(arg)
        case ast.Call(func=ast.Name(id=name)) if name in FUNCTIONS:
            raise ExpressionError(f"{name}() takes exactly one argument, in {text!r}")
        case ast.Compare(left=left, ops=ops, comparators=rest) if conditions and all(
            type(op) in _COMPARE for op in ops
        ):
            for child in (left, *rest):
                check(child)
        case ast.BoolOp(values=values) if conditions:
            for child in values:
                check(child)
        case ast.UnaryOp(op=ast.Not(), operand=operand) if conditions:
            check(operand)
        case ast.Call():
            raise ExpressionError(
                f"unknown function in {text!r} (functions allowed: {', '.join(sorted(FUNCTIONS))})"
            )
        case _:
            segment = ast.get_source_segment(source, node) or type(node).__name__
            raise ExpressionError(f"{segment!r} is not allowed in an expression ({text!r})")


def _evaluate(node: ast.expr, text: str, values: Mapping[str, Value]) -> Value:
    result = _evaluate_node(node, text, values)
    return _bounded(result) if isinstance(result, Fraction) else result


def _evaluate_node(node: ast.expr, text: str, values: Mapping[str, Value]) -> Value:
    match node:
        case ast.Constant(value=int() as value):
            return Fraction(value)
        case ast.Constant(value=float() as value):
            return _decimal(node, text, value)
        case ast.Name(id=name):
            return values[name] if name in values else CONSTANTS[name]
        case ast.UnaryOp(op=ast.USub(), operand=operand):
            return -_evaluate(operand, text, values)
        case ast.UnaryOp(operand=operand):
            return _evaluate(operand, text, values)
        case ast.BinOp(op=ast.Pow(), left=left, right=right):
            return _power(_evaluate(left, text, values), _evaluate(right, text, values), text)
        case ast.BinOp(op=op, left=left, right=right):
            return _BINARY[type(op)](_evaluate(left, text, values), _evaluate(right, text, values))
        case ast.Call(func=ast.Name(id=name), args=[arg]):
            return FUNCTIONS[name](_evaluate(arg, text, values))
    raise ExpressionError(f"cannot evaluate {text!r}")  # unreachable after _check


def _decimal(node: ast.expr, text: str, value: float) -> Value:
    """A decimal literal as written (``0.1``, not its binary approximation), exactly where
    its exponent keeps it within :data:`MAX_EXACT_BITS` (``1e999999999`` would take minutes)."""
    segment = ast.get_source_segment(text, node) or repr(value)
    exponent = re.search(r"[eE]([-+]?\d+)", segment)
    if exponent and abs(int(exponent.group(1))) > MAX_EXACT_BITS * 3 // 10:
        raise ExpressionError(f"{segment} is too large or too small to be a number")
    return Fraction(segment)


def _power(base: Value, exponent: Value, text: str) -> Value:
    if isinstance(base, Fraction) and isinstance(exponent, Fraction) and exponent.denominator == 1:
        if base == 0 and exponent < 0:
            raise ZeroDivisionError
        bits = max(base.numerator.bit_length(), base.denominator.bit_length())
        if abs(base) != 1 and (bits - 1) * abs(exponent) > MAX_EXACT_BITS:
            raise ExpressionError(_TOO_LARGE)
        result: Value = base ** int(exponent)
        return result
    if base < 0:
        raise ExpressionError("a negative number to a fractional power has no real value")
    return math.pow(float(base), float(exponent))


def _leaf(node: ast.expr, slots: Mapping[str, int]) -> Callable[[Any], Any] | None:
    """A closure giving a number or a variable's value (from the values, numbers or arrays,
    in the order of ``slots``); None for any other node."""
    match node:
        case ast.Constant(value=int() | float() as value):
            try:
                constant = float(value)
            except OverflowError:  # an integer of over 308 digits
                raise ExpressionError(
                    f"{excerpt(str(value), 20)} is too large for a number that is drawn (at "
                    "most about 1.8e308)"
                ) from None
            return lambda values: constant
        case ast.Name(id=name) if name in slots:
            slot = slots[name]
            return lambda values: values[slot]
        case ast.Name(id=name):
            constant = CONSTANTS[name]
            return lambda values: constant
    return None


def _compile(node: ast.expr, slots: Mapping[str, int]) -> Callable[[tuple[float, ...]], Any]:
    """A closure evaluating a checked tree in floats, from the variables' values."""
    leaf = _leaf(node, slots)
    if leaf is not None:
        return leaf
    match node:
        case ast.UnaryOp(op=ast.USub(), operand=operand):
            inner = _compile(operand, slots)
            return lambda values: -inner(values)
        case ast.UnaryOp(op=ast.Not(), operand=operand):
            inner = _compile(operand, slots)
            return lambda values: not inner(values)
        case ast.UnaryOp(operand=operand):
            return _compile(operand, slots)
        case ast.BinOp(op=ast.Pow(), left=left, right=right):
            base, exponent = _compile(left, slots), _compile(right, slots)
            return lambda values: _float_power(base(values), exponent(values))
        case ast.BinOp(op=op, left=left, right=right):
            apply, a, b = _BINARY[type(op)], _compile(left, slots), _compile(right, slots)
            return lambda values: apply(a(values), b(values))
        case ast.Call(func=ast.Name(id=name), args=[arg]):
            function, inner = FUNCTIONS[name], _compile(arg, slots)
            return lambda values: float(function(inner(values)))
        case ast.Compare(left=left, ops=ops, comparators=rest):
            terms = [_compile(child, slots) for child in (left, *rest)]
            tests = [_COMPARE[type(op)] for op in ops]

            def compare(values: tuple[float, ...]) -> bool:
                held = [term(values) for term in terms]
                return all(t(a, b) for t, a, b in zip(tests, held, held[1:], strict=False))

            return compare
        case ast.BoolOp(op=ast.And(), values=children):
            parts = [_compile(child, slots) for child in children]
            return lambda values: all(part(values) for part in parts)
        case ast.BoolOp(values=children):
            parts = [_compile(child, slots) for child in children]
            return lambda values: any(part(values) for part in parts)
    raise ExpressionError(f"cannot compile {ast.dump(node)}")  # unreachable after _check


def _columns(node: ast.expr, slots: Mapping[str, int], np: Any) -> Columns | None:
    """:func:`_compile` over arrays, None for what numpy does not compute as floats do."""
    leaf = _leaf(node, slots)
    if leaf is not None:
        return leaf
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.UAdd):
        return _columns(node.operand, slots, np)
    function, children = _over_arrays(node, np)
    parts = [_columns(child, slots, np) for child in children]
    if function is None or any(part is None for part in parts):
        return None
    return _applied(function, [part for part in parts if part is not None])


def _over_arrays(node: ast.expr, np: Any) -> tuple[Callable[..., Any] | None, list[ast.expr]]:
    """What a node computes from its children's values, over arrays, and its children;
    None for a power or a function other than sqrt."""
    match node:
        case ast.UnaryOp(op=ast.USub(), operand=operand):
            return operator.neg, [operand]
        case ast.UnaryOp(op=ast.Not(), operand=operand):
            return np.logical_not, [operand]
        case ast.BinOp(op=op, left=left, right=right) if type(op) in _BINARY:
            return _BINARY[type(op)], [left, right]
        case ast.Call(func=ast.Name(id="sqrt"), args=[arg]):
            return np.sqrt, [arg]
        case ast.Compare(left=left, ops=ops, comparators=rest):
            tests = [_COMPARE[type(op)] for op in ops]

            def chained(*held: Any) -> Any:  # every term computed, as the compiled one does
                pairs = zip(tests, held, held[1:], strict=False)
                return functools.reduce(np.logical_and, [t(a, b) for t, a, b in pairs])

            return chained, [left, *rest]
        case ast.BoolOp(op=op, values=children):
            join = np.logical_and if isinstance(op, ast.And) else np.logical_or
            return (lambda *parts: functools.reduce(join, parts)), list(children)
    return None, []


def _applied(function: Callable[..., Any], parts: list[Columns]) -> Columns:
    if len(parts) == 1:
        (only,) = parts
        return lambda values: function(only(values))
    if len(parts) == 2:
        first, second = parts
        return lambda values: function(first(values), second(values))
    return lambda values: function(*[part(values) for part in parts])


def _float_power(base: float, exponent: float) -> float:
    if base < 0 and not float(exponent).is_integer():
        raise ValueError("a negative number to a fractional power has no real value")
    return math.pow(base, exponent)
