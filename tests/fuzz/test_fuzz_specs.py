"""The fuzz suite: spec texts made from the bundled specs and mutated at the byte, the YAML
and the field level, pushed through every stage with small budgets. Each ends in a result or
an LsysError, never another exception. ``tox -e fuzz`` runs it long (the ``fuzz`` profile)."""

from __future__ import annotations

import re
import tempfile
from dataclasses import replace
from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from lsyspipe.rewriting import budget
from lsyspipe.spec import load_spec

from ..conftest import SPECS
from .stages import LIMITS, MAX_N, run_stages, run_text

SPEC_FILES = sorted(SPECS.glob("*.yaml"))
TEXTS = [p.read_text("utf-8") for p in SPEC_FILES]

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


# Values that pass the schema in many fields, so the mutant reaches the later stages.
PLAUSIBLE = [
    "'F'",
    "'F+F'",
    "'F[+F]F'",
    "'F[+F][-F]'",
    "'FF+[+F-F-F]-[-F+F+F]'",
    "'#123456'",
    "'F(1e300)'",
    "'A(1)'",
    "'+(1e308)F'",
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


_FIELD = re.compile(r"^(\s*(?:- )?)([A-Za-z_][\w-]*|\"[^\"]*\"|'[^']*'|\S):[ \t]+(\S.*)$")


@st.composite
def field_mutations(draw: st.DrawFn) -> str:
    """A bundled spec with the values of one to three fields replaced, in place in its text
    (the rest of the file stays as it was, so most mutants load and reach every stage): by a
    hostile scalar, a generated number or expression, or a word of turtle symbols."""
    lines = draw(st.sampled_from(TEXTS)).splitlines()
    # Not the name (any change of it is refused at once) nor a block scalar's header.
    fields = [
        i
        for i, line in enumerate(lines)
        if (found := _FIELD.match(line))
        and found.group(2) != "name"
        and found.group(3)[0] not in ">|"
    ]
    for _ in range(draw(st.sampled_from([1, 1, 1, 2, 3]))):
        i = draw(st.sampled_from(fields))
        match = _FIELD.match(lines[i])
        assert match is not None
        kind = _like(match.group(3))
        value = draw(st.one_of(st.sampled_from(HOSTILE_SCALARS), kind, kind, kind))
        lines[i] = f"{match.group(1)}{match.group(2)}: {value}"
    return "\n".join(lines) + "\n"


def _like(written: str) -> st.SearchStrategy[str]:
    """Values of the kind a field holds (a number where a number is written), which pass
    the schema more often than not and so reach the later stages."""
    numbers = st.one_of(
        st.integers(0, 12).map(str),
        st.integers(-(10**30), 10**30).map(str),
        st.floats(allow_nan=True, allow_infinity=True).map(repr),
        st.text(alphabet="0123456789.e+-*/^()n", min_size=1, max_size=12).map(_quoted),
        st.sampled_from(["'1/2'", "'1/sqrt(2)'", "'360/7'", "1e-300", "1e300", "0.5"]),
    )
    words = st.one_of(
        st.text(alphabet="FfGgAB+-[]|X", min_size=1, max_size=30).map(_quoted),
        st.sampled_from(PLAUSIBLE),
    )
    try:
        float(written)
    except ValueError:
        return words
    return numbers


def _quoted(text: str) -> str:
    return "'" + text.replace("'", "''") + "'"


@st.composite
def yaml_mutations(draw: st.DrawFn) -> str:
    """A bundled spec with its YAML structure changed: lines repeated (duplicate keys),
    dropped, moved, indented or dedented, values given anchors, aliases or tags, or nested."""
    lines = draw(st.sampled_from(TEXTS)).splitlines()
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(lines) - 1))
        kind = draw(
            st.sampled_from(["repeat", "drop", "move", "indent", "dedent", "decorate", "nest"])
        )
        if kind == "repeat":
            lines.insert(i, lines[i])
        elif kind == "drop":
            del lines[i]
        elif kind == "move":
            lines.insert(draw(st.integers(0, len(lines) - 1)), lines.pop(i))
        elif kind == "indent":
            lines[i] = "  " + lines[i]
        elif kind == "dedent":
            lines[i] = lines[i][2:] if lines[i].startswith("  ") else lines[i]
        elif (match := _FIELD.match(lines[i])) is not None:
            value = match.group(3)
            if kind == "decorate":
                mark = draw(st.sampled_from(["&a ", "*a", "!!str ", "!!float ", "!!map ", "!x "]))
                value = mark if mark == "*a" else mark + value
            else:
                depth = draw(st.integers(1, 40))
                value = "[" * depth + value + "]" * depth
            lines[i] = f"{match.group(1)}{match.group(2)}: {value}"
        if not lines:
            lines = ["{}"]
    return "\n".join(lines) + "\n"


@given(yaml_mutations())
def test_a_spec_with_its_yaml_structure_mutated_gives_a_result_or_an_lsys_error(text):
    run_text(text)


@given(byte_mutations())
def test_a_spec_mutated_byte_by_byte_gives_a_result_or_an_lsys_error(text):
    run_text(text)


@given(field_mutations())
def test_a_spec_with_hostile_field_values_gives_a_result_or_an_lsys_error(text):
    run_text(text)


@given(st.sampled_from(SPEC_FILES))
def test_every_bundled_spec_runs_through_every_stage_within_small_budgets(path):
    # One below the deepest iteration within the harness's budget, every stage that draws
    # or counts gives a result: a refusal here would be a stage refusing what it should
    # draw. Only the stage far past the iteration limit may refuse (where the word never
    # stops changing), and verify, which looks at depths of its own (segments up to n = 6,
    # a box dimension's iterations) beyond the harness's small budget; test_specs checks
    # every expect block at the default budgets.
    spec = load_spec(path)
    deepest = budget.deepest_fitting(spec, min(spec.iterations, MAX_N) + 1, limits=LIMITS)
    assert deepest >= 0
    n = max(deepest - 1, 0)
    with tempfile.TemporaryDirectory() as folder:
        refused = run_stages(replace(spec, iterations=n), Path(folder))
    assert set(refused) <= {"deep", "verify"}, refused
