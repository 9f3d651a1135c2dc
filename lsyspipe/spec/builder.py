"""Pass 3 of loading a spec: what a schema cannot say (one-character ASCII symbols, numeric
expressions, rule keys with contexts and parameters, branches that close, the file stem
equal to ``name``), and the typed objects, built only once nothing was found."""

from __future__ import annotations

import math
import types
import unicodedata
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

from ..errors import ExpressionError, Problem
from ..files import excerpt
from .actions import DEFAULT_ACTIONS, Action
from .document import Document, Key
from .model import BoxDimension, Expectations, Rule, Spec, Style, frozen_map
from .modules import (
    ModuleWord,
    Pattern,
    Production,
    Template,
    is_parametric,
    parse_modules,
    parse_predecessor,
    parse_successor,
)
from .numbers import CONSTANTS, FUNCTIONS, Number, named_numbers, parse_expression, parse_number

__all__ = ["Builder"]


class _Checks:
    """What every section of pass 3 shares: the document, whether the schema passed (so that
    values have the types it promises and typed objects may be built), and the problems
    found so far, one list for all sections."""

    def __init__(self, document: Document, typed: bool, problems: list[Problem]) -> None:
        """Checks on ``document``'s data, adding to ``problems``; ``typed``: whether the
        schema passed."""
        self.document = document
        self.typed = typed
        self.shapes: list[tuple[Key, str, str]] = []  # words to check for branches
        self.problems = problems

    def fail(self, path: Key, message: str, key: bool = False) -> None:
        """Report ``message`` at the value (or, with ``key``, the key) at ``path``."""
        self.problems.append(self.document.problem(path, message, key))

    def number(self, raw: Any, path: Key) -> Number | None:
        """A number or numeric expression, or None (the schema has reported a wrong type;
        an expression that does not parse is reported here)."""
        if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
            return None  # the schema has said so
        try:
            return parse_number(raw)
        except ExpressionError as error:
            self.fail(path, str(error))
            return None

    def word(self, raw: Any, path: Key) -> str | None:
        """The symbols of ``raw`` with white space removed, or None after a problem."""
        if not isinstance(raw, str):
            return None
        word = "".join(raw.split())
        bad = sorted({c for c in word if not ("!" <= c <= "~")})
        if bad:
            shown = ", ".join(f"{c!r} ({unicodedata.name(c, f'U+{ord(c):04X}')})" for c in bad)
            self.fail(path, f"symbols must be printable ASCII characters; found {shown}")
            return None
        return word

    def symbol(self, key: str, path: Key, what: str) -> str | None:
        """The one symbol a key names (white space aside), or None after a problem."""
        symbol = "".join(key.split())
        if len(symbol) == 1 and self.word(symbol, path) is not None:
            return symbol
        if len(symbol) != 1:
            self.fail(path, f"{what} key must be a single symbol, not {key!r}", key=True)
        return None


class _RuleChecks(_Checks):
    """The axiom, the rules and ``ignore``: symbols, successors, contexts and parameters,
    and rules that would conflict."""

    def axiom(self, raw: Any, parametric: bool) -> tuple[str | None, ModuleWord | None]:
        """The axiom's symbols, and its modules with their values in a parametric spec."""
        path = ("axiom",)
        if not isinstance(raw, str):
            return None, None
        if not parametric:
            axiom = self.word(raw, path)
            if axiom == "" and raw:  # the schema reports an empty string itself
                self.fail(path, "the axiom has no symbols, only white space")
            return axiom, None
        try:
            modules = parse_modules(raw)
            args = tuple(tuple(parse_number(a).value for a in values) for _, values in modules)
        except ExpressionError as error:
            self.fail(path, str(error))
            return None, None
        if not modules:
            self.fail(path, "the axiom has no symbols, only white space")
            return None, None
        symbols = "".join(symbol for symbol, _ in modules)
        return symbols, ModuleWord(symbols, args)

    def ignore(self, raw: Any) -> str | None:
        """The symbols context matching skips: printable, no brackets or parentheses."""
        if not isinstance(raw, str):
            return None
        symbols = self.word(raw, ("ignore",))
        if symbols is None:
            return None
        if set(symbols) & set("[]()"):
            self.fail(
                ("ignore",),
                "brackets and parentheses give a word its shape: they cannot be ignored",
            )
            return None
        return "".join(dict.fromkeys(symbols))

    def rules(self, raw: Any, parametric: bool) -> tuple[dict[str, Rule], list[Production]] | None:
        """The context-free rules and, where any rule has a context or the spec parameters,
        every rule as a :class:`~lsyspipe.spec.modules.Production` (context rules first)."""
        if not isinstance(raw, dict):
            return None
        rules: dict[str, Rule] = {}
        productions: list[Production] = []
        ok = True
        for key, value in raw.items():
            path = ("rules", key)
            production = self.predecessor(key, path, parametric)
            choices = self.successor_texts(value, path)
            if production is None or choices is None:
                ok = False
                continue
            successors = [
                self.successor(text, where, production.variables, parametric)
                for text, where, _ in choices
            ]
            if any(successor is None for successor in successors):
                ok = False
                continue
            for (text, where, _), successor in zip(choices, successors, strict=True):
                if isinstance(successor, tuple):
                    successor = "".join(t.symbol for t in successor)
                self.shapes.append((where, f"the successor {excerpt(text)}", successor or ""))
            weights = tuple(weight for _, _, weight in choices)
            if parametric or production.has_context or _written_with_context(key):
                templates = tuple(
                    tuple(map(Template, t)) if isinstance(t, str) else t
                    for t in successors
                    if t is not None
                )
                productions.append(replace(production, successors=templates, weights=weights))
                continue
            symbol = production.strict.symbol
            if symbol in rules:
                self.fail(path, f"a second rule for the symbol {symbol!r}", key=True)
                ok = False
                continue
            words = tuple(t for t in successors if isinstance(t, str))
            rules[symbol] = Rule(symbol, words, weights)
        if not ok:
            return None
        if productions and not parametric:  # the context-free rules join them, as productions
            for rule in rules.values():
                productions.append(
                    Production(
                        key=rule.symbol,
                        strict=Pattern(rule.symbol),
                        successors=tuple(tuple(map(Template, w)) for w in rule.successors),
                        weights=rule.weights,
                    )
                )
        productions.sort(key=lambda p: not p.has_context)  # stable: file order within each
        return (rules, productions) if self.conflicts(productions) else None

    def predecessor(self, key: str, path: Key, parametric: bool) -> Production | None:
        """A rule's key as a production without successors: its symbol, its contexts,
        parameters and condition."""
        compact = "".join(key.split())
        if not parametric and len(compact) > 1 and not set(compact) & set("<>"):
            self.fail(path, f"a rule's key must be a single symbol, not {key!r}", key=True)
            return None
        try:
            production = parse_predecessor(key, parametric)
        except ExpressionError as error:
            self.fail(path, str(error), key=True)
            return None
        symbols = "".join(p.symbol for p in (*production.left, production.strict))
        symbols += "".join(p.symbol for p in production.right)
        if self.word(symbols, path) is None:
            return None
        return production

    def successor_texts(self, value: Any, path: Key) -> list[tuple[str, Key, float]] | None:
        """Each successor's text, where it is written, and its weight."""
        if isinstance(value, str):
            return [(value, path, 1.0)]
        if isinstance(value, list) and self.typed:
            choices = [
                (c.get("successor"), (*path, i, "successor"), _float(c.get("weight", 1.0)))
                for i, c in enumerate(value)
                if isinstance(c, dict)
            ]
            if not math.isfinite(math.fsum(weight for _, _, weight in choices)):
                self.fail(path, "the weights are too large: their sum is not a finite number")
                return None
            if all(isinstance(text, str) for text, _, _ in choices):
                return choices  # type: ignore[return-value]
        return None

    def successor(
        self, text: str, path: Key, variables: tuple[str, ...], parametric: bool
    ) -> str | tuple[Template, ...] | None:
        """A successor: its symbols, or as templates in a parametric spec."""
        if not parametric:
            return self.word(text, path)
        try:
            return parse_successor(text, variables)
        except ExpressionError as error:
            self.fail(path, str(error))
            return None

    def conflicts(self, productions: list[Production]) -> bool:
        """Refuse two rules that would both apply somewhere, where neither has a condition
        and no order between them is defined (a context rule over a context-free one is)."""
        ok = True
        for k, later in enumerate(productions):
            for earlier in productions[:k]:
                if _overlap(earlier, later):
                    line = self.document.locate(("rules", earlier.key), key=True)[0]
                    remedy = "a different context" + (
                        " or a condition" if later.strict.params else ""
                    )
                    message = (
                        f"applies wherever the rule {earlier.key!r} (line {line}) does: "
                        f"give one of them {remedy}"
                    )
                    if not later.has_context:
                        message = (
                            f"a second rule for the symbol {later.strict.symbol!r} (the first "
                            f"is {earlier.key!r}, line {line}); give one of them {remedy}"
                        )
                    self.fail(("rules", later.key), message, key=True)
                    ok = False
                    break
        return ok


class _DrawingChecks(_Checks):
    """``actions``, ``render`` and ``expect``: the actions' kinds and numbers, the style,
    the expectations."""

    def actions(self, raw: Any) -> dict[str, tuple[Action, ...]] | None:
        """The ``actions`` block: each symbol's program of actions."""
        if raw is None:
            return {}
        if not isinstance(raw, dict):
            return None
        actions: dict[str, tuple[Action, ...]] = {}
        ok = True
        for key, value in raw.items():
            path = ("actions", key)
            symbol = self.symbol(key, path, "an action's")
            items = value if isinstance(value, list) else [value]
            program = [
                self.action(item, (*path, i) if isinstance(value, list) else path)
                for i, item in enumerate(items)
            ]
            if symbol is None or any(a is None for a in program):
                ok = False
                continue
            actions[symbol] = tuple(a for a in program if a is not None and a.kind != "none")
        return actions if ok else None

    def action(self, raw: Any, path: Key) -> Action | None:
        """One action: a name, or ``{kind: number}`` (colours by whole numbers)."""
        if isinstance(raw, str):
            return Action(raw)
        if isinstance(raw, dict) and len(raw) == 1:
            ((kind, given),) = raw.items()
            value = self.number(given, (*path, kind))
            if value is None:
                return None
            if kind in ("color", "color_shift") and (
                value.exact is None or value.exact.denominator != 1
            ):
                self.fail((*path, kind), f"{value.text} is not a whole number of colours")
                return None
            return Action(kind, value)
        return None

    def style(self, raw: Any) -> Style | None:
        """The ``render`` block as a :class:`Style` (built only where the schema passed)."""
        if raw is None:
            return Style()
        if not isinstance(raw, dict) or not self.typed:
            return None
        return Style(
            stroke=raw.get("stroke", Style.stroke),
            background=raw.get("background", Style.background),
            stroke_width=_float(raw.get("stroke_width", Style.stroke_width)),
            size=int(raw.get("size", Style.size)),
            leaf_color=raw.get("leaf_color", Style.leaf_color),
            leaf_size=_float(raw.get("leaf_size", Style.leaf_size)),
            palette=tuple(raw.get("palette", ())),
            width_factor=self.positive(raw, "width_factor", Style.width_factor),
        )

    def positive(self, raw: dict[str, Any], key: str, default: float) -> float:
        """A number of ``render`` that must be above 0, or its default."""
        if key not in raw:
            return default
        value = self.number(raw[key], ("render", key))
        if value is not None and value.value <= 0:
            self.fail(("render", key), f"{value.text} must be greater than 0")
        return default if value is None else value.value

    def expectations(self, raw: Any) -> Expectations | None:
        """The ``expect`` block: its numbers and expressions checked, its box dimension's
        largest box within (0, 1]."""
        if raw is None:
            return Expectations()
        if not isinstance(raw, dict):
            return None
        numbers = {
            key: self.number(raw[key], ("expect", key))
            for key in ("length_ratio", "similarity_dimension", "area_ratio")
            if key in raw
        }
        segments = None
        segments_at: dict[int, int] = {}
        if isinstance(raw.get("segments"), dict):
            if self.typed:  # the schema has checked that the keys are depths
                segments_at = {int(k): int(v) for k, v in raw["segments"].items()}
        elif "segments" in raw:
            try:
                segments = parse_expression(str(raw["segments"]), variables=("n",))
                segments.evaluate(n=0)
            except ExpressionError as error:
                self.fail(("expect", "segments"), str(error))
        box = None
        if isinstance(raw.get("box_dimension"), dict) and self.typed:
            spec = raw["box_dimension"]
            value = self.number(spec.get("value"), ("expect", "box_dimension", "value"))
            if value is not None:
                largest = self.number(
                    spec.get("largest_box", "1/4"), ("expect", "box_dimension", "largest_box")
                )
                if largest is not None and not 0 < largest.value <= 1:
                    self.fail(
                        ("expect", "box_dimension", "largest_box"),
                        f"{largest.text} must be greater than 0 and at most 1",
                    )
                elif largest is not None:
                    box = BoxDimension(
                        value,
                        _float(spec.get("tolerance", 0.05)),
                        None if spec.get("iterations") is None else int(spec["iterations"]),
                        largest.value,
                    )
        return Expectations(
            length_ratio=numbers.get("length_ratio"),
            segments=segments,
            segments_at=types.MappingProxyType(segments_at),
            similarity_dimension=numbers.get("similarity_dimension"),
            box_dimension=box,
            closed=raw.get("closed"),
            area_ratio=numbers.get("area_ratio"),
        )


class Builder(_RuleChecks, _DrawingChecks):
    """Checks what the schema cannot and builds the :class:`Spec`, collecting every problem:
    each section checks its part of the document."""

    def __init__(self, document: Document, stem: str | None, typed: bool) -> None:
        """A builder of the spec in ``document`` (``stem``: its file's name); ``typed``:
        whether the schema passed."""
        super().__init__(document, typed, [])
        self.data: dict[str, Any] = document.data
        self.stem = stem

    def build(self) -> Spec | None:
        """Run every section and build the :class:`Spec`, or None when a problem was found
        (the problems say what); the spec's ``constants`` stand for their values in every
        expression of it."""
        named = self.constants(self.data.get("constants"))
        with named_numbers(named):
            return self._built(named)

    def constants(self, raw: Any) -> dict[str, Number]:
        """The spec's named numbers, in order, each of which may use the ones before."""
        named: dict[str, Number] = {}
        if not isinstance(raw, dict):
            return named  # absent, or the schema has said what is wrong
        for name, value in raw.items():
            if name in RESERVED or name in FUNCTIONS or name in CONSTANTS:
                self.fail(
                    ("constants", name), f"{name!r} is a name expressions already have", key=True
                )
                continue
            with named_numbers(named):
                number = self.number(value, ("constants", name))
            if number is not None:
                named[name] = number
        return named

    def _built(self, named: dict[str, Number]) -> Spec | None:
        data = self.data
        name = data.get("name")
        if isinstance(name, str) and self.stem is not None and name != self.stem:
            self.fail(
                ("name",), f"{name!r} differs from the file name {self.stem!r}: they must be equal"
            )
        parametric = _written_with_parameters(data)
        axiom, axiom_word = self.axiom(data.get("axiom"), parametric)
        ignore = self.ignore(data.get("ignore", ""))
        found = self.rules(data.get("rules"), parametric)
        # What the file leaves out keeps the Spec's own defaults (their one home).
        numbers = {
            key: self.number(data[key], (key,))
            for key in ("angle", "heading", "step", "scale")
            if key in data
        }
        for key in ("step", "scale"):
            value = numbers.get(key)
            if value is not None and value.value <= 0:
                self.fail((key,), f"{value.text} must be greater than 0")
        actions = self.actions(data.get("actions"))
        style = self.style(data.get("render"))
        expect = self.expectations(data.get("expect"))
        if not self.typed or self.problems or not isinstance(name, str) or axiom is None:
            return None
        if found is None or ignore is None:
            return None
        rules, productions = found
        if (productions or parametric) and axiom_word is None:
            axiom_word = ModuleWord(axiom, ((),) * len(axiom))
        if actions is None or style is None or expect is None or None in numbers.values():
            return None
        self.shapes.append((("axiom",), f"the axiom {excerpt(data['axiom'])}", axiom))
        self.branches({**DEFAULT_ACTIONS, **actions}, "module" if parametric else "position")
        if self.problems:
            return None
        written: dict[str, Any] = {
            key: data[key] for key in ("title", "description") if key in data
        }
        # JSON Schema's integers include 2.0: the values are made ints here.
        written.update({key: int(data[key]) for key in ("iterations", "seed") if key in data})
        return Spec(
            name=name,
            axiom=axiom,
            rules=frozen_map(rules),
            **numbers,  # type: ignore[arg-type]
            **written,
            actions=frozen_map(actions),
            style=style,
            expect=expect,
            source=self.document.file,
            productions=tuple(productions),
            ignore=ignore,
            parametric=parametric,
            axiom_word=axiom_word,
            where=frozen_map(self.where()),
            constants=frozen_map(named),
        )

    def branches(self, actions: Mapping[str, tuple[Action, ...]], unit: str) -> None:
        """The axiom and every successor close the branches they open: then every word
        does (a ``[`` or a ``]`` is whatever symbol pushes or pops). ``unit``: what a
        position counts, symbols or modules."""
        for path, what, symbols in self.shapes:
            problem = _unclosed(symbols, actions, unit)
            if problem:
                rule = "a successor" if what.startswith("the successor") else "the axiom"
                self.fail(
                    path,
                    f"{what} {problem}: {rule} must close every branch it opens, and only those",
                )

    def where(self) -> dict[tuple[str, ...], tuple[int, int]]:
        """Where the top-level fields and the rules' keys are written, for later errors."""
        paths: list[Key] = [(key,) for key in self.data]
        rules = self.data.get("rules")
        paths += [("rules", key) for key in rules] if isinstance(rules, dict) else []
        paths.append(("expect", "box_dimension", "iterations"))
        return {
            tuple(map(str, p)): self.document.locate(p, key=True)
            for p in paths
            if p in self.document.keys
        }


def _unclosed(symbols: str, actions: Mapping[str, tuple[Action, ...]], unit: str) -> str:
    """What is wrong with the branches of ``symbols``, or an empty string: a pop with no
    branch open, or a branch never closed."""
    opened: list[int] = []
    for i, symbol in enumerate(symbols):
        for action in actions.get(symbol, ()):
            if action.does == "push":
                opened.append(i)
            elif action.does == "pop" and not opened:
                return f"closes a branch at {unit} {i + 1} ({symbol!r}) that it never opened"
            elif action.does == "pop":
                opened.pop()
    if opened:
        i = opened[0]
        return f"opens a branch at {unit} {i + 1} ({symbols[i]!r}) that it never closes"
    return ""


#: Names a constant may not take: the depth of ``expect.segments``.
RESERVED = ("n",)


def _float(value: int | float) -> float:
    """A number the schema has checked, as a float; an integer too large for one is
    infinite, which a finiteness check then refuses."""
    try:
        return float(value)
    except OverflowError:
        return math.inf


def _written_with_parameters(data: dict[str, Any]) -> bool:
    """Whether the axiom or a rule is written with parameters, ``A(1, 10)``: then ( ) and ,
    are notation, not symbols (``parametric: false`` says they are symbols)."""
    if isinstance(data.get("parametric"), bool):
        return bool(data["parametric"])
    texts = [data.get("axiom")]
    rules = data.get("rules")
    if isinstance(rules, dict):
        texts += list(rules)
        for value in rules.values():
            texts += [value] if isinstance(value, str) else []
            texts += (
                [c.get("successor") for c in value if isinstance(c, dict)]
                if isinstance(value, list)
                else []
            )
    return any(isinstance(t, str) and is_parametric(t) for t in texts)


def _written_with_context(key: str) -> bool:
    """Whether a key is written as a context rule, ``*<F>*`` included (a single ``<`` or
    ``>`` is a symbol)."""
    compact = "".join(key.split())
    return len(compact) > 1 and bool(set(compact) & set("<>"))


def _overlap(a: Production, b: Production) -> bool:
    """Whether two unconditional productions could both match one module."""
    if a.strict.symbol != b.strict.symbol or len(a.strict.params) != len(b.strict.params):
        return False
    if a.condition is not None or b.condition is not None or a.has_context != b.has_context:
        return False

    def prefix(x: str, y: str) -> bool:
        return x.startswith(y) or y.startswith(x)

    left = prefix(
        "".join(p.symbol for p in reversed(a.left)), "".join(p.symbol for p in reversed(b.left))
    )
    right = prefix("".join(p.symbol for p in a.right), "".join(p.symbol for p in b.right))
    return left and right
