"""Pass 2 of loading a spec: the JSON Schema (``schemas/lsystem.schema.json``, the one
source of truth of the format), each of its messages located and, where the schema's own
words would puzzle, said in the spec's terms (with a guess at what was meant)."""

from __future__ import annotations

import difflib
import json
from functools import cache
from importlib import resources
from typing import TYPE_CHECKING, Any

from ..errors import Problem
from ..files import EXCERPT, excerpt
from .document import Document, Key

if TYPE_CHECKING:
    import jsonschema

__all__ = ["checked_size", "schema", "schema_problems", "spec_validator"]


@cache
def schema() -> dict[str, Any]:
    """The JSON Schema of a spec, as shipped inside the package."""
    text = resources.files("lsyspipe").joinpath("lsystem.schema.json").read_text("utf-8")
    data: dict[str, Any] = json.loads(text)
    return data


def checked_size(size: int) -> int:
    """``size`` if it is in render.size's range (the schema's), else the reason it is not."""
    from ..errors import LsysError

    sizes = schema()["properties"]["render"]["properties"]["size"]
    if not sizes["minimum"] <= size <= sizes["maximum"]:
        raise LsysError(
            f"a size of {size:,} pixels: sizes are {sizes['minimum']} to "
            f"{sizes['maximum']:,} pixels"
        )
    return size


@cache
def spec_validator() -> jsonschema.Draft202012Validator:
    """The schema's validator, made when a spec is first checked: a command that loads no
    spec (``gallery --check`` deciding what changed) never imports jsonschema."""
    import jsonschema

    return jsonschema.Draft202012Validator(schema())


def schema_problems(document: Document, validator: Any = None) -> list[Problem]:
    """What the schema (a spec's, or ``validator``'s) says of the document, each located
    and, where the schema's own words would puzzle, said plainly (with a guess at what was
    meant)."""
    problems = []
    for error in (validator or spec_validator()).iter_errors(document.data):
        path: Key = tuple(error.absolute_path)
        if error.validator == "additionalProperties" and isinstance(error.instance, dict):
            problems += _unknown_fields(document, error, path)
        elif error.validator == "required" and isinstance(error.instance, dict):
            problems += _missing_fields(document, error, path)
        else:
            problems.append(document.problem(path, _said(error, path)))
    return problems


def _unknown_fields(document: Document, error: Any, path: Key) -> list[Problem]:
    """Each field the schema does not know, with a guess at what was meant."""
    allowed = sorted(error.schema.get("properties", {}))
    found = []
    for extra in sorted(set(error.instance) - set(allowed)):
        hint = _did_you_mean(extra, allowed)
        hint += f" (expected one of: {', '.join(allowed)})" if allowed else ""
        if not path and len(extra) == 1:
            hint += "; a rule? indent it under 'rules:'"
        found.append(document.problem((*path, extra), "unknown field" + hint, key=True))
    return found


def _missing_fields(document: Document, error: Any, path: Key) -> list[Problem]:
    """Each required field that is missing, unless an unknown field looks like it."""
    found = []
    for missing in error.validator_value:
        if missing in error.instance:
            continue
        known = error.schema.get("properties", {})
        unknown = [k for k in error.instance if k not in known]
        if difflib.get_close_matches(missing, unknown, n=1, cutoff=0.7):
            continue  # the unknown field's own problem asks whether it was meant
        found.append(document.problem(path, f"the required field {missing!r} is missing"))
    return found


def _said(error: Any, path: Key) -> str:
    """One schema error in the spec's terms, where its own words would puzzle."""
    kind, instance, bound = error.validator, error.instance, error.validator_value
    if kind == "enum" and isinstance(instance, str):
        choices = [str(c) for c in bound]
        shown = f"{excerpt(repr(instance))} is not one of: {', '.join(choices)}"
        return shown + _did_you_mean(instance, choices)
    if kind == "pattern" and path[-1:] == ("name",):
        return (
            f"{instance!r} is not a valid name: use lower-case letters, digits and hyphens, "
            "starting with a letter or digit, at most 63 characters"
        )
    if kind == "type" and bound == "object" and len(path) < 2:
        return _not_a_mapping(path, instance)
    if kind == "type" and bound == "object" and _choice(path):
        return (
            f"{excerpt(repr(instance))} is not a choice of a stochastic rule: write each as "
            "{successor: ..., weight: ...}, or the rule as 'symbol: successor' where there "
            "is one"
        )
    if kind == "maximum" and path == ("iterations",):
        shown = excerpt(str(instance), 20)
        return f"{shown} is more iterations than a spec may ask for (at most {bound})"
    if kind == "exclusiveMinimum":
        return f"{instance} must be greater than {bound}"
    if kind == "pattern" and _is_colour(path):
        return f"{instance!r} is not a colour: write it as #rgb or #rrggbb"
    return _shorten(error.message, instance)


def _choice(path: Key) -> bool:
    """Whether ``path`` is a choice of a stochastic rule (``rules -> F -> 0``)."""
    return len(path) == 3 and path[0] == "rules" and isinstance(path[2], int)


def _not_a_mapping(path: Key, instance: Any) -> str:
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


def _is_colour(path: Key) -> bool:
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
