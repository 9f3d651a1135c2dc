"""What the live page shows of the specs under its paths: which there are, and one spec's
view (its drawing, the strip of its iterations, its measurements and checks), made from the
file as it is now, under the same limits as ``render``.

Only files found under the paths given are ever read: a spec is asked for by its name, the
stem of a file found there (a symlink that leads outside them is not found), never by a
path. A spec that no longer loads keeps its last good view, shown under its problems.
"""

from __future__ import annotations

import base64
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import yaml

from .. import pipeline
from ..errors import LsysError, SpecError
from ..limits import DEFAULT, Limits

__all__ = ["Controls", "Library", "View", "view"]

#: Words the page calls a refusal's knobs by.
WORDS = {"n": "the depth", "max_symbols": "the symbols' budget", "max_memory": "the memory"}


@dataclass(frozen=True)
class Controls:
    """What the page's controls set in place of the file's values (None: the file's)."""

    n: int | None = None
    angle: float | None = None
    seed: int | None = None
    constants: tuple[tuple[str, float], ...] = ()

    def yaml_lines(self) -> list[str]:
        """The lines to paste into the spec to keep the controls' values."""
        lines = [] if self.n is None else [f"iterations: {self.n}"]
        lines += [] if self.angle is None else [f"angle: {self.angle:g}"]
        lines += [] if self.seed is None else [f"seed: {self.seed}"]
        if self.constants:
            named = ", ".join(f"{name}: {value:g}" for name, value in self.constants)
            lines.append(f"constants: {{{named}}}  # with the others it has")
        return lines


@dataclass(frozen=True)
class View:
    """One spec as the page shows it: its name, title, depth, the drawing (SVG text or a
    PNG data address), the strip's SVG, the measurements' rows, the checks, the problems
    (located, as ``validate`` prints them; or why it cannot be drawn) and the YAML lines
    that keep the controls' values."""

    name: str
    title: str = ""
    depth: int = 0
    drawing: str = ""
    png: str = ""
    strip: str = ""
    rows: list[dict[str, Any]] = field(default_factory=list)
    checks: list[dict[str, Any]] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    keep: list[str] = field(default_factory=list)
    controls: dict[str, Any] = field(default_factory=dict)

    @property
    def good(self) -> bool:
        """Whether it was drawn (else it shows its problems)."""
        return not self.problems


class Library:
    """The spec files under ``paths``, found afresh each time they are asked for, and the
    last good view of each."""

    def __init__(self, paths: list[Path]) -> None:
        self.paths = [p.resolve() for p in paths]
        self.last_good: dict[str, View] = {}

    def files(self) -> dict[str, Path]:
        """Every spec file under the paths, by name (the first of a name wins)."""
        found: dict[str, Path] = {}
        for root in self.paths:
            candidates = [root] if root.is_file() else sorted(root.glob("*.yaml"))
            for path in candidates:
                try:
                    real = path.resolve(strict=True)
                except OSError:  # gone, or a loop of links
                    continue
                if real.is_file() and any(real.is_relative_to(p) for p in self.paths):
                    found.setdefault(path.stem, path)
        return found

    def path_of(self, name: str) -> Path | None:
        """The file of the spec called ``name``, if one is under the paths."""
        return self.files().get(name)


def view(library: Library, name: str, controls: Controls, *, limits: Limits = DEFAULT) -> View:
    """The view of the spec called ``name`` (which must be under the library's paths) with
    ``controls`` applied; its problems, above its last good view's drawing, where it does
    not load or cannot be drawn."""
    path = library.path_of(name)
    if path is None:
        return View(name, problems=[f"{name}: no such spec (it was removed or renamed)"])
    try:
        made = _drawn(name, path, controls, limits)
    except SpecError as error:
        return _with_last(library, name, [str(p) for p in error.problems], controls)
    except LsysError as error:
        return _with_last(library, name, [error.worded(WORDS)], controls)
    library.last_good[name] = made
    return made


def _with_last(library: Library, name: str, problems: list[str], controls: Controls) -> View:
    """The problems, with the last good view's pictures and figures under them."""
    last = library.last_good.get(name, View(name))
    return replace(last, problems=problems, keep=controls.yaml_lines())


def _drawn(name: str, path: Path, controls: Controls, limits: Limits) -> View:
    """The spec of ``path`` as it is now, with ``controls``, drawn and measured."""
    try:
        text = path.read_text("utf-8")
    except OSError as error:
        raise LsysError(f"{path.name}: cannot read: {error.strerror or error}") from None
    except UnicodeDecodeError:
        raise LsysError(f"{path.name}: cannot read: not UTF-8 text") from None
    spec = pipeline.loads(text, file=str(path))
    if controls.angle is not None or controls.seed is not None or controls.constants:
        spec = pipeline.loads(_overridden(text, controls), file=str(path))
    depth = spec.iterations if controls.n is None else controls.n
    drawing = pipeline.show(spec, depth, limits=limits)
    svg = drawing._repr_svg_() or ""
    png = "" if svg else base64.b64encode(drawing._repr_png_() or b"").decode("ascii")
    rows = pipeline.measure_spec(spec, depth, limits=limits)
    checks = pipeline.checks(spec, limits=limits)
    return View(
        name,
        spec.display_title,
        depth,
        svg,
        png,
        pipeline.strip(spec, depth, limits=limits).svg,
        [
            {
                "n": r.n,
                "symbols": r.symbols,
                "segments": r.segments,
                "length": r.length,
                "ratio": r.length_ratio,
            }
            for r in rows
        ],
        [
            {"check": c.check, "expected": c.expected, "measured": c.measured, "ok": c.ok}
            for c in checks
        ],
        keep=controls.yaml_lines(),
        controls={
            "n": depth,
            "angle": spec.angle.value,
            "seed": spec.seed,
            "constants": {name: number.value for name, number in spec.constants.items()},
        },
    )


def _overridden(text: str, controls: Controls) -> dict[str, Any]:
    """The spec's fields with the controls' angle and seed in place of its own."""
    fields = yaml.safe_load(text)
    if not isinstance(fields, dict):
        return {}
    if controls.angle is not None:
        fields["angle"] = controls.angle
    if controls.seed is not None:
        fields["seed"] = controls.seed
    known = fields.get("constants")
    for name, value in controls.constants:
        if isinstance(known, dict) and name in known:  # only the spec's own
            known[name] = value
    return fields
