"""The exceptions of lsyspipe: one hierarchy under :class:`LsysError`.

Errors about a spec file carry :class:`Problem` records, each located at a line and column of
the file, so that every mistake of a file is reported at once rather than one per run.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

__all__ = [
    "ExpansionLimitError",
    "ExpressionError",
    "InputError",
    "InterpretError",
    "LsysError",
    "OutputError",
    "Problem",
    "RenderError",
    "SpecError",
    "SpecSyntaxError",
    "SpecValidationError",
]


@dataclass(frozen=True)
class Problem:
    """One located mistake in a spec file.

    ``line`` and ``column`` count from 1 (0 where the mistake is the file as a whole, which
    could not be read); ``field`` is the path of keys to the offending value, empty for the
    document itself.
    """

    file: str
    line: int
    column: int
    field: tuple[str, ...]
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}:{self.column}: " if self.line else f"{self.file}: "
        field = " -> ".join(self.field)
        return where + (f"{field}: {self.message}" if field else self.message)


class LsysError(Exception):
    """Base of every error lsyspipe raises on purpose; the CLI prints these without a traceback."""


class SpecError(LsysError):
    """A spec file is wrong; ``problems`` lists every located mistake found in it."""

    def __init__(self, problems: Sequence[Problem]) -> None:
        self.problems = tuple(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


class SpecSyntaxError(SpecError):
    """The file is not YAML that lsyspipe accepts (bad syntax, aliases, tags, too large)."""


class SpecValidationError(SpecError):
    """The YAML is well formed but does not describe a valid spec."""


class ExpressionError(LsysError):
    """A numeric expression is malformed or uses something outside the whitelist."""


#: The advice of an error about a depth given with ``-n``; where the depth is the spec's own
#: ``iterations``, :func:`lsyspipe.budget.check_iterations` says which line to edit instead.
LOWER_N = "lower -n"


class ExpansionLimitError(LsysError):
    """The expanded word would exceed the symbol budget; raised before any work is done."""

    def __init__(self, message: str, predicted: int, budget: int) -> None:
        self.predicted = predicted
        self.budget = budget
        super().__init__(message)


class InterpretError(LsysError):
    """The turtle cannot follow the word (a ``]`` with an empty stack, an unclosed ``[``)."""


class RenderError(LsysError):
    """The geometry could not be written as an image."""


class InputError(LsysError):
    """A file could not be read: missing, not a regular file, unreadable, or too large."""

    def __init__(self, path: object, reason: str) -> None:
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{path}: cannot read: {reason}")


class OutputError(LsysError):
    """A file could not be written: the path names what is in the way and why."""

    def __init__(self, path: object, reason: str) -> None:
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{path}: cannot write: {reason}")
