"""The exceptions of lsyspipe: one hierarchy under :class:`LsysError`.

Errors about a spec file carry :class:`Problem` records, each located at a line and column of
the file, so that every mistake of a file is reported at once rather than one per run. A
refusal carries its :class:`Advice`, what to change, by the name of the knob (``n``,
``max_symbols``...); ``str(error)`` says it in the Python API's words (its keywords) and
:meth:`LsysError.worded` in anyone else's (the CLI's flags).

>>> error = ExpansionLimitError("the word is too long", 10, 5, Advice("n", 3, ("max_symbols",)))
>>> str(error)
'the word is too long; lower n to at most 3 or raise limits.max_symbols'
>>> error.worded({"n": "the depth", "max_symbols": "the budget"})
'the word is too long; lower the depth to at most 3 or raise the budget'
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

__all__ = [
    "API_WORDS",
    "Advice",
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


#: The Python API's names of the knobs an advice names: its keywords, and the fields of the
#: limits (:class:`lsyspipe.limits.Limits`) it takes as ``limits=``.
API_WORDS: Mapping[str, str] = {
    "max_symbols": "limits.max_symbols",
    "max_memory": "limits.max_memory",
    "max_plot_points": "limits.max_plot_points",
    "max_two_opt_strokes": "limits.max_two_opt_strokes",
    "max_sweep_symbols": "limits.max_sweep_symbols",
}


@dataclass(frozen=True)
class Advice:
    """What a refusal asks to change: ``lower`` a knob (to at most ``fits``, where known),
    ``raised`` the limits to raise, ``set`` a knob to set, ``pick`` one to choose some
    with, and ``other`` what else may change, in plain words. Knobs go by their keyword
    names (``n``, ``max_symbols``, ``max_memory``, ``fps``, ``seconds``, ``size``,
    ``only``)."""

    lower: str = ""
    fits: int | None = None
    raised: tuple[str, ...] = ()
    other: str = ""
    set: str = ""
    pick: str = ""

    def words(self, names: Mapping[str, str]) -> str:
        """The advice with each knob called by ``names`` (its own name where absent)."""
        parts = []
        if self.lower:
            fits = f" to at most {self.fits}" if self.fits is not None and self.fits >= 0 else ""
            parts.append(f"lower {names.get(self.lower, self.lower)}{fits}")
        parts += [f"raise {names.get(knob, knob)}" for knob in self.raised]
        if self.set:
            parts.append(f"set {names.get(self.set, self.set)}")
        if self.pick:
            parts.append(f"pick some with {names.get(self.pick, self.pick)}")
        if self.other:
            parts.append(self.other)
        return " or ".join(parts)


class LsysError(Exception):
    """Base of every error lsyspipe raises on purpose; the CLI prints these without a traceback.

    ``advice``, where given, is said after the message, in the caller's words."""

    def __init__(self, message: str = "", advice: Advice | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.advice = advice

    def worded(self, names: Mapping[str, str]) -> str:
        """The message, its advice naming each knob by ``names``."""
        if self.advice is None:
            return self.message
        return f"{self.message}; {self.advice.words(names)}"

    def __str__(self) -> str:
        return self.worded(API_WORDS)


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


class ExpansionLimitError(LsysError):
    """The expanded word would exceed the symbol budget; raised before any work is done.
    ``predicted`` is what the budget ``budget`` was asked for."""

    def __init__(
        self, message: str, predicted: int, budget: int, advice: Advice | None = None
    ) -> None:
        self.predicted = predicted
        self.budget = budget
        super().__init__(message, advice)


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
