"""A sweep's page: a plot of each measure against each varied name (the expected curve and
its tolerance band drawn over the measured points), a contact sheet of every variant's
thumbnail with its values, and ``index.html`` tying them together."""

from __future__ import annotations

import base64
from pathlib import Path
from typing import Any

from ..files import write_atomic
from .model import Sweep

__all__ = ["write_report"]


def write_report(
    sweep: Sweep, folder: Path, rows: list[dict[str, Any]], found: dict[int, dict[str, Any]]
) -> Path:
    """The page of ``sweep`` in ``folder``: its plots, thumbnails and ``index.html``."""
    from jinja2 import Environment, PackageLoader, select_autoescape

    plots = []
    for measure in sweep.measures:
        if measure == "closed":
            continue
        for name in sweep.vary:
            file = f"{measure}-by-{name}.png"
            write_atomic(folder / file, _plot(sweep, rows, measure, name))
            plots.append((measure, name, file))
    for index, result in found.items():
        if result.get("thumbnail"):
            write_atomic(folder / "thumbs" / f"{index}.png", base64.b64decode(result["thumbnail"]))
    pages = Environment(loader=PackageLoader("lsyspipe"), autoescape=select_autoescape())
    html = pages.get_template("sweep.html").render(
        sweep=sweep,
        rows=rows,
        plots=plots,
        names=list(sweep.vary),
        failed=[r for r in rows if not r["ok"]],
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
