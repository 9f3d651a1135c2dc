"""One spec's entry in a gallery: its files and its metrics, made in a worker process.

What an entry holds is the pictures (the drawing at the spec's depth, the strip of its
iterations, the plot of its length growth and divider measurement, the animation of its
growth) and ``metrics.json``, which holds everything the page shows of it; without
``extras`` (a check's build) only what the check compares is made.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import LsysError
from ..files import write_atomic
from ..limits import DEFAULT, Limits
from ..spec import loads
from ..spec.model import Spec

if TYPE_CHECKING:
    from ..drawing import drawer
    from ..drawing.geometry import Geometry
    from ..measurement import measure
    from ..pictures import chart

__all__ = [
    "GROWTH_SIZE",
    "IMAGE_SIZE",
    "STRIP_DEPTH",
    "STRIP_PANEL",
    "Entry",
    "Task",
    "plot",
    "render_one",
    "render_spec",
    "strip_depths",
]

#: Longest side of the gallery's pictures, in pixels: enough for the page, small in git.
IMAGE_SIZE = 480


STRIP_PANEL = 150


#: The strip shows at most STRIP_DEPTH + 1 iterations, from 0 to the spec's (strip_depths).
STRIP_DEPTH = 5


#: Longest side of a card's animation of the iterations, in pixels.
GROWTH_SIZE = 240


@dataclass(frozen=True)
class Entry:
    """What one spec gave: its metrics (with the verdict of its ``expect`` checks), or the
    error that stopped it."""

    name: str
    file: str
    metrics: dict[str, Any] | None = None
    error: str = ""
    compared: Any = None  # what ``build``'s ``compare`` found of its fresh files

    @property
    def rendered(self) -> bool:
        """Whether the spec rendered (its checks may still fail)."""
        return self.metrics is not None

    @property
    def failed_checks(self) -> tuple[dict[str, Any], ...]:
        """The checks of its ``expect`` block that the spec fails."""
        return tuple(c for c in (self.metrics or {}).get("checks", ()) if not c["ok"])

    @property
    def ok(self) -> bool:
        """Whether the spec rendered and meets every check of its ``expect`` block."""
        return self.rendered and not self.failed_checks

    @property
    def problem(self) -> str:
        """Why the entry failed, in one paragraph (empty where it did not)."""
        if not self.rendered:
            return self.error
        return "; ".join(
            f"{c['check']} fails (expected {c['expected']}, measured {c['measured']})"
            for c in self.failed_checks
        )

    @property
    def status(self) -> str:
        """``ok``, ``FAIL: checks closed, area_ratio`` or ``FAIL: did not render``."""
        if self.ok:
            return "ok"
        if not self.rendered:
            return "FAIL: did not render"
        return "FAIL: checks " + ", ".join(c["check"] for c in self.failed_checks)


@dataclass(frozen=True)
class Task:
    """What every spec of a build is made with: the limits; whether the files that no
    check compares are made too (``extras``: the SVG, the plot, the animation); and the
    comparison a check runs in the worker on a spec's fresh files (``compare(folder)``,
    whose result is the entry's ``compared``)."""

    limits: Limits = DEFAULT
    extras: bool = True
    compare: Callable[[Path], Any] | None = None


def render_one(file: str, text: str, staging: str, task: Task) -> Entry:
    """Worker: everything the gallery shows of one spec, from the ``text`` its caller
    loaded it from, made as ``task`` says. Runs in a pool process."""
    try:
        spec = loads(text, file=file, stem=Path(file).stem, schema_checked=True)
    except LsysError as error:  # its caller loaded it: this would be a bug
        return Entry(Path(file).stem, file, error=str(error))
    folder = Path(staging) / spec.name
    try:
        metrics = render_spec(spec, folder, task.limits, task.extras)
    except LsysError as error:
        return Entry(spec.name, file, error=str(error))
    compared = task.compare(folder) if task.compare else None
    return Entry(spec.name, file, metrics, compared=compared)


def render_spec(spec: Spec, folder: Path, limits: Limits, extras: bool = True) -> dict[str, Any]:
    """Every file of one spec's entry (the SVG, the plot and the animation only with
    ``extras``); its metrics, which hold everything the page shows of it."""
    from ..drawing import drawer
    from ..measurement import measure
    from ..pictures.render import png_drawing, svg_document
    from ..pictures.strip import png_strip

    depth = spec.iterations
    drawn = list(drawer.drawings(drawer.plan(spec, limits=limits, ahead=1)))
    drawings = [geometry for _, geometry in drawn]
    drawing = drawings[depth]
    style = spec.style.at(IMAGE_SIZE)
    note = spec.empty_note
    if extras:
        title = f"{spec.display_title}, n = {depth}"
        write_atomic(folder / f"{spec.name}.svg", svg_document(drawing, style, title, note))
    write_atomic(folder / f"{spec.name}.png", png_drawing(drawing, style, note))
    shown = strip_depths(depth)
    strip = png_strip(
        [drawings[n] for n in shown], replace(style, size=STRIP_PANEL), [f"n = {n}" for n in shown]
    )
    write_atomic(folder / f"{spec.name}-strip.png", strip)
    rows = measure.measure_drawings(spec, [symbols for symbols, _ in drawn], drawings)
    metrics = _metrics(spec, rows, drawing, drawer.Drawn(spec, limits, drawn))
    metrics["words"] = _words(spec, [symbols for symbols, _ in drawn]) if drawing.is_empty else None
    if extras:
        from ..pictures import animate

        metrics["plotting"] = _plotting(spec, drawing, limits)

        write_atomic(folder / f"{spec.name}-plot.png", plot(spec, rows, metrics))
        grown = drawings[: min(depth, DEFAULT.max_frames - 1) + 1]
        growth = animate.growth_gif(spec, grown, GROWTH_SIZE)
        write_atomic(folder / f"{spec.name}-growth.gif", growth)
    write_atomic(folder / "metrics.json", json.dumps(metrics, indent=2) + "\n")
    return metrics


#: The words of a system that draws nothing, shown on its card: their first characters.
WORD_CHARACTERS = 96


def _words(spec: Spec, lengths: Sequence[int]) -> list[dict[str, Any]]:
    """What a card shows of a system that draws nothing (Lindenmayer's algae): its word at
    each iteration of the strip, the first :data:`WORD_CHARACTERS` of it, and its length
    (``lengths``, by iteration, at least to the spec's iterations); a word of over a
    million symbols is not made to be shown."""
    from ..rewriting.rewrite import expand

    shown = []
    for n in strip_depths(spec.iterations):
        if lengths[n] > 1_000_000:
            break
        word = expand(spec, n)
        text = word.decode("ascii") if isinstance(word, bytes) else word.text()
        cut = text[:WORD_CHARACTERS] + ("…" if len(text) > WORD_CHARACTERS else "")
        shown.append({"n": n, "symbols": lengths[n], "text": cut})
    return shown


def _plotting(spec: Spec, drawing: Geometry, limits: Limits) -> dict[str, Any] | None:
    """What plotting the drawing on A4 takes, as ``lsyspipe plot`` would (greedy order):
    its strokes, pen-up travel (the turtle's order's beside it) and minutes; None where
    vpype is not installed, and the refusal where the plot is over the limits."""
    from . import digests

    made_by = digests.plotter_version()
    if made_by is None:
        return None
    from ..exchange import plotter

    try:
        doc = plotter.plotted(
            spec, spec.iterations, drawing, plotter.page(), "greedy", limits=limits
        )
    except LsysError as error:
        return {"refused": str(error), "vpype": made_by}
    figures = doc.property(plotter.FIGURES)
    return {
        "vpype": made_by,
        "strokes": figures.strokes,
        "pen_down_mm": round(figures.pen_down),
        "pen_up_mm": round(figures.pen_up),
        "pen_up_unsorted_mm": round(figures.pen_up_unsorted),
        "minutes": round(figures.seconds / 60, 1),
        "speed": figures.speed,
    }


def strip_depths(depth: int) -> list[int]:
    """The iterations a strip of a spec drawn to ``depth`` shows: 0 .. ``depth``, evenly
    spaced where there are more than :data:`STRIP_DEPTH` of them, so the strip spans them.

    >>> strip_depths(3), strip_depths(30)
    ([0, 1, 2, 3], [0, 6, 12, 18, 24, 30])
    """
    if depth <= STRIP_DEPTH:
        return list(range(depth + 1))
    return [(k * depth + STRIP_DEPTH // 2) // STRIP_DEPTH for k in range(STRIP_DEPTH + 1)]


def _metrics(
    spec: Spec, rows: list[measure.Row], drawing: Geometry, drawn: drawer.Drawn
) -> dict[str, Any]:
    from ..drawing.geometry import fingerprint
    from ..measurement import measure, predict, verify

    similarity = predict.similarity_dimension(spec)
    # The box dimension at the depth the spec states for it (deep enough to measure),
    # else at the drawing's.
    box_depth, box = verify.stated_box_fit(spec, drawn) or (
        spec.iterations,
        measure.spec_box_dimension(spec, drawing),
    )
    divider = measure.divider_lengths(drawing)
    divider_fit = measure.divider_dimension(drawing, divider)  # the walk made once
    checks = verify.verify(spec, limits=drawn.limits, drawn=drawn)
    bounds = drawing.bounds()
    return {
        "name": spec.name,
        "title": spec.display_title,
        "iterations": spec.iterations,
        "summary": {
            "description": spec.description,
            "axiom": spec.axiom_word.text() if spec.parametric and spec.axiom_word else spec.axiom,
            "rules": _rules(spec),
            "prediction": predict.predictions(spec).reason or None,
        },
        "fingerprint": fingerprint(drawing),
        "segments": drawing.segment_count,
        "leaves": int(drawing.leaves.shape[0]),
        "bounds": None if bounds is None else [bounds.xmin, bounds.ymin, bounds.xmax, bounds.ymax],
        "rows": [row.as_json() for row in rows],
        "similarity_dimension": similarity.value,
        "similarity_dimension_reason": similarity.reason or None,
        "box_dimension": None if box is None else box.value,
        "box_dimension_r_squared": None if box is None else box.r_squared,
        "box_dimension_caveat": None if box is None else box.caveat or None,
        "box_dimension_iterations": box_depth,
        "divider_dimension": None if divider_fit is None else divider_fit.value,
        "divider_dimension_r_squared": None if divider_fit is None else divider_fit.r_squared,
        "divider_dimension_caveat": None if divider_fit is None else divider_fit.caveat or None,
        "divider": None
        if divider is None
        else {"rulers": divider[0].tolist(), "lengths": divider[1].tolist()},
        "expected": {
            "length_ratio": _stated(spec.expect.length_ratio),
            "similarity_dimension": _stated(spec.expect.similarity_dimension),
            "box_dimension": _stated(spec.expect.box_dimension.value)
            if spec.expect.box_dimension
            else None,
            "closed": spec.expect.closed,
        },
        "checks": [
            {"check": c.check, "expected": c.expected, "measured": c.measured, "ok": c.ok}
            for c in checks
        ],
    }


def _rules(spec: Spec) -> dict[str, str]:
    """Each rule as the page shows it: its successors, an empty one as ε, each choice of a
    stochastic rule with its probability."""
    if spec.general:
        rules = [(p.key, p.successor_texts(), p.weights) for p in spec.productions]
    else:
        rules = [(s, list(r.successors), r.weights) for s, r in spec.rules.items()]
    shown = {}
    for key, successors, weights in rules:
        texts = [successor or "ε" for successor in successors]
        if len(texts) > 1:
            total = sum(weights)
            texts = [f"{t} ({w / total:.3g})" for t, w in zip(texts, weights, strict=True)]
        shown[key] = " | ".join(texts)
    return shown


def _stated(number: Any) -> dict[str, Any] | None:
    return None if number is None else {"text": number.text, "value": number.value}


def plot(spec: Spec, rows: list[measure.Row], metrics: dict[str, Any]) -> bytes:
    """Two log-log panels: drawn length against step size over the iterations (against the
    iteration where the step stays the same), and the divider's measured length against its
    ruler at the default depth; each with its fitted line and, where the growth matrix gives
    a similarity dimension D, the slope 1 - D it predicts."""
    from ..pictures import chart

    similarity = metrics["similarity_dimension"]
    lengths = _lengths_panel(spec, rows, similarity)
    if metrics["divider"] is None:  # not one connected path: no divider panel at all
        return chart.png(lengths)
    return chart.png(lengths, _divider_panel(spec, metrics, similarity))


def _lengths_panel(spec: Spec, rows: list[measure.Row], similarity: float | None) -> chart.Panel:
    """Drawn length over the iterations: against the step where it shrinks, with the slope
    1 - D through the last point; else against n."""
    from ..pictures import chart

    drawn = [row for row in rows if row.length > 0]
    steps = [spec.step_at(row.n) for row in drawn]
    lengths = [row.length for row in drawn]
    title = "length over the iterations"
    if len(drawn) < 2:
        return chart.Panel(title, note="nothing drawn")
    if len(set(steps)) == 1:  # one step at every depth: the length against the depth
        series = [chart.Series([row.n for row in drawn], lengths, color=spec.style.stroke)]
        return chart.Panel(title, "iteration n", "drawn length", series, log_x=False)
    series = [chart.Series(steps, lengths, color=spec.style.stroke, label="drawn")]
    if similarity is not None:
        slope = 1 - similarity
        line = [lengths[-1] * (step / steps[-1]) ** slope for step in steps]
        label = f"slope 1 - D = {slope:.3f}"
        series.append(chart.Series(steps, line, "dotted", "#c1121f", label))
    return chart.Panel(title, "step length", "drawn length", series, invert_x=True)


def _divider_panel(spec: Spec, metrics: dict[str, Any], similarity: float | None) -> chart.Panel:
    """The divider's lengths against its rulers, finer rulers to the right (as the lengths
    panel's finer steps are); where the method applies, the fitted line and the slope
    1 - D, else the points only and why."""
    import numpy as np

    from ..pictures import chart

    divider = metrics["divider"]
    rulers, lengths = np.asarray(divider["rulers"]), np.asarray(divider["lengths"])
    measured = chart.Series(
        rulers.tolist(), lengths.tolist(), "points", spec.style.stroke, "measured"
    )
    caveat = metrics["divider_dimension_caveat"]
    if caveat:
        title = "divider: D does not apply"
        return chart.Panel(title, "ruler", "measured length", [measured], invert_x=True)
    fitted = metrics["divider_dimension"]
    slope, intercept = np.polyfit(np.log(rulers), np.log(lengths), 1)
    label = f"fit: D = {fitted:.3f}, r² = {metrics['divider_dimension_r_squared']:.2f}"
    fit = np.exp(intercept) * rulers**slope
    series = [measured, chart.Series(rulers.tolist(), fit.tolist(), "dashed", "#457b9d", label)]
    if similarity is not None:
        middle = len(rulers) // 2
        line = lengths[middle] * (rulers / rulers[middle]) ** (1 - similarity)
        label = f"D = {similarity:.3f} predicted"
        series.append(chart.Series(rulers.tolist(), line.tolist(), "dotted", "#c1121f", label))
    title = f"divider: D = {fitted:.3f}"
    return chart.Panel(title, "ruler", "measured length", series, invert_x=True)
