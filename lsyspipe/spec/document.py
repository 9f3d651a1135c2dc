"""Pass 1 of loading a spec: the YAML, as plain data with the position of every key and
value in it, read by a composer that refuses aliases, anchors, tags other than the plain
YAML types, duplicate keys, keys that are not strings and collections nested too deep."""

from __future__ import annotations

import math
import unicodedata
from dataclasses import dataclass, field
from typing import Any

import yaml

from ..errors import Problem, SpecSyntaxError
from ..files import excerpt

__all__ = ["MAX_NESTING", "Document", "Key"]

#: How deep YAML collections may nest (a spec needs four or five levels).
MAX_NESTING = 32


# Tags a plain YAML document resolves to; anything else (``!!python/object``, ``!custom``,
# ``!!binary``) is refused rather than constructed.
_TIMESTAMP = "tag:yaml.org,2002:timestamp"


_PLAIN_TAGS = {
    f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null", "map", "seq")
} | {_TIMESTAMP}


Key = tuple[str | int, ...]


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
class Document:
    """Plain data from the YAML, with the position of every key and value in it."""

    file: str
    data: Any = None
    values: dict[Key, tuple[int, int]] = field(default_factory=dict)
    keys: dict[Key, tuple[int, int]] = field(default_factory=dict)
    problems: list[Problem] = field(default_factory=list)
    refused: set[tuple[str, ...]] = field(default_factory=set)

    @classmethod
    def parse(cls, text: str, file: str) -> Document:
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

    def problem_at(self, mark: Any, path: Key, message: str) -> Problem:
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        return Problem(self.file, line, column, tuple(map(str, path)), message)

    def convert(self, node: yaml.Node, path: Key, loader: yaml.SafeLoader) -> Any:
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

    def scalar(self, node: yaml.Node, path: Key, loader: yaml.SafeLoader) -> Any:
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

    def refuse(self, node: yaml.Node, path: Key, message: str) -> None:
        """Report ``message`` at ``node``; the schema says nothing more of that value."""
        self.problems.append(self.problem_at(node.start_mark, path, message))
        self.refused.add(tuple(map(str, path)))

    def key(self, node: yaml.Node, path: Key, loader: yaml.SafeLoader) -> str | None:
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

    def locate(self, path: Key, key: bool = False) -> tuple[int, int]:
        """Line and column of the value (or key) at ``path``, else of its nearest ancestor."""
        table = self.keys if key else self.values
        if path in table:
            return table[path]
        while path and path not in self.values:
            path = path[:-1]
        return self.values.get(path, (1, 1))

    def problem(self, path: Key, message: str, key: bool = False) -> Problem:
        line, column = self.locate(path, key)
        return Problem(self.file, line, column, tuple(map(str, path)), message)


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
