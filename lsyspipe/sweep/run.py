"""Running a sweep: each variant's cost checked before any work, the variants measured in
worker processes (or on a Dask cluster), the rows written in the sweep's order.

``results.csv`` holds one row per variant: its values, each measure (a fit's r² and the
range of box sizes beside it), each expectation's value and verdict. Nothing that differs
from run to run is in it, so that two runs anywhere give the same bytes: the times and the
hosts go in ``timings.json``. ``variants.json`` keeps each finished row under a digest of
what made it (the variant's spec, the measures, lsyspipe's code), its thumbnail in
``thumbs/`` named by the digest: a run again reuses the rows whose digest is unchanged, and
an interrupted run keeps every row it finished.
"""

from __future__ import annotations

import base64
import csv
import hashlib
import io
import json
import math
import os
import socket
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import Advice, ExpansionLimitError, LsysError
from ..files import write_atomic
from ..limits import DEFAULT, Limits
from .model import Sweep, Variant

__all__ = ["Outcome", "cost", "measured", "rows_of", "run"]

#: The fields of a row after the variant's values, for each measure that has them.
FIT_FIELDS = {"box_dimension": ("r2", "smallest", "largest")}
#: Pixels of a variant's thumbnail on the contact sheet.
THUMBNAIL = 120


@dataclass(frozen=True)
class Outcome:
    """A finished sweep: its rows in order, how many were reused, which variants fail an
    expectation, the folder written, and what each variant measured (its thumbnail too)."""

    rows: list[dict[str, Any]]
    reused: int
    failed: list[int]
    folder: Path
    found: dict[int, dict[str, Any]]


def cost(sweep: Sweep, variants: list[Variant], *, limits: Limits = DEFAULT) -> int:
    """The symbols all the variants' words come to, each variant's refused before any work
    where it is over the limits (saying which variant), and the total over
    ``max_sweep_symbols``."""
    from ..drawing import drawer

    total = 0
    for variant in variants:
        try:
            spec = _spec(sweep.spec_of(variant), str(sweep.spec_file))
            total += drawer.plan(spec, limits=limits, ahead=0).symbols
        except LsysError as error:  # the same refusal, saying which variant
            error.message = f"{sweep.name}: variant {_shown(variant)}: {error.message}"
            raise
    if total > limits.max_sweep_symbols:
        raise ExpansionLimitError(
            f"{sweep.name}: its {len(variants):,} variants come to {total:,} symbols, over "
            f"the budget of {limits.max_sweep_symbols:,}",
            predicted=total,
            budget=limits.max_sweep_symbols,
            advice=Advice(
                raised=("max_sweep_symbols",), other="vary fewer values or at a lower depth"
            ),
        )
    return total


def _spec(fields: dict[str, Any], file: str) -> Any:
    """The spec of a variant's fields, checked as its file is (``file`` names it)."""
    import yaml

    from ..spec import loads

    return loads(yaml.safe_dump(fields, sort_keys=False, allow_unicode=True), file=file)


def _shown(variant: Variant) -> str:
    return ", ".join(f"{k} = {v:g}" for k, v in variant.values.items())


def measured(
    fields: dict[str, Any], file: str, measures: tuple[str, ...], limits: Limits
) -> dict[str, Any]:
    """What one variant measures (run in a worker: from the spec's fields, plain data in
    and out), and its thumbnail (a PNG, base64)."""
    from ..drawing import drawer
    from ..measurement import measure, predict
    from ..pictures.render import png_drawing

    spec = _spec(fields, file)
    depth = spec.iterations
    planned = drawer.plan(spec, depth, limits=limits)
    symbols, geometry = drawer.drawing(planned)
    found: dict[str, Any] = {"symbols": symbols, "segments": geometry.segment_count}
    found["length"] = geometry.length()
    bounds = geometry.bounds()
    found["width"] = bounds.width if bounds else 0.0
    found["height"] = bounds.height if bounds else 0.0
    found["closed"] = measure.is_closed(geometry)
    found["area"] = measure.area(geometry)
    if "length_ratio" in measures:
        rows = measure.measure(spec, depth, limits=limits)
        found["length_ratio"] = rows[-1].length_ratio
    if "similarity_dimension" in measures:
        found["similarity_dimension"] = predict.similarity_dimension(spec).value
    if "box_dimension" in measures:
        fit = measure.spec_box_dimension(spec, geometry)
        found["box_dimension"] = None if fit is None else fit.value
        found["box_dimension_r2"] = None if fit is None else fit.r_squared
        found["box_dimension_smallest"] = None if fit is None else fit.smallest
        found["box_dimension_largest"] = None if fit is None else fit.largest
    thumbnail = png_drawing(geometry, spec.style.at(THUMBNAIL), spec.empty_note)
    found["thumbnail"] = base64.b64encode(thumbnail).decode("ascii")
    return found


def batch(tasks: list[tuple[dict[str, Any], str, tuple[str, ...], Limits]]) -> list[Any]:
    """:func:`measured` of each task of a batch (a cluster's unit of work), with the host
    and the seconds each took."""
    done = []
    for fields, file, measures, limits in tasks:
        start = time.perf_counter()
        try:
            found: Any = measured(fields, file, measures, limits)
        except LsysError as error:
            found = {"error": str(error)}
        done.append((found, socket.gethostname(), time.perf_counter() - start))
    return done


def digest(sweep: Sweep, variant: Variant) -> str:
    """What the row of ``variant`` is made from: its spec, the measures, lsyspipe's code."""
    from ..gallery.digests import code_digest

    made_from = {"spec": sweep.spec_of(variant), "measures": sweep.measures, "code": code_digest()}
    return hashlib.sha256(json.dumps(made_from, sort_keys=True).encode()).hexdigest()


def run(
    sweep: Sweep,
    out: Path,
    *,
    jobs: int | None = None,
    dask: str | None = None,
    limits: Limits = DEFAULT,
    progress: Callable[[int, int, Variant, bool], None] | None = None,
    timed: bool = True,
) -> Outcome:
    """Measure every variant of ``sweep`` into ``out/NAME`` (rows reused where unchanged),
    locally in ``jobs`` worker processes or on the Dask scheduler at ``dask`` (``local``:
    a cluster of ``jobs`` workers on this machine); interrupted, it writes the rows it has
    finished before it stops. Without ``timed`` no ``timings.json`` is written (a
    gallery holds only what is the same on every run)."""
    variants = sweep.variants()
    cost(sweep, variants, limits=limits)
    folder = out / sweep.name
    kept = _kept(folder / "variants.json")
    digests = [digest(sweep, v) for v in variants]
    found: dict[int, dict[str, Any]] = {}
    timings: dict[int, tuple[str, float]] = {}
    for v, d in zip(variants, digests, strict=True):
        thumbnail = kept.get(d, {}).get("thumbnail")
        if d in kept and (not thumbnail or (folder / "thumbs" / str(thumbnail)).is_file()):
            found[v.index] = kept[d]
    reused = len(found)
    todo = [v for v in variants if v.index not in found]
    tasks = [(sweep.spec_of(v), str(sweep.spec_file), sweep.measures, limits) for v in todo]
    runner = _on_dask(dask, jobs) if dask else _locally(jobs)
    try:
        for k, (result, host, seconds) in runner(tasks) if tasks else ():  # none: no cluster
            variant = todo[k]
            found[variant.index] = _thumbnail_kept(folder, digests[variant.index], result)
            timings[variant.index] = (host, seconds)
            if progress:
                progress(len(found), len(variants), variant, "error" not in result)
    finally:
        _write(sweep, folder, variants, digests, found, timings if timed else None)
    rows = rows_of(sweep, variants, found)
    failed = [row["variant"] for row in rows if not row["ok"]]
    return Outcome(rows, reused, failed, folder, found)


def _thumbnail_kept(folder: Path, digest: str, result: dict[str, Any]) -> dict[str, Any]:
    """``result`` with its thumbnail written to ``thumbs/`` (named by the variant's digest,
    so that a row reused keeps its own) and named in its place."""
    data = result.get("thumbnail")
    if not data:
        return result
    name = f"{digest[:16]}.png"
    write_atomic(folder / "thumbs" / name, base64.b64decode(data))
    return {**result, "thumbnail": name}


def _kept(path: Path) -> dict[str, dict[str, Any]]:
    """The rows a run before finished, by digest (none where there is no readable file)."""
    try:
        data = json.loads(path.read_text("utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def _locally(jobs: int | None) -> Callable[[list[Any]], Iterator[tuple[int, Any]]]:
    def runner(tasks: list[Any]) -> Iterator[tuple[int, Any]]:
        from ..gallery import workers

        count = max(1, min(jobs or os.cpu_count() or 1, len(tasks)))
        for index, outcome in workers.run_isolated(_one, [(t,) for t in tasks], count):
            if isinstance(outcome, workers.Failure):
                yield index, ({"error": outcome.reason}, socket.gethostname(), 0.0)
            else:
                yield index, outcome

    return runner


def _one(task: Any) -> Any:
    """A worker's task: one variant."""
    return batch([task])[0]


def _on_dask(address: str, jobs: int | None) -> Callable[[list[Any]], Iterator[tuple[int, Any]]]:
    def runner(tasks: list[Any]) -> Iterator[tuple[int, Any]]:
        from . import cluster

        yield from cluster.run(address, jobs, tasks, batch)

    return runner


def rows_of(
    sweep: Sweep, variants: list[Variant], found: dict[int, dict[str, Any]]
) -> list[dict[str, Any]]:
    """The rows of the variants measured (in the sweep's order), each with its verdicts."""
    from fractions import Fraction

    rows = []
    for variant in variants:
        if variant.index not in found:
            continue
        result = found[variant.index]
        row: dict[str, Any] = {"variant": variant.index, **variant.values}
        for name in sweep.measures:
            row[name] = result.get(name)
            for extra in FIT_FIELDS.get(name, ()):
                row[f"{name}_{extra}"] = result.get(f"{name}_{extra}")
        ok = "error" not in result
        for expectation in sweep.expect:
            exact = {k: Fraction(v) if isinstance(v, int) else v for k, v in variant.values.items()}
            expected = float(expectation.expression.evaluate(**exact))
            holds = expectation.holds(expected, result.get(expectation.measure))
            row[f"{expectation.measure}_expected"] = expected
            row[f"{expectation.measure}_ok"] = holds
            ok = ok and holds
        row["error"] = result.get("error", "")
        row["ok"] = ok
        rows.append(row)
    return rows


def _write(
    sweep: Sweep,
    folder: Path,
    variants: list[Variant],
    digests: list[str],
    found: dict[int, dict[str, Any]],
    timings: dict[int, tuple[str, float]] | None,
) -> None:
    """results.csv, variants.json (the rows by digest) and timings.json (where there are
    ``timings``), of what is found."""
    rows = rows_of(sweep, variants, found)
    write_atomic(folder / "results.csv", csv_text(rows))
    kept = {digests[i]: found[i] for i in sorted(found) if "error" not in found[i]}
    write_atomic(folder / "variants.json", json.dumps(kept, sort_keys=True, indent=0) + "\n")
    thumbnails = {row.get("thumbnail") for row in found.values()}
    for stale in (folder / "thumbs").glob("*.png"):  # of variants no longer swept
        if stale.name not in thumbnails:
            stale.unlink()
    if timings is None:
        return
    shown = {str(i): {"host": h, "seconds": round(s, 4)} for i, (h, s) in sorted(timings.items())}
    write_atomic(folder / "timings.json", json.dumps(shown, indent=1) + "\n")


def csv_text(rows: Iterable[dict[str, Any]]) -> str:
    """The rows as CSV: numbers to 10 significant digits (the same bytes from machines
    whose floats differ in their last bits), true and false, empty for none."""
    rows = list(rows)
    out = io.StringIO()
    if not rows:
        return ""
    fields = list(rows[0])
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(fields)
    for row in rows:
        writer.writerow([_cell(row.get(f)) for f in fields])
    return out.getvalue()


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if math.isnan(value) else f"{value:.10g}"
    return str(value)
