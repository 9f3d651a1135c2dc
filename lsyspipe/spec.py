"""Load a spec: YAML text -> checked data -> :class:`~lsyspipe.model.Spec`.

Three passes, each reporting *every* mistake it finds, located at a line and column:

1. YAML, read by a composer that refuses aliases and anchors (a 562-byte alias bomb expands to
   9^9 strings when walked), tags other than the plain YAML types, duplicate keys and keys that
   are not strings, and files over :data:`MAX_FILE_BYTES`;
2. the JSON Schema in ``schemas/lsystem.schema.json`` (the one source of truth of the format);
3. what a schema cannot say: one-character ASCII symbols, numeric expressions, rule keys
   with contexts and parameters (:mod:`lsyspipe.modules`), the file stem equal to ``name``.

Typed objects are built only once all three passes found nothing.
"""

from __future__ import annotations

import difflib
import json
import math
import types
import unicodedata
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from functools import cache
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from .actions import DEFAULT_ACTIONS, Action
from .errors import ExpressionError, InputError, Problem, SpecSyntaxError, SpecValidationError
from .files import EXCERPT, excerpt, not_found, read_input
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
from .numbers import Number, parse_expression, parse_number

if TYPE_CHECKING:
    import jsonschema

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_NESTING",
    "find_spec_files",
    "load_spec",
    "loads",
    "schema",
]

MAX_FILE_BYTES = 1 << 20
#: How deep YAML collections may nest (a spec needs four or five levels).
MAX_NESTING = 32

# Tags a plain YAML document resolves to; anything else (``!!python/object``, ``!custom``,
# ``!!binary``) is refused rather than constructed.
_TIMESTAMP = "tag:yaml.org,2002:timestamp"
_PLAIN_TAGS = {
    f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null", "map", "seq")
} | {_TIMESTAMP}

Path_ = tuple[str | int, ...]


@cache
def schema() -> dict[str, Any]:
    """The JSON Schema of a spec, as shipped inside the package."""
    text = resources.files("lsyspipe").joinpath("lsystem.schema.json").read_text("utf-8")
    data: dict[str, Any] = json.loads(text)
    return data


@cache
def _validator() -> jsonschema.Draft202012Validator:
    """The schema's validator, made when a spec is first checked: a command that loads no
    spec (``gallery --check`` deciding what changed) never imports jsonschema."""
    import jsonschema

    return jsonschema.Draft202012Validator(schema())


def load_spec(path: str | Path) -> Spec:
    """Read, check and build the spec in ``path``; its stem must equal its ``name``."""
    return load_spec_text(path)[0]


def load_spec_text(path: str | Path) -> tuple[Spec, str]:
    """:func:`load_spec`, and the text the spec was built from."""
    path = Path(path)
    shown = str(path)
    try:
        raw = read_input(path, MAX_FILE_BYTES, "spec file")
    except InputError as error:
        raise SpecSyntaxError([Problem(shown, 0, 0, (), f"cannot read: {error.reason}")]) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise SpecSyntaxError(
            [Problem(shown, 1, 1, (), f"not UTF-8 text (byte {error.start})")]
        ) from None
    return loads(text, file=shown, stem=path.stem), text


def loads(
    text: str, file: str = "<string>", stem: str | None = None, schema_checked: bool = False
) -> Spec:
    """Check and build a spec from YAML ``text``; ``stem``, if given, must equal ``name``.
    ``schema_checked`` says that this very text was loaded before, so that the schema need
    not be asked again (a gallery's worker, whose caller loaded the spec, never imports
    jsonschema)."""
    size = len(text.encode("utf-8", "surrogatepass"))
    if size > MAX_FILE_BYTES:
        raise SpecSyntaxError([Problem(file, 1, 1, (), _too_large(size))])
    document = _Document.parse(text, file)
    problems = list(document.problems)
    data = document.data
    # A value already refused by the YAML pass (a tag) is not reported again by the schema.
    schema_problems = (
        [p for p in _schema_problems(document) if p.field not in document.refused]
        if (data is not None or not document.problems) and not schema_checked
        else []
    )
    problems += schema_problems
    if isinstance(data, dict):
        builder = _Builder(document, stem, typed=not schema_problems and not document.refused)
        spec = builder.build()
        problems += builder.problems
    else:
        spec = None
    if problems or spec is None:
        problems.sort(key=lambda p: (p.line, p.column))
        raise SpecValidationError(_unique(problems))
    return spec


def find_spec_files(paths: Iterable[str | Path]) -> list[Path]:
    """The ``*.yaml``/``*.yml`` files named or found (not recursively) in the folders named."""
    found: list[Path] = []
    for entry in map(Path, paths):
        if not entry.exists() and not entry.is_symlink():
            raise InputError(entry, not_found(entry))
        if entry.is_dir():
            found += sorted(p for p in entry.iterdir() if p.suffix in (".yaml", ".yml"))
        else:
            found.append(entry)
    return found


def _too_large(size: int) -> str:
    return f"file is {size:,} bytes, over the limit of {MAX_FILE_BYTES:,} bytes (1 MiB)"


def _unique(problems: list[Problem]) -> list[Problem]:
    return list(dict.fromkeys(problems))


# --- pass 1: YAML --------------------------------------------------------------------------


class _Composer(yaml.SafeLoader):
    """Composes the node tree only, refusing aliases and anchors before anything is walked,
    and collections nested deeper than :data:`MAX_NESTING` (the composer recurses: 400
    nested ``[`` would exhaust Python's stack)."""

    depth = 0

    def compose_node(self, parent: yaml.Node | None, index: int) -> yaml.Node | None:
        event = self.peek_event()  # type: ignore[no-untyped-call]
        if isinstance(event, yaml.AliasEvent):
            raise _Refused(event.start_mark, "YAML aliases (*name) are not allowed in a spec")
        if getattr(event, "anchor", None):
            raise _Refused(event.start_mark, "YAML anchors (&name) are not allowed in a spec")
        if self.depth >= MAX_NESTING:
            raise _Refused(
                event.start_mark, f"collections are nested deeper than {MAX_NESTING} levels"
            )
        self.depth += 1
        try:
            return super().compose_node(parent, index)
        finally:
            self.depth -= 1


class _Refused(Exception):
    def __init__(self, mark: Any, message: str) -> None:
        self.mark = mark
        self.message = message


@dataclass
class _Document:
    """Plain data from the YAML, with the position of every key and value in it."""

    file: str
    data: Any = None
    values: dict[Path_, tuple[int, int]] = field(default_factory=dict)
    keys: dict[Path_, tuple[int, int]] = field(default_factory=dict)
    problems: list[Problem] = field(default_factory=list)
    refused: set[tuple[str, ...]] = field(default_factory=set)

    @classmethod
    def parse(cls, text: str, file: str) -> _Document:
        document = cls(file)
        try:
            loader = _Composer(text)
        except yaml.reader.ReaderError as error:  # the reader checks the whole text at once
            raise SpecSyntaxError([document.reader_problem(text, error)]) from None
        try:
            node = loader.get_single_node()
        except _Refused as refused:
            raise SpecSyntaxError(
                [document.problem_at(refused.mark, (), refused.message)]
            ) from None
        except yaml.MarkedYAMLError as error:
            mark, message = _yaml_message(error)
            raise SpecSyntaxError([document.problem_at(mark, (), f"YAML: {message}")]) from None
        except yaml.reader.ReaderError as error:  # a control character, before any token
            raise SpecSyntaxError([document.reader_problem(text, error)]) from None
        except yaml.YAMLError as error:
            raise SpecSyntaxError([Problem(file, 1, 1, (), f"YAML: {error}")]) from None
        finally:
            loader.dispose()
        if node is None:
            document.problems.append(Problem(file, 1, 1, (), "the file is empty"))
            return document
        document.data = document.convert(node, (), loader)
        return document

    def reader_problem(self, text: str, error: yaml.reader.ReaderError) -> Problem:
        """Where a character YAML does not allow stands, and which it is."""
        before = text[: error.position]
        line, column = before.count("\n") + 1, error.position - (before.rfind("\n") + 1) + 1
        code = error.character if isinstance(error.character, int) else ord(error.character)
        name = unicodedata.name(chr(code), "a control character")
        message = f"YAML: the character U+{code:04X} ({name}) is not allowed in a YAML file"
        return Problem(self.file, line, column, (), message)

    def problem_at(self, mark: Any, path: Path_, message: str) -> Problem:
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        return Problem(self.file, line, column, tuple(map(str, path)), message)

    def convert(self, node: yaml.Node, path: Path_, loader: yaml.SafeLoader) -> Any:
        self.values[path] = (node.start_mark.line + 1, node.start_mark.column + 1)
        if node.tag not in _PLAIN_TAGS:
            tag = node.tag.replace("tag:yaml.org,2002:", "!!")
            return self.refuse(node, path, f"the YAML tag {excerpt(tag)} is not allowed in a spec")
        if isinstance(node, yaml.MappingNode):
            result: dict[str, Any] = {}
            for key_node, value_node in node.value:
                key = self.key(key_node, path, loader)
                if key is None:
                    continue
                if key in result:
                    first = self.keys[(*path, key)][0]
                    message = f"duplicate key (first at line {first})"
                    self.problems.append(
                        self.problem_at(key_node.start_mark, (*path, key), message)
                    )
                    continue
                mark = key_node.start_mark
                self.keys[(*path, key)] = (mark.line + 1, mark.column + 1)
                result[key] = self.convert(value_node, (*path, key), loader)
            return result
        if isinstance(node, yaml.SequenceNode):
            return [self.convert(item, (*path, i), loader) for i, item in enumerate(node.value)]
        if node.tag == _TIMESTAMP:
            return str(node.value)  # a date-like title stays the text that was written
        return self.scalar(node, path, loader)

    def scalar(self, node: yaml.Node, path: Path_, loader: yaml.SafeLoader) -> Any:
        """The value of a scalar, or None after a problem: a value its tag cannot read
        (``!!int abc``, ``!!bool 5``, an integer of 5,000 digits), or a float that is not
        finite (``.nan`` passes a schema's ``minimum``, ``.inf`` wrecks a drawing)."""
        try:
            value = loader.construct_object(node)
        except Exception:  # PyYAML's constructors raise many types (!!float on "" an IndexError)
            tag = node.tag.replace("tag:yaml.org,2002:", "!!")
            message = f"{excerpt(str(node.value))!r} is not a valid {tag}"
            return self.refuse(node, path, message)
        if isinstance(value, float) and not math.isfinite(value):
            return self.refuse(node, path, f"{node.value} is not a finite number")
        return value

    def refuse(self, node: yaml.Node, path: Path_, message: str) -> None:
        """Report ``message`` at ``node``; the schema says nothing more of that value."""
        self.problems.append(self.problem_at(node.start_mark, path, message))
        self.refused.add(tuple(map(str, path)))

    def key(self, node: yaml.Node, path: Path_, loader: yaml.SafeLoader) -> str | None:
        if isinstance(node, yaml.ScalarNode) and node.tag == "tag:yaml.org,2002:str":
            value: str = loader.construct_object(node)
            return value
        shown = node.value if isinstance(node, yaml.ScalarNode) else "(a collection)"
        self.problems.append(
            self.problem_at(
                node.start_mark,
                path,
                f'key {shown} is not a string: quote it, as "{shown}"',
            )
        )
        return None

    def locate(self, path: Path_, key: bool = False) -> tuple[int, int]:
        """Line and column of the value (or key) at ``path``, else of its nearest ancestor."""
        table = self.keys if key else self.values
        if path in table:
            return table[path]
        while path and path not in self.values:
            path = path[:-1]
        return self.values.get(path, (1, 1))

    def problem(self, path: Path_, message: str, key: bool = False) -> Problem:
        line, column = self.locate(path, key)
        return Problem(self.file, line, column, tuple(map(str, path)), message)


# --- pass 2: the schema --------------------------------------------------------------------


def _schema_problems(document: _Document) -> list[Problem]:
    """What the schema says of the document, each located and, where the schema's own
    words would puzzle, said plainly (with a guess at what was meant)."""
    problems = []
    for error in _validator().iter_errors(document.data):
        path: Path_ = tuple(error.absolute_path)
        if error.validator == "additionalProperties" and isinstance(error.instance, dict):
            allowed = sorted(error.schema.get("properties", {}))
            for extra in sorted(set(error.instance) - set(allowed)):
                hint = _did_you_mean(extra, allowed)
                hint += f" (expected one of: {', '.join(allowed)})" if allowed else ""
                if not path and len(extra) == 1:
                    hint += "; a rule? indent it under 'rules:'"
                problems.append(document.problem((*path, extra), "unknown field" + hint, key=True))
        elif error.validator == "required" and isinstance(error.instance, dict):
            for missing in error.validator_value:
                if missing in error.instance:
                    continue
                known = error.schema.get("properties", {})
                unknown = [k for k in error.instance if k not in known]
                if difflib.get_close_matches(missing, unknown, n=1, cutoff=0.7):
                    continue  # the unknown field's own problem asks whether it was meant
                message = f"the required field {missing!r} is missing"
                problems.append(document.problem(path, message))
        elif error.validator == "enum" and isinstance(error.instance, str):
            choices = [str(c) for c in error.validator_value]
            message = f"{excerpt(repr(error.instance))} is not one of: {', '.join(choices)}"
            message += _did_you_mean(error.instance, choices)
            problems.append(document.problem(path, message))
        elif error.validator == "pattern" and path[-1:] == ("name",):
            problems.append(
                document.problem(
                    path,
                    (
                        f"{error.instance!r} is not a valid name: use lower-case letters, "
                        "digits and hyphens, starting with a letter or digit, at most 63 characters"
                    ),
                )
            )
        elif error.validator == "type" and error.validator_value == "object" and len(path) < 2:
            problems.append(document.problem(path, _not_a_mapping(path, error.instance)))
        elif error.validator == "type" and error.validator_value == "object" and _choice(path):
            message = (
                f"{excerpt(repr(error.instance))} is not a choice of a stochastic rule: write "
                "each as {successor: ..., weight: ...}, or the rule as 'symbol: successor' "
                "where there is one"
            )
            problems.append(document.problem(path, message))
        elif error.validator == "maximum" and path == ("iterations",):
            message = (
                f"{excerpt(str(error.instance), 20)} is more iterations than a spec may ask "
                f"for (at most {error.validator_value})"
            )
            problems.append(document.problem(path, message))
        elif error.validator == "exclusiveMinimum":
            message = f"{error.instance} must be greater than {error.validator_value}"
            problems.append(document.problem(path, message))
        elif error.validator == "pattern" and _is_colour(path):
            problems.append(
                document.problem(
                    path, f"{error.instance!r} is not a colour: write it as #rgb or #rrggbb"
                )
            )
        else:
            problems.append(document.problem(path, _shorten(error.message, error.instance)))
    return problems


def _choice(path: Path_) -> bool:
    """Whether ``path`` is a choice of a stochastic rule (``rules -> F -> 0``)."""
    return len(path) == 3 and path[0] == "rules" and isinstance(path[2], int)


def _not_a_mapping(path: Path_, instance: Any) -> str:
    """What to write where a mapping (the spec itself, ``rules``, ``render``, ``expect``...)
    is something else: nothing (its entries not indented under it), a list, or a value."""
    if not path:
        shown = "a list" if isinstance(instance, list) else excerpt(repr(instance))
        fields = "name: ..., axiom: ..., rules: ..."
        return f"a spec is a mapping of field to value ({fields}), not {shown}"
    field = str(path[0])
    example = "F: F+F" if field == "rules" else "key: value"
    what = "symbol to successor" if field == "rules" else "field to value"
    if instance is None:
        return (
            f"nothing is under {field}: write each entry ('{example}') on a line of its own, "
            f"indented under '{field}:'" + (", or 'rules: {}' for none" if field == "rules" else "")
        )
    if isinstance(instance, list):
        return (
            f"{field} is a mapping of {what}, not a list: write '{example}' indented under "
            f"'{field}:', without the '-'"
        )
    return f"{field} is a mapping of {what}, not {excerpt(repr(instance))}: write '{example}'"


def _did_you_mean(word: str, choices: list[str]) -> str:
    """``; did you mean 'axiom'?`` where one of ``choices`` is close to ``word``."""
    close = difflib.get_close_matches(word, choices, n=1, cutoff=0.7)
    return f"; did you mean {close[0]!r}?" if close else ""


def _is_colour(path: Path_) -> bool:
    """Whether the value at ``path`` is one of the style's colours."""
    return path[:1] == ("render",) and (
        path[-1:] in (("stroke",), ("background",), ("leaf_color",)) or "palette" in path
    )


def _shorten(message: str, instance: Any) -> str:
    """A schema message with the value it quotes cut to an excerpt: a file that is not a
    spec (``/etc/passwd`` behind a link) is not printed whole."""
    shown = repr(instance)
    if len(shown) <= 2 * EXCERPT or shown not in message:
        return message
    return message.replace(shown, excerpt(shown))


# --- pass 3: meaning, and the typed objects ------------------------------------------------


class _Checks:
    """What every section of pass 3 shares: the document, whether the schema passed (so that
    values have the types it promises and typed objects may be built), and the problems
    found so far, one list for all sections."""

    def __init__(self, document: _Document, typed: bool, problems: list[Problem]) -> None:
        """Checks on ``document``'s data, adding to ``problems``; ``typed``: whether the
        schema passed."""
        self.document = document
        self.typed = typed
        self.shapes: list[tuple[Path_, str, str]] = []  # words to check for branches
        self.problems = problems

    def fail(self, path: Path_, message: str, key: bool = False) -> None:
        """Report ``message`` at the value (or, with ``key``, the key) at ``path``."""
        self.problems.append(self.document.problem(path, message, key))

    def number(self, raw: Any, path: Path_) -> Number | None:
        """A number or numeric expression, or None (the schema has reported a wrong type;
        an expression that does not parse is reported here)."""
        if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
            return None  # the schema has said so
        try:
            return parse_number(raw)
        except ExpressionError as error:
            self.fail(path, str(error))
            return None

    def word(self, raw: Any, path: Path_) -> str | None:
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

    def symbol(self, key: str, path: Path_, what: str) -> str | None:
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
        every rule as a :class:`~lsyspipe.modules.Production` (context rules first)."""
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

    def predecessor(self, key: str, path: Path_, parametric: bool) -> Production | None:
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

    def successor_texts(self, value: Any, path: Path_) -> list[tuple[str, Path_, float]] | None:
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
        self, text: str, path: Path_, variables: tuple[str, ...], parametric: bool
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

    def action(self, raw: Any, path: Path_) -> Action | None:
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


class _Builder(_RuleChecks, _DrawingChecks):
    """Checks what the schema cannot and builds the :class:`Spec`, collecting every problem:
    each section checks its part of the document."""

    def __init__(self, document: _Document, stem: str | None, typed: bool) -> None:
        """A builder of the spec in ``document`` (``stem``: its file's name); ``typed``:
        whether the schema passed."""
        super().__init__(document, typed, [])
        self.data: dict[str, Any] = document.data
        self.stem = stem

    def build(self) -> Spec | None:
        """Run every section and build the :class:`Spec`, or None when a problem was found
        (the problems say what)."""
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
        numbers = {
            key: self.number(data.get(key, default), (key,))
            for key, default in (("angle", 90), ("heading", 0), ("step", 1), ("scale", 1))
        }
        for key in ("step", "scale"):
            value = numbers[key]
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
        return Spec(
            name=name,
            title=data.get("title", ""),
            description=data.get("description", ""),
            axiom=axiom,
            rules=frozen_map(rules),
            angle=numbers["angle"],  # type: ignore[arg-type]
            heading=numbers["heading"],  # type: ignore[arg-type]
            step=numbers["step"],  # type: ignore[arg-type]
            scale=numbers["scale"],  # type: ignore[arg-type]
            # JSON Schema's integers include 2.0: the values are made ints here.
            iterations=int(data.get("iterations", 4)),
            seed=int(data.get("seed", 0)),
            actions=frozen_map(actions),
            style=style,
            expect=expect,
            source=self.document.file,
            productions=tuple(productions),
            ignore=ignore,
            parametric=parametric,
            axiom_word=axiom_word,
            where=frozen_map(self.where()),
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
        paths: list[Path_] = [(key,) for key in self.data]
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


def _yaml_message(error: yaml.MarkedYAMLError) -> tuple[Any, str]:
    """Where to point at for PyYAML's ``error``, and what to say. Where it names a context
    (``while scanning a quoted scalar``), that is where the mistake was made: a quote left
    open is found only at the end of the file, so the context is located and the problem's
    place said in words."""
    problem = error.problem or "invalid YAML"
    if "'\\t'" in problem or "\t" in problem:
        problem += " (indent with spaces: YAML does not allow tabs there)"
    context, mark, at = error.context, error.context_mark, error.problem_mark
    if (
        context
        and mark is not None
        and at is not None
        and (mark.line, mark.column)
        != (
            at.line,
            at.column,
        )
    ):
        return mark, f"{context} here: {problem} at line {at.line + 1}, column {at.column + 1}"
    if context and at is None:
        return mark, f"{context}: {problem}"
    return at or mark, problem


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
