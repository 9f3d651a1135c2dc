"""A sweep's page: a plot of each measure against each varied name (the expected curve and
its tolerance band drawn over the measured points), a contact sheet of every variant's
thumbnail with its values, and ``index.html`` tying them together."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import shutil
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from ..errors import LsysError
from ..files import read_input, write_atomic
from ..gallery.layout import FAMILIES
from ..gallery.page import Family
from ..limits import DEFAULT, Limits
from . import run
from .model import Sweep, load_sweep

__all__ = ["into_gallery", "write_report"]


def into_gallery(
    files: Sequence[Path],
    folder: Path,
    previous: Path | None,
    *,
    jobs: int | None = None,
    limits: Limits = DEFAULT,
    progress: Callable[[Family, int, int], None] | None = None,
) -> list[Family]:
    """The sweeps of ``files`` run into the gallery being built in ``folder``
    (``sweeps/NAME/``: its rows, plots and page, no timings); what the gallery's page links.
    A sweep whose page in the ``previous`` gallery was made from the same inputs (its file,
    its variants' digests, the limits, the toolchain) keeps that page; any other reuses the
    rows of the previous run whose variant is unchanged."""
    recorded = _recorded(previous) if previous is not None else {}
    families = []
    for done, file in enumerate(files, start=1):
        sweep = load_sweep(file)
        target = folder / FAMILIES / sweep.name
        made_from = _made_from(file, sweep, limits)
        before = None if previous is None else previous / FAMILIES / sweep.name
        family = None
        if before is not None and recorded.get(sweep.name, {}).get("made_from") == made_from:
            family = _kept(before, target, sweep, recorded[sweep.name])
        if family is None:
            if before is not None:
                _carry(before, target)
            outcome = run.run(sweep, folder / FAMILIES, jobs=jobs, limits=limits, timed=False)
            write_report(sweep, outcome.folder, outcome.rows, outcome.found, "../../index.html")
            failed = tuple(outcome.failed)
            family = Family(sweep.name, sweep.title, len(outcome.rows), failed, made_from)
        families.append(family)
        if progress:
            progress(family, done, len(files))
    return families


def _made_from(file: Path, sweep: Sweep, limits: Limits) -> str:
    """A digest of what a sweep's page in a gallery is made from: the sweep's file, each
    variant's digest (its spec, the measures, lsyspipe's code), the limits and the
    toolchain."""
    from ..gallery import digests

    made_from = {
        "sweep": hashlib.sha256(file.read_bytes()).hexdigest(),
        "variants": [run.digest(sweep, v) for v in sweep.variants()],
        "limits": dataclasses.asdict(limits),
        "toolchain": digests.toolchain(),
    }
    return hashlib.sha256(json.dumps(made_from, sort_keys=True).encode()).hexdigest()


def _recorded(gallery: Path) -> dict[str, dict[str, Any]]:
    """What a gallery's manifest says of each sweep's page (nothing where it says nothing
    readable)."""
    from ..gallery.layout import MANIFEST, MAX_KEPT_FILE

    try:
        manifest = json.loads(read_input(gallery / MANIFEST, MAX_KEPT_FILE, "manifest"))
    except (LsysError, ValueError, UnicodeDecodeError):
        return {}
    pages = manifest.get(FAMILIES) if isinstance(manifest, dict) else None
    if not isinstance(pages, dict):
        return {}
    return {k: v for k, v in pages.items() if isinstance(v, dict)}


def _kept(before: Path, target: Path, sweep: Sweep, recorded: dict[str, Any]) -> Family | None:
    """The previous gallery's page of ``sweep``, copied whole into ``target`` (regular
    files only), and what the gallery's page says of it; None where it is not all there."""
    variants, failed = recorded.get("variants"), recorded.get("failed")
    if not isinstance(variants, int) or not isinstance(failed, list):
        return None
    if not all(isinstance(i, int) for i in failed):
        return None
    if not all(_regular(before / name) for name in ("index.html", "variants.json")):
        return None
    try:
        for folder in (before, before / "thumbs"):
            if not folder.is_dir() or folder.is_symlink():
                continue
            for path in folder.iterdir():
                if _regular(path):
                    destination = target / path.relative_to(before)
                    destination.parent.mkdir(parents=True, exist_ok=True)
                    shutil.copyfile(path, destination)
    except OSError:
        shutil.rmtree(target, ignore_errors=True)
        return None
    return Family(sweep.name, sweep.title, variants, tuple(failed), recorded["made_from"])


def _regular(path: Path) -> bool:
    return path.is_file() and not path.is_symlink()


def _carry(before: Path, target: Path) -> None:
    """The rows and thumbnails of a sweep's run in a previous gallery, copied for its run
    in the new one to reuse (what is not a regular file is left behind)."""
    kept = [before / "variants.json", *sorted((before / "thumbs").glob("*.png"))]
    for path in kept:
        if _regular(path):
            destination = target / path.relative_to(before)
            destination.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(path, destination)


def write_report(
    sweep: Sweep,
    folder: Path,
    rows: list[dict[str, Any]],
    found: dict[int, dict[str, Any]],
    gallery: str | None = None,
) -> Path:
    """The page of ``sweep`` in ``folder``: its plots, thumbnails and ``index.html``, which
    links back to the ``gallery`` page (relative to it) where it is one of a gallery's."""
    from jinja2 import Environment, PackageLoader, select_autoescape

    plots = []
    for measure in sweep.measures:
        if measure == "closed":
            continue
        for name in sweep.vary:
            file = f"{measure}-by-{name}.png"
            write_atomic(folder / file, _plot(sweep, rows, measure, name))
            plots.append((measure, name, file))
    pages = Environment(loader=PackageLoader("lsyspipe"), autoescape=select_autoescape())
    html = pages.get_template("sweep.html").render(
        sweep=sweep,
        rows=rows,
        plots=plots,
        names=list(sweep.vary),
        failed=[r for r in rows if not r["ok"]],
        thumbnails={index: result.get("thumbnail") for index, result in found.items()},
        gallery=gallery,
    )
    return write_atomic(folder / "index.html", html)


def _plot(sweep: Sweep, rows: list[dict[str, Any]], measure: str, name: str) -> bytes:
    """``measure`` against ``name``: the points measured, the expected curve and band."""
    from ..pictures import chart

    shown = sorted((r[name], r[measure]) for r in rows if isinstance(r.get(measure), (int, float)))
    series = [
        chart.Series([x for x, _ in shown], [y for _, y in shown], "points", "#1d3557", "measured")
    ]
    expectation = next((e for e in sweep.expect if e.measure == measure), None)
    if expectation is not None and len(sweep.vary) == 1:
        curve = sorted((r[name], r[f"{measure}_expected"]) for r in rows)
        xs, ys = [x for x, _ in curve], [y for _, y in curve]
        series.append(chart.Series(xs, ys, "line", "#c1121f", "expected"))
        if expectation.tolerance:
            tol = expectation.tolerance
            series.append(
                chart.Series(xs, [y + tol for y in ys], "dashed", "#e5989b", f"± {tol:g}")
            )
            series.append(chart.Series(xs, [y - tol for y in ys], "dashed", "#e5989b"))
    if not shown:
        return chart.png(chart.Panel(f"{measure} by {name}", note="nothing measured"))
    panel = chart.Panel(f"{measure} by {name}", name, measure, series, log_x=False, log_y=False)
    return chart.png(panel)
