"""The fuzz suite: spec texts made from the bundled specs and mutated at the byte, the YAML
and the field level, pushed through every stage with small budgets. Each ends in a result or
an LsysError, never another exception. ``tox -e fuzz`` runs it long (the ``fuzz`` profile)."""

from __future__ import annotations

from pathlib import Path

import yaml
from hypothesis import given
from hypothesis import strategies as st

from .stages import run_text

SPECS = sorted((Path(__file__).resolve().parents[2] / "specs").glob("*.yaml"))
TEXTS = [p.read_text("utf-8") for p in SPECS]

HOSTILE_SCALARS = [
    "1e309",
    "-1e309",
    ".nan",
    ".inf",
    "-.inf",
    "9" * 400,
    "0",
    "-1",
    "1e-320",
    "'1e999999999'",
    "'(10^99999)^99999'",
    "'" + "-" * 300 + "1'",
    "'1/0'",
    "'sqrt(-1)'",
    "''",
    "'\\x0b'",
    "!!bool 5",
    "!!int abc",
    "!!float x",
    "[]",
    "{}",
    "[" * 60 + "]" * 60,
    "null",
    "true",
    '"#abc\\n"',
    "'F['",
    "']F'",
    "'[[[['",
    "'F(1e308*10)'",
    "'" + "F" * 300 + "'",
    "4000",
    "64",
    "100000000",
]


@st.composite
def byte_mutations(draw: st.DrawFn) -> str:
    """A bundled spec with bytes flipped, deleted, inserted or duplicated."""
    data = bytearray(draw(st.sampled_from(TEXTS)).encode("utf-8"))
    for _ in range(draw(st.integers(1, 6))):
        at = draw(st.integers(0, max(0, len(data) - 1)))
        kind = draw(st.sampled_from(["flip", "delete", "insert", "repeat"]))
        if kind == "flip" and data:
            data[at] ^= 1 << draw(st.integers(0, 7))
        elif kind == "delete" and data:
            del data[at : at + draw(st.integers(1, 8))]
        elif kind == "insert":
            data[at:at] = draw(st.binary(min_size=1, max_size=4))
        else:
            data[at:at] = data[at : at + draw(st.integers(1, 40))]
    return data.decode("utf-8", errors="replace")


def _paths(value: object, path: tuple[object, ...] = ()) -> list[tuple[object, ...]]:
    found = [path]
    if isinstance(value, dict):
        for key, item in value.items():
            found += _paths(item, (*path, key))
    elif isinstance(value, list):
        for i, item in enumerate(value):
            found += _paths(item, (*path, i))
    return found


@st.composite
def field_mutations(draw: st.DrawFn) -> str:
    """A bundled spec with a field's value replaced by a hostile one, or a field deleted,
    or a rule's successor or an expression rewritten."""
    data = yaml.safe_load(draw(st.sampled_from(TEXTS)))
    paths = [p for p in _paths(data) if p]
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(paths))
        parent = data
        try:
            for key in path[:-1]:
                parent = parent[key]  # type: ignore[index]
            kind = draw(st.sampled_from(["hostile", "delete", "text", "number"]))
            if kind == "delete":
                del parent[path[-1]]  # type: ignore[union-attr, arg-type]
            elif kind == "number":
                parent[path[-1]] = draw(  # type: ignore[index]
                    st.one_of(st.integers(), st.floats(), st.fractions().map(str))
                )
            elif kind == "text":
                parent[path[-1]] = draw(st.text(alphabet="FfGg+-[]|XY(),*/<>^n0123456789.e"))  # type: ignore[index]
            else:
                parent[path[-1]] = _Raw(draw(st.sampled_from(HOSTILE_SCALARS)))  # type: ignore[index]
        except (KeyError, IndexError, TypeError):
            continue
    return _dump(data)


class _Raw(str):
    """A scalar written into the YAML exactly as given (tags, quotes and all)."""


def _dump(value: object, indent: int = 0) -> str:
    """YAML text of plain data, with ``_Raw`` scalars written as they are."""
    pad = " " * indent
    if isinstance(value, dict):
        if not value:
            return "{}"
        lines = []
        for key, item in value.items():
            inner = _dump(item, indent + 2)
            block = isinstance(item, (dict, list)) and item
            lines.append(f"{pad}{_scalar(key)}:" + (f"\n{inner}" if block else f" {inner}"))
        return "\n".join(lines)
    if isinstance(value, list):
        if not value:
            return "[]"
        return "\n".join(f"{pad}- " + _dump(item, indent + 2).lstrip() for item in value)
    return _scalar(value)


def _scalar(value: object) -> str:
    if isinstance(value, _Raw):
        return str(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


@given(byte_mutations())
def test_a_spec_mutated_byte_by_byte_gives_a_result_or_an_lsys_error(text):
    run_text(text)


@given(field_mutations())
def test_a_spec_with_hostile_field_values_gives_a_result_or_an_lsys_error(text):
    run_text(text)


@given(st.sampled_from(TEXTS))
def test_every_bundled_spec_runs_through_every_stage_within_small_budgets(text):
    run_text(text)
