"""Modules and productions beyond single symbols: parameters, conditions and context.

A *module* is a symbol with zero or more real parameters, written ``A(1, 10)``; a word of
modules is kept as its symbols (a ``str``, one character a module) beside their parameters,
so that symbol-only work (counting, matching contexts, turning it into ``bytes`` for the
vectorised turtle) never touches the numbers.

A *production* is written as ABOP writes it (§1.8 context, §1.10 parameters)::

    left < strict > right : condition

``left`` and ``right`` are optional contexts (``*`` or nothing means any), ``strict`` is one
module pattern such as ``A(l, w)``, and the condition an expression over the parameter names
of all three. Its successor is a word of module templates whose arguments are expressions,
``F(l) [ +(25) A(l * 1.2, w * 0.7) ]``. Every expression goes through
:mod:`lsyspipe.spec.numbers`, never ``eval``.

Contexts are matched as ABOP defines them for bracketed words (p. 32): symbols listed in
``ignore`` are passed over; a left context skips back over finished branches (``[...]``
before the symbol) and steps out of the branch the symbol is in; a right context skips
whole branches it does not name, enters one only where it has a ``[`` itself, and never
leaves the branch it starts in.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from ..errors import ExpressionError
from .numbers import Compiled, Expression, parse_expression

__all__ = [
    "ANY",
    "ModuleWord",
    "Neighbours",
    "Pattern",
    "Production",
    "Template",
    "is_parametric",
    "match_left",
    "match_right",
    "parse_modules",
    "parse_predecessor",
    "parse_successor",
    "partners",
    "productions_by_symbol",
]

#: A context written as this matches anything (ABOP's notation).
ANY = "*"
_SYNTAX = "(),"


@dataclass(frozen=True, eq=False)
class ModuleWord:
    """A word of modules: ``symbols[i]`` with the parameters ``args[i]``; ``firsts``, where
    the word was made in bulk (:mod:`lsyspipe.rewriting.columns`), each module's first
    parameter as an array (NaN where it has none), which the bulk pen draws from."""

    symbols: str
    args: tuple[tuple[float, ...], ...]
    firsts: Any = field(default=None, repr=False)

    def __len__(self) -> int:
        return len(self.symbols)

    def first_arguments(self) -> Any:
        """Each module's first parameter as a numpy array, NaN where it has none (a
        parameter is a finite number: an expression giving another is refused as it is
        made): ``firsts`` where the word has them, else read from ``args``."""
        import numpy as np  # only where words are rewritten or drawn in bulk

        if self.firsts is not None:
            return self.firsts
        nan = math.nan
        return np.asarray([v[0] if v else nan for v in self.args], dtype=np.float64)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ModuleWord):
            return NotImplemented
        return self.symbols == other.symbols and self.args == other.args

    __hash__ = None  # type: ignore[assignment]

    def text(self) -> str:
        """The word as it would be written: ``F(1.2)[+(25)A(1.2,7)]``."""
        return "".join(
            s + (f"({','.join(f'{v:.12g}' for v in a)})" if a else "")
            for s, a in zip(self.symbols, self.args, strict=True)
        )


@dataclass(frozen=True)
class Pattern:
    """A module in a predecessor: a symbol and the names its parameters are bound to."""

    symbol: str
    params: tuple[str, ...] = ()


@dataclass(frozen=True)
class Template:
    """A module in a successor: a symbol and the expressions of its parameters."""

    symbol: str
    args: tuple[Compiled, ...] = field(default=(), compare=False)
    texts: tuple[str, ...] = ()
    #: The parsed expressions of ``args`` (rewritten in bulk: lsyspipe/rewriting/columns.py).
    expressions: tuple[Expression, ...] = field(default=(), compare=False)

    def text(self) -> str:
        """The module as written: ``F(x, 2)``."""
        return self.symbol + (f"({', '.join(self.texts)})" if self.texts else "")


@dataclass(frozen=True)
class Production:
    """``left < strict > right : condition -> successors`` (one successor unless
    stochastic, chosen with probability proportional to ``weights``)."""

    key: str
    strict: Pattern
    left: tuple[Pattern, ...] = ()
    right: tuple[Pattern, ...] = ()
    condition: Compiled | None = field(default=None, compare=False)
    condition_text: str = ""
    condition_expression: Expression | None = field(default=None, compare=False)
    successors: tuple[tuple[Template, ...], ...] = ()
    weights: tuple[float, ...] = (1.0,)

    @property
    def has_context(self) -> bool:
        """Whether the production asks for a left or right context."""
        return bool(self.left or self.right)

    @property
    def variables(self) -> tuple[str, ...]:
        """The parameter names, in the order their values are bound: left, strict, right."""
        return tuple(name for p in (*self.left, self.strict, *self.right) for name in p.params)

    @property
    def stochastic(self) -> bool:
        """Whether the production chooses among successors."""
        return len(self.successors) > 1

    def successor_texts(self) -> list[str]:
        """The successors as they were written (white space aside)."""
        return ["".join(t.text() for t in successor) for successor in self.successors]


def productions_by_symbol(productions: tuple[Production, ...]) -> dict[str, list[Production]]:
    """The productions of each symbol they rewrite, in the order given (the first that
    applies to a module rewrites it)."""
    table: dict[str, list[Production]] = {}
    for production in productions:
        table.setdefault(production.strict.symbol, []).append(production)
    return table


def is_parametric(text: str) -> bool:
    """Whether a word or rule key is written with parameters."""
    return "(" in text


def parse_modules(text: str) -> list[tuple[str, list[str]]]:
    """Split ``text`` into modules: each a symbol and the texts of its arguments (white
    space only separates; ``(`` opens the arguments of the symbol just before it).

    >>> parse_modules("F(l) [+(25) A(l*1.2, w)]")
    [('F', ['l']), ('[', []), ('+', ['25']), ('A', ['l*1.2', 'w']), (']', [])]
    """
    modules: list[tuple[str, list[str]]] = []
    i = 0
    while i < len(text):
        c = text[i]
        if c.isspace():
            i += 1
            continue
        if c in _SYNTAX:
            raise ExpressionError(f"{c!r} at column {i + 1} of {text!r} follows no symbol")
        if not "!" <= c <= "~":
            raise ExpressionError(f"{c!r} in {text!r} is not a printable ASCII symbol")
        i += 1
        args: list[str] = []
        if i < len(text) and text[i] == "(":
            close = _closing(text, i)
            args = _split_arguments(text[i + 1 : close], text)
            i = close + 1
        modules.append((c, args))
    return modules


def parse_predecessor(key: str, parametric: bool) -> Production:
    """The predecessor of a rule key (successors left empty), or raise
    :class:`ExpressionError` saying what is wrong with it."""
    head, condition_text = _split_condition(key) if parametric else (key, "")
    compact = "".join(head.split())
    if len(compact) == 1:  # "<" and ">" alone are symbols, not contexts
        left_text, strict_text, right_text = "", compact, ""
    else:
        left_text, strict_text, right_text = _split_contexts(head)
    strict = _patterns(strict_text, parametric)
    if len(strict) != 1:
        found = "nothing" if not strict else f"{len(strict)} modules"
        raise ExpressionError(
            f"the rewritten part (between < and >) must be one module, not {found}"
        )
    left = _patterns(left_text, parametric, context=True)
    right = _patterns(right_text, parametric, context=True)
    if any(p.symbol in "[]" for p in left):
        raise ExpressionError("a left context cannot hold brackets")
    _check_brackets(right)
    production = Production(key=key, strict=strict[0], left=left, right=right)
    names = production.variables
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ExpressionError(f"the parameter {repeated[0]!r} is named twice")
    if condition_text:
        expression = parse_expression(condition_text.strip(), names, conditions=True)
        return Production(
            key=key,
            strict=strict[0],
            left=left,
            right=right,
            condition=expression.compile(),
            condition_text=condition_text.strip(),
            condition_expression=expression,
        )
    return production


def parse_successor(text: str, variables: tuple[str, ...]) -> tuple[Template, ...]:
    """A successor as module templates whose arguments are expressions over ``variables``."""
    templates = []
    for symbol, args in parse_modules(text):
        expressions = tuple(parse_expression(a, variables) for a in args)
        compiled = tuple(e.compile() for e in expressions)
        templates.append(Template(symbol, compiled, tuple(a.strip() for a in args), expressions))
    return tuple(templates)


def partners(symbols: str) -> list[int]:
    """For each ``[`` the position of its ``]`` and back; -1 for every other symbol and for
    brackets without a partner."""
    partner = [-1] * len(symbols)
    open_at: list[int] = []
    for i, s in enumerate(symbols):
        if s == "[":
            open_at.append(i)
        elif s == "]" and open_at:
            j = open_at.pop()
            partner[i], partner[j] = j, i
    return partner


@dataclass(frozen=True)
class Neighbours:
    """Where context matching goes next from each position of a word, worked out once per
    word (a scan per module would make rewriting a long bracketed word quadratic).

    - ``before[j]``: the first position at or left of ``j`` that a left context counts:
      finished branches (``[...]``), ``[`` and ignored symbols skipped; -1 if none;
    - ``after[j]``: the first position at or right of ``j`` that a right context counts,
      branches the pattern does not name and ignored symbols skipped; ``len`` if none;
    - ``shown[j]``: the same, but stopping at a ``[`` (for a pattern that names it);
    - ``close[j]``: the ``]`` that ends the branch holding ``j``; -1 at the top level.
    """

    symbols: str
    before: list[int]
    after: list[int]
    shown: list[int]
    close: list[int]

    @classmethod
    def of(cls, symbols: str, ignore: str) -> Neighbours:
        """The neighbours of every module of ``symbols``, skipping the symbols of ``ignore``."""
        partner = partners(symbols)
        size = len(symbols)
        before = [-1] * size
        for j, s in enumerate(symbols):
            if s == "]":
                k = partner[j] - 1 if partner[j] >= 0 else -1
                before[j] = before[k] if k >= 0 else -1
            elif s == "[" or s in ignore:
                before[j] = before[j - 1] if j else -1
            else:
                before[j] = j
        after, shown = [size] * (size + 1), [size] * (size + 1)
        for j in range(size - 1, -1, -1):
            s = symbols[j]
            shown[j] = shown[j + 1] if s in ignore else j
            if s in ignore:
                after[j] = after[j + 1]
            elif s == "[":
                after[j] = after[partner[j] + 1] if partner[j] >= 0 else size
            else:
                after[j] = j
        close = [-1] * size
        open_at: list[int] = []  # the [ of the branches that hold j
        for j, s in enumerate(symbols):
            if s == "]":
                close[j] = j
                if open_at:
                    open_at.pop()
                continue
            close[j] = partner[open_at[-1]] if open_at else -1
            if s == "[" and partner[j] >= 0:  # a branch of its own from the next position
                open_at.append(j)
        return cls(symbols, before, after[:size], shown[:size], close)


def match_left(near: Neighbours, i: int, pattern: Sequence[Pattern]) -> list[int] | None:
    """The positions, right to left, of the modules matching the left context ``pattern`` of
    the module at ``i``, or None."""
    found = []
    j = i - 1
    for p in reversed(pattern):
        j = near.before[j] if j >= 0 else -1
        if j < 0 or near.symbols[j] != p.symbol:
            return None
        found.append(j)
        j -= 1
    return found


def match_right(near: Neighbours, i: int, pattern: Sequence[Pattern]) -> list[int] | None:
    """The positions of the modules matching the right context ``pattern`` of the module at
    ``i`` (the brackets of the pattern take no position), or None."""
    found = []
    symbols, end = near.symbols, len(near.symbols)
    j = i + 1
    for p in pattern:
        if p.symbol == "]":  # the rest of this branch, whatever it holds, and its ]
            if j >= end or near.close[j] < 0:
                return None
            j = near.close[j] + 1
            continue
        if j < end:
            j = near.shown[j] if p.symbol == "[" else near.after[j]
        if j >= end or symbols[j] == "]" or symbols[j] != p.symbol:
            return None
        if p.symbol != "[":
            found.append(j)
        j += 1
    return found


def _closing(text: str, opening: int) -> int:
    depth = 0
    for k in range(opening, len(text)):
        if text[k] == "(":
            depth += 1
        elif text[k] == ")":
            depth -= 1
            if depth == 0:
                return k
    raise ExpressionError(f"the '(' at column {opening + 1} of {text!r} is never closed")


def _split_arguments(inner: str, text: str) -> list[str]:
    args, depth, start = [], 0, 0
    for k, c in enumerate(inner):
        if c == "(":
            depth += 1
        elif c == ")":
            depth -= 1
        elif c == "," and depth == 0:
            args.append(inner[start:k])
            start = k + 1
    args.append(inner[start:])
    args = [a.strip() for a in args]
    if not all(args):
        raise ExpressionError(f"an empty argument in {text!r}")
    return args


def _top_level(text: str, chars: str) -> list[int]:
    """Where ``chars`` occur outside parentheses."""
    depth, found = 0, []
    for k, c in enumerate(text):
        if c == "(":
            depth += 1
        elif c == ")":
            depth -= 1
        elif depth == 0 and c in chars:
            found.append(k)
    return found


def _split_condition(key: str) -> tuple[str, str]:
    colons = _top_level(key, ":")
    if not colons:
        return key, ""
    head, condition = key[: colons[0]], key[colons[0] + 1 :]
    if not condition.strip():
        raise ExpressionError("nothing follows ':' (a condition was expected)")
    return head, condition


def _split_contexts(head: str) -> tuple[str, str, str]:
    lesser, greater = _top_level(head, "<"), _top_level(head, ">")
    if len(lesser) > 1 or len(greater) > 1 or (lesser and greater and greater[0] < lesser[0]):
        raise ExpressionError("write contexts as left < symbol > right")
    start = lesser[0] if lesser else -1
    stop = greater[0] if greater else len(head)
    left = head[:start] if lesser else ""
    right = head[stop + 1 :] if greater else ""
    return left, head[start + 1 : stop], right


def _patterns(text: str, parametric: bool, context: bool = False) -> tuple[Pattern, ...]:
    if context and "".join(text.split()) == ANY:
        return ()
    patterns = []
    for symbol, args in parse_modules(text) if parametric else _symbols(text):
        names = tuple(a.strip() for a in args)
        bad = [n for n in names if not n.isidentifier()]
        if bad:
            raise ExpressionError(
                f"{bad[0]!r} is not a parameter name (a predecessor names its "
                "parameters; expressions go in the successor)"
            )
        patterns.append(Pattern(symbol, names))
    return tuple(patterns)


def _symbols(text: str) -> list[tuple[str, list[str]]]:
    return [(c, []) for c in text if not c.isspace()]


def _check_brackets(pattern: Sequence[Pattern]) -> None:
    depth = 0
    for p in pattern:
        depth += {"[": 1, "]": -1}.get(p.symbol, 0)
        if depth < 0:
            # A ] closes a branch the context entered; one of its own would leave the branch.
            raise ExpressionError("a right context cannot leave its own branch")
