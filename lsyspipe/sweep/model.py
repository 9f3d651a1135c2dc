"""A sweep: one spec, some of its parameters varied, each variant measured and checked.

A sweep file names its spec (relative to itself), what varies (a constant of the spec, or
one of the fields :data:`FIELDS`) over a grid ``{from, to, step}``, seeded random samples
``{from, to, samples, seed}`` or a list, what is measured, and what must hold, as
expressions of the varied names. Its schema is ``schemas/sweep.schema.json``; its mistakes
are located as a spec's are. Every combination of the values is a variant, in a fixed
order: the first name varies slowest.
"""

from __future__ import annotations

import functools
import itertools
import json
import random
from dataclasses import dataclass
from fractions import Fraction
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from ..errors import ExpressionError, LsysError, Problem, SpecValidationError
from ..spec.document import Document
from ..spec.numbers import Expression, parse_expression, parse_number
from ..spec.validation import schema_problems

__all__ = ["DEFAULT_MEASURES", "FIELDS", "Expectation", "Sweep", "Variant", "load_sweep"]

#: The spec's fields a sweep may vary (besides its constants).
FIELDS = ("angle", "heading", "step", "scale", "iterations", "seed")
#: What a sweep measures unless it says.
DEFAULT_MEASURES = ("segments", "length")
#: The most variants a sweep may have.
MAX_VARIANTS = 10_000
#: A tolerance, relative, where an expectation states none.
EXACT = 1e-9


@dataclass(frozen=True)
class Expectation:
    """What a measure must be: an expression of the varied names, within ``tolerance``
    (absolute where stated, else relative :data:`EXACT`)."""

    measure: str
    expression: Expression
    tolerance: float | None

    def holds(self, expected: float, measured: float | None) -> bool:
        """Whether ``measured`` is ``expected``, within the tolerance."""
        if measured is None:
            return False
        if self.tolerance is None:
            return abs(measured - expected) <= EXACT * max(1.0, abs(expected))
        return abs(measured - expected) <= self.tolerance


@dataclass(frozen=True)
class Variant:
    """One combination of the varied values, and its index in the sweep's order."""

    index: int
    values: dict[str, int | float]


@dataclass(frozen=True)
class Sweep:
    """A loaded sweep: its name, file, title, spec file and the spec's fields as written,
    the names varied and their values, the measures, the expectations and the depth."""

    name: str
    file: Path
    title: str
    spec_file: Path
    spec_fields: dict[str, Any]
    vary: dict[str, list[int | float]]
    measures: tuple[str, ...]
    expect: tuple[Expectation, ...]
    iterations: int | None

    def variants(self) -> list[Variant]:
        """Every combination of the values, the first name varying slowest."""
        names = list(self.vary)
        combos = itertools.product(*(self.vary[n] for n in names))
        return [Variant(i, dict(zip(names, c, strict=True))) for i, c in enumerate(combos)]

    def spec_of(self, variant: Variant) -> dict[str, Any]:
        """The spec's fields with ``variant``'s values in place (a constant's in
        ``constants``), and the sweep's depth where it has one."""
        fields: dict[str, Any] = json.loads(json.dumps(self.spec_fields))  # a deep copy
        if self.iterations is not None:
            fields["iterations"] = self.iterations
        for name, value in variant.values.items():
            if name in (fields.get("constants") or {}):
                fields["constants"][name] = value
            else:
                fields[name] = value
        return fields


def load_sweep(path: str | Path) -> Sweep:
    """The sweep in the file at ``path``, or its located problems."""
    path = Path(path)
    try:
        text = path.read_text("utf-8")
    except OSError as error:
        raise LsysError(f"{path}: cannot read: {error.strerror or error}") from None
    document = Document.parse(text, str(path))
    problems = list(document.problems)
    if document.data is not None:
        problems += schema_problems(document, _validator())
    if problems or not isinstance(document.data, dict):
        raise SpecValidationError(problems or [document.problem((), "not a sweep")])
    return _Reader(document, path).sweep()


@functools.cache
def _validator() -> Any:
    import jsonschema

    text = resources.files("lsyspipe").joinpath("sweep.schema.json").read_text("utf-8")
    return jsonschema.Draft202012Validator(json.loads(text))


class _Reader:
    """The checks past the schema, each problem located where it is written."""

    def __init__(self, document: Document, path: Path) -> None:
        self.document, self.path = document, path
        self.problems: list[Problem] = []
        self.data: dict[str, Any] = document.data

    def fail(self, where: tuple[str | int, ...], message: str) -> None:
        self.problems.append(self.document.problem(where, message))

    def sweep(self) -> Sweep:
        data = self.data
        if data["name"] != self.path.stem:
            self.fail(("name",), f"{data['name']!r} differs from the file name {self.path.stem!r}")
        spec_file = (self.path.parent / data["spec"]).resolve()
        fields = self.spec_fields(spec_file)
        vary = {name: self.values(name, given, fields) for name, given in data["vary"].items()}
        count = 1
        for values in vary.values():
            count *= max(1, len(values))
        if count > MAX_VARIANTS:
            self.fail(
                ("vary",), f"{count:,} variants, over the most a sweep may have ({MAX_VARIANTS:,})"
            )
        expect = tuple(
            self.expectation(measure, given, tuple(vary))
            for measure, given in data.get("expect", {}).items()
        )
        if self.problems:
            raise SpecValidationError(self.problems)
        measures = tuple(data.get("measure", DEFAULT_MEASURES))
        missing = [e.measure for e in expect if e.measure not in measures]
        return Sweep(
            data["name"],
            self.path,
            data.get("title", data["name"]),
            spec_file,
            fields,
            vary,
            measures + tuple(dict.fromkeys(missing)),
            expect,
            data.get("iterations"),
        )

    def spec_fields(self, spec_file: Path) -> dict[str, Any]:
        try:
            fields = yaml.safe_load(spec_file.read_text("utf-8"))
        except (OSError, yaml.YAMLError) as error:
            self.fail(
                ("spec",), f"{self.data['spec']}: cannot read a spec there ({type(error).__name__})"
            )
            return {}
        if not isinstance(fields, dict):
            self.fail(("spec",), f"{self.data['spec']}: not a spec")
            return {}
        return fields

    def values(self, name: str, given: Any, fields: dict[str, Any]) -> list[int | float]:
        """The values of ``name``, each checked (a whole number for the depth and the seed)."""
        where: tuple[str | int, ...] = ("vary", name)
        if name not in FIELDS and name not in (fields.get("constants") or {}):
            known = ", ".join([*FIELDS, *(fields.get("constants") or {})])
            self.fail(
                where,
                f"{name!r} is neither a constant of the spec nor a field it may vary ({known})",
            )
            return []
        try:
            if isinstance(given, list):
                numbers = [parse_number(v) for v in given]
                values = [v.value if v.exact is None else v.exact for v in numbers]
            elif "step" in given:
                values = _grid(*(parse_number(given[k]) for k in ("from", "to", "step")))
            else:
                low, high = (parse_number(given[k]).value for k in ("from", "to"))
                rng = random.Random(given.get("seed", 0))
                values = [low + (high - low) * rng.random() for _ in range(given["samples"])]
        except ExpressionError as error:
            self.fail(where, str(error))
            return []
        shown = [_plain(v) for v in values]
        if name in ("iterations", "seed") and not all(isinstance(v, int) and v >= 0 for v in shown):
            self.fail(where, f"{name} takes whole numbers of 0 or more")
        return shown

    def expectation(
        self, measure: str, given: dict[str, Any], names: tuple[str, ...]
    ) -> Expectation:
        where: tuple[str | int, ...] = ("expect", measure, "value")
        try:
            expression = parse_expression(str(given["value"]), variables=names)
        except ExpressionError as error:
            self.fail(where, str(error))
            expression = parse_expression("0")
        return Expectation(measure, expression, given.get("tolerance"))


def _grid(low: Any, high: Any, step: Any) -> list[Fraction | float]:
    """From ``low`` to ``high`` (included, where a step lands on it) by ``step``: exactly
    where all three are rational."""
    if step.value <= 0:
        raise ExpressionError(f"the step {step.text} must be greater than 0")
    count = int((high.value - low.value) / step.value + 1e-9) + 1
    if count > MAX_VARIANTS:
        raise ExpressionError(
            f"{count:,} values, over the most a sweep may have ({MAX_VARIANTS:,})"
        )
    if None in (low.exact, high.exact, step.exact):
        return [low.value + k * step.value for k in range(count)]
    return [low.exact + k * step.exact for k in range(count)]


def _plain(value: Fraction | float) -> int | float:
    """A value as YAML and CSV write it: a whole number as an int."""
    if isinstance(value, Fraction):
        return int(value) if value.denominator == 1 else float(value)
    return int(value) if float(value).is_integer() and abs(value) < 2**53 else float(value)
