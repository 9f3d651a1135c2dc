"""What lsyspipe says of a valid spec beyond its schema: notes on values that are valid but
look mistaken, and the house rules of the project's own bundled specs.

A note never fails a command: ``angle: pi/3`` is a valid angle of 1.047 degrees, and a note
says that angles are degrees. The house rules are what ``specs/`` asks of the specs it
bundles so that the gallery explains each one (a title, a description of some length, an
``expect`` block to check, the schema line that editors read); ``lsyspipe validate`` says
each rule a spec misses as a located note, and ``validate --strict`` fails on them.

>>> from lsyspipe.spec import loads
>>> [note] = notes(loads("name: x\\naxiom: F\\nrules: {}\\nangle: pi/3\\n"))
>>> print(note)
<string>:4:1: angle: pi/3 is 1.047 degrees: angles are in degrees (for 60 degrees, write 60)
"""

from __future__ import annotations

import math
import re

from ..errors import Problem
from .model import Spec

__all__ = ["MIN_DESCRIPTION", "SCHEMA_LINE", "house_rules", "notes"]

#: The shortest description a bundled spec may have, in characters.
MIN_DESCRIPTION = 80
#: How a bundled spec's first line begins: editors with the YAML language server then check
#: every field as it is typed.
SCHEMA_LINE = "# yaml-language-server: $schema="

_PI = re.compile(r"\bpi\b")


def notes(spec: Spec) -> list[Problem]:
    """Valid values that are likely mistakes: an angle written as radians (``pi/3``,
    ``2*pi/5``), which lsyspipe reads as degrees."""
    found = []
    for field in ("angle", "heading"):
        number = getattr(spec, field)
        value = float(number.value)
        if _PI.search(number.text) and 0 < abs(value) <= 2 * math.pi + 1e-9:
            meant = f"{math.degrees(value):.10g}"
            message = (
                f"{number.text} is {value:.4g} degrees: angles are in degrees (for {meant} "
                f"degrees, write {meant})"
            )
            found.append(spec.problem((field,), message))
    return found


def house_rules(spec: Spec, text: str) -> list[Problem]:
    """What the project asks of its bundled specs that ``spec`` (written as ``text``) does
    not give, each saying what to add."""
    found = []
    if not text.startswith(SCHEMA_LINE):
        found.append(
            _at_start(
                spec,
                (),
                f"add '{SCHEMA_LINE}../schemas/lsystem.schema.json' as the first line, so "
                "that editors check every field as you type",
            )
        )
    if not spec.title:
        found.append(_at_start(spec, ("title",), "add a title: the gallery shows it"))
    if len(spec.description) < MIN_DESCRIPTION:
        have = f"it has {len(spec.description)}" if spec.description else "there is none"
        found.append(
            _located(
                spec,
                ("description",),
                f"add a description of at least {MIN_DESCRIPTION} characters ({have}): "
                "what the fractal is and where it comes from, shown under its title",
            )
        )
    if not spec.expect.stated:
        found.append(
            _at_start(
                spec,
                ("expect",),
                "add an expect block, what must hold for it (length_ratio, segments, "
                "similarity_dimension, box_dimension, closed, area_ratio): without one the "
                "gallery checks nothing of it",
            )
        )
    return found


def _located(spec: Spec, path: tuple[str, ...], message: str) -> Problem:
    """``message`` where ``path`` is written, or at the file's start where it is not."""
    return spec.problem(path, message) if path in spec.where else _at_start(spec, path, message)


def _at_start(spec: Spec, path: tuple[str, ...], message: str) -> Problem:
    return Problem(spec.source or spec.name, 1, 1, path, message)
