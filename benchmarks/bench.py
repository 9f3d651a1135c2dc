"""lsyspipe's benchmarks: each stage against a plain baseline, in one run, as one table.

For every case (a bundled spec at a depth) it times lsyspipe's expansion, interpretation,
length measurement, SVG writing and PNG rendering, and the same work done the plain way by
the baselines kept here: the character loop (``next += rules.get(c, c)``), a Python turtle
loop, a Python sum of segment lengths, an SVG of one ``<line>`` per segment, and
``cairosvg.svg2png`` of that SVG. If ``node`` and ``npm`` are on the machine it also times
the npm package ``lindenmayer`` expanding the same words, installed into a temporary folder.

Times are medians of several runs (one for a run that takes seconds), lsyspipe's and the
baseline's taken in turn so that the machine's slow spells fall on both; peak memory is how far
a run of lsyspipe's own raises the process's resident memory over what it held before (the
kernel's high-water mark, reset before the run: Linux). The machine is noisy: read the
ratios, not the seconds.

    python benchmarks/bench.py [--quick] [--json PATH] [--only NAME ...] [--repeat N]

``tox -e bench`` runs it and writes the table as JSON too. The checks at the end compare the
ratios with the project's targets; they inform, they do not fail the run.
"""

from __future__ import annotations

import argparse
import compileall
import json
import math
import os
import platform
import random
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from lsyspipe import pipeline
from lsyspipe.drawing import compose, turtle
from lsyspipe.gallery import regress
from lsyspipe.limits import Limits
from lsyspipe.pictures import render
from lsyspipe.rewriting import rewrite
from lsyspipe.spec.actions import actions_for
from lsyspipe.spec.model import Spec, Style

ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"

CASES = [
    ("koch-curve", 11),
    ("koch-curve", 13),
    ("heighway-dragon", 20),
    ("heighway-dragon", 22),
    ("fractal-plant", 8),
    ("fractal-plant", 10),
    ("binary-tree", 14),
    ("stochastic-plant", 11),
]
#: Parametric words, drawn by the pen: (spec, n).
PARAMETRIC_CASES = [("monopodial-tree", 30), ("row-of-trees", 8)]
QUICK_PARAMETRIC_CASES = [("monopodial-tree", 12), ("row-of-trees", 3)]
QUICK_CASES = [
    ("koch-curve", 4),
    ("heighway-dragon", 8),
    ("fractal-plant", 4),
    ("binary-tree", 6),
    ("stochastic-plant", 4),
]
#: The PNGs are this many pixels on their longer side.
PNG_SIZE = 2048
#: Beyond these the baselines would take minutes and gigabytes; they are not run.
BASELINE_TURTLE_SYMBOLS = 20_000_000
BASELINE_IMAGE_SEGMENTS = 1_100_000
#: A baseline run longer than this many seconds is not repeated.
SLOW = 5.0
#: (stage, spec, n, the least ratio): the project's performance targets.
TARGETS = [
    ("expansion", "heighway-dragon", 22, 20.0),
    ("expansion", "koch-curve", 11, 20.0),
    ("expansion", "fractal-plant", 8, 20.0),
    ("expansion", "stochastic-plant", 11, 8.0),
    ("interpretation", "heighway-dragon", 22, 10.0),
    ("interpretation", "fractal-plant", 10, 5.0),
    ("drawing", "fractal-plant", 10, 5.0),
    ("png", "heighway-dragon", 20, 4.0),
    ("parametric drawing", "monopodial-tree", 30, 5.0),
    ("parametric drawing", "row-of-trees", 8, 5.0),
]
#: Of those, the ones whose ratio to lindenmayer has the target too (where node ran).
AGAINST_LINDENMAYER = {("expansion", "stochastic-plant", 11)}
LINDENMAYER = "lindenmayer@1.5.4"


@dataclass
class Row:
    """One stage of one case."""

    case: str
    stage: str
    seconds: float
    runs: int
    peak_mb: float | None = None
    baseline_seconds: float | None = None
    baseline_runs: int = 0
    lindenmayer_seconds: float | None = None
    note: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def ratio(self) -> float | None:
        if self.baseline_seconds is None or not self.seconds:
            return None
        return self.baseline_seconds / self.seconds


# --- The baselines: the plain way, one symbol or one segment at a time. -------------------


def char_loop(axiom: str, rules: dict[str, str], n: int) -> str:
    """Expansion as tutorials write it."""
    word = axiom
    for _ in range(n):
        following = ""
        for c in word:
            following += rules.get(c, c)
        word = following
    return word


def char_loop_stochastic(
    axiom: str, rules: dict[str, tuple[list[str], list[float]]], n: int, seed: int
) -> str:
    """Stochastic expansion as tutorials write it: ``random.choices`` per symbol."""
    generator = random.Random(seed)
    word = axiom
    for _ in range(n):
        following = ""
        for c in word:
            if c in rules:
                successors, weights = rules[c]
                following += generator.choices(successors, weights)[0]
            else:
                following += c
        word = following
    return word


def turtle_loop(
    word: str,
    actions: dict[str, list[tuple[str, float]]],
    angle: float,
    heading: float,
    step: float,
) -> tuple[list[tuple[float, float, float, float]], list[tuple[float, float]]]:
    """A Python turtle: one symbol, then one action, at a time; segments as tuples. The
    heading is kept in degrees, as turtle tutorials do, which also keeps it exact for
    whole-degree angles (in radians, millions of float additions drift)."""
    x = y = 0.0
    h = heading
    stack: list[tuple[float, float, float]] = []
    segments: list[tuple[float, float, float, float]] = []
    leaves: list[tuple[float, float]] = []
    for c in word:
        for kind, degrees in actions.get(c, ()):
            if kind == "draw":
                r = math.radians(h)
                nx, ny = x + step * math.cos(r), y + step * math.sin(r)
                segments.append((x, y, nx, ny))
                x, y = nx, ny
            elif kind == "move":
                r = math.radians(h)
                x, y = x + step * math.cos(r), y + step * math.sin(r)
            elif kind == "left":
                h += angle
            elif kind == "right":
                h -= angle
            elif kind == "reverse":
                h += 180.0
            elif kind == "turn":
                h += degrees
            elif kind == "push":
                stack.append((x, y, h))
            elif kind == "pop":
                x, y, h = stack.pop()
            elif kind == "leaf":
                leaves.append((x, y))
    return segments, leaves


def pen_loop(
    symbols: str,
    args: tuple[tuple[float, ...], ...],
    actions: dict[str, list[tuple[str, float]]],
    angle: float,
    heading: float,
    step: float,
    factor: float,
) -> tuple[list[tuple[float, ...]], list[list[tuple[float, float]]]]:
    """A Python turtle over a parametric word: one module, then one action, at a time, a
    module's first argument in place of an action's number (a step's length, a turn's
    degrees, a width), with the pen's width and colour, and ``{ . }`` polygons; segments
    (with their width and colour) as tuples."""
    x = y = 0.0
    h, width, color = heading, 1.0, 0
    stack: list[tuple[float, float, float, float, int]] = []
    segments: list[tuple[float, ...]] = []
    polygons: list[list[tuple[float, float]]] = []
    open_polygons: list[list[tuple[float, float]]] = []
    for c, values in zip(symbols, args, strict=True):
        arg = values[0] if values else None
        for kind, degrees in actions.get(c, ()):
            if kind == "draw" or kind == "move":
                length = step * (1.0 if arg is None else arg)
                r = math.radians(h)
                nx, ny = x + length * math.cos(r), y + length * math.sin(r)
                if kind == "draw":
                    segments.append((x, y, nx, ny, width, color))
                x, y = nx, ny
            elif kind == "left":
                h += angle if arg is None else arg
            elif kind == "right":
                h -= angle if arg is None else arg
            elif kind == "turn":
                h += degrees if arg is None else arg
            elif kind == "push":
                stack.append((x, y, h, width, color))
            elif kind == "pop":
                x, y, h, width, color = stack.pop()
            elif kind == "width":
                width = width * factor if arg is None else arg
            elif kind == "next_color":
                color += 1
            elif kind == "begin_polygon":
                open_polygons.append([])
            elif kind == "vertex" and open_polygons:
                open_polygons[-1].append((x, y))
            elif kind == "end_polygon" and open_polygons:
                polygons.append(open_polygons.pop())
    return segments, polygons


def length_loop(segments: list[tuple[float, float, float, float]]) -> float:
    return sum(math.hypot(x1 - x0, y1 - y0) for x0, y0, x1, y1 in segments)


def one_element_svg(segments: list[tuple[float, float, float, float]], style: Style) -> str:
    """An SVG of one ``<line>`` per segment, fitted like lsyspipe's."""
    xs = [v for s in segments for v in (s[0], s[2])]
    ys = [v for s in segments for v in (s[1], s[3])]
    xmin, xmax, ymin, ymax = min(xs), max(xs), min(ys), max(ys)
    margin = 0.02 * style.size + style.stroke_width + 1
    scale = (style.size - 2 * margin) / (max(xmax - xmin, ymax - ymin) or 1)
    width = math.ceil((xmax - xmin) * scale + 2 * margin)
    height = math.ceil((ymax - ymin) * scale + 2 * margin)
    lines = [
        f'<line x1="{(x0 - xmin) * scale + margin:.2f}" y1="{(ymax - y0) * scale + margin:.2f}" '
        f'x2="{(x1 - xmin) * scale + margin:.2f}" y2="{(ymax - y1) * scale + margin:.2f}"/>'
        for x0, y0, x1, y1 in segments
    ]
    return (
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}">'
        f'<rect width="100%" height="100%" fill="{style.background}"/>'
        f'<g stroke="{style.stroke}" stroke-width="{style.stroke_width}" '
        f'stroke-linecap="round">{"".join(lines)}</g></svg>'
    )


# --- Timing. --------------------------------------------------------------------------------


@dataclass
class Timing:
    seconds: float  # the median
    runs: int
    peak_mb: float | None  # of the first run
    result: Any


def timed(work: Callable[[], Any], repeat: int) -> Timing:
    """The median time of ``work`` over ``repeat`` runs (one if a run is slow), the peak
    memory of its first run, and its last result."""
    return paired(work, repeat)[0]


def paired(
    work: Callable[[], Any], repeat: int, baseline: Callable[[], Any] | None = None, runs: int = 0
) -> tuple[Timing, Timing | None]:
    """:func:`timed` of ``work`` and of ``baseline`` (``runs`` times), their runs taken in
    turn, ours then the baseline's: a noisy machine's slow and fast spells then fall on both
    alike, and their ratio holds still from one bench run to the next."""
    jobs = [_Runs(work, repeat, peak=True)] + ([_Runs(baseline, runs)] if baseline else [])
    while any(job.more() for job in jobs):
        for job in jobs:
            if job.more():
                job.run()
    return jobs[0].timing(), jobs[1].timing() if baseline else None


class _Runs:
    """The runs of one piece of work: at most ``repeat``, one if it is slow."""

    def __init__(self, work: Callable[[], Any], repeat: int, peak: bool = False) -> None:
        self.work, self.repeat, self.peak = work, repeat, peak
        self.times: list[float] = []
        self.result: Any = None
        self.peak_mb: float | None = None

    def more(self) -> bool:
        return len(self.times) < self.repeat and not (self.times and self.times[-1] > SLOW)

    def run(self) -> None:
        self.result = None  # let the last result go before the next run
        before = _reset_peak() if self.peak and not self.times else None
        start = time.perf_counter()
        self.result = self.work()
        self.times.append(time.perf_counter() - start)
        if before is not None:
            high = _status("VmHWM")
            self.peak_mb = None if high is None else max(0, high - before) / 1e3

    def timing(self) -> Timing:
        return Timing(statistics.median(self.times), len(self.times), self.peak_mb, self.result)


def _reset_peak() -> int | None:
    """Reset the kernel's high-water mark of resident memory (Linux); the memory held now
    in kB, or None where that cannot be done."""
    before = _status("VmRSS")
    try:
        Path("/proc/self/clear_refs").write_text("5")
    except OSError:
        return None
    return before


def _status(key: str) -> int | None:
    """A ``/proc/self/status`` figure in kB (Linux), else None."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(key + ":"):
                return int(line.split()[1])
    except OSError:
        return None
    return None


# --- lindenmayer (npm). --------------------------------------------------------------------

_NODE_SCRIPT = """
const LSystem = require('lindenmayer');
const job = JSON.parse(process.argv[2]);
const times = [];
let length = 0;
for (let r = 0; r < job.repeat; r++) {
  const system = new LSystem({axiom: job.axiom, productions: job.productions});
  const start = process.hrtime.bigint();
  length = system.iterate(job.n).length;
  times.push(Number(process.hrtime.bigint() - start) / 1e9);
  if (times[times.length - 1] > job.slow) break;
}
console.log(JSON.stringify({length, times}));
"""


class Lindenmayer:
    """The npm package, installed into a temporary folder; ``None`` times when not run."""

    def __init__(self, wanted: bool = True) -> None:
        self.folder: Path | None = None
        self.reason = "" if wanted else "lindenmayer not run (--no-npm)"
        if not wanted:
            return
        node, npm = shutil.which("node"), shutil.which("npm")
        if not (node and npm):
            self.reason = "not run: node and npm are not both installed"
            return
        folder = Path(tempfile.mkdtemp(prefix="lsyspipe-bench-npm-"))
        done = subprocess.run(
            [npm, "install", "--no-audit", "--no-fund", "--prefix", str(folder), LINDENMAYER],
            capture_output=True,
            text=True,
            timeout=300,
        )
        if done.returncode:
            self.reason = f"not run: npm install failed ({done.stderr.strip()[-200:]})"
            shutil.rmtree(folder, ignore_errors=True)
            return
        (folder / "bench.js").write_text(_NODE_SCRIPT)
        self.folder = folder

    def expand(self, spec: Spec, n: int, repeat: int) -> tuple[float | None, str]:
        if self.folder is None:
            return None, self.reason
        productions: dict[str, Any] = {}
        for symbol, rule in spec.rules.items():
            if rule.stochastic:
                choices = zip(rule.successors, rule.weights, strict=True)
                productions[symbol] = {
                    "successors": [{"weight": w, "successor": s} for s, w in choices]
                }
            else:
                productions[symbol] = rule.successors[0]
        job = {"axiom": spec.axiom, "productions": productions, "n": n}
        job |= {"repeat": repeat, "slow": SLOW}
        try:
            done = subprocess.run(
                ["node", str(self.folder / "bench.js"), json.dumps(job)],
                capture_output=True,
                text=True,
                timeout=600,
                cwd=self.folder,
            )
        except subprocess.TimeoutExpired:
            return None, "lindenmayer: over 10 minutes"
        if done.returncode:
            error = "out of memory" if "heap out of memory" in done.stderr else "failed"
            return None, f"lindenmayer: {error}"
        result = json.loads(done.stdout)
        return statistics.median(result["times"]), ""

    def close(self) -> None:
        if self.folder is not None:
            shutil.rmtree(self.folder, ignore_errors=True)


# --- The cases. -------------------------------------------------------------------------------


def agreement(row: Row, segments: list[tuple[float, float, float, float]], geometry: Any) -> None:
    """Note on ``row`` how far ``geometry``'s segments are from the loop's, over its size."""
    reference = np.asarray(segments, dtype=np.float64).reshape(-1, 2, 2)
    size = (geometry.bounds().size if geometry.bounds() else 0) or 1.0
    worst = float(np.abs(reference - geometry.segments).max()) / size if reference.size else 0.0
    row.extra["max_difference_over_size"] = worst
    row.note += f"; coordinates agree with the loop's to {worst:.1e} of the size"


def run_parametric(name: str, n: int, repeat: int, log: Callable[[str], None]) -> list[Row]:
    """Drawing a parametric word (the pen, as every stage draws it) against the plain
    Python loop over the same modules."""
    from lsyspipe.drawing import drawer

    spec = pipeline.load(SPECS / f"{name}.yaml")
    case = f"{name} n={n}"
    word = rewrite.expand(spec, n)
    assert not isinstance(word, bytes)  # parametric: modules
    actions = {
        symbol: [(a.kind, a.value.value if a.value else 0.0) for a in symbol_actions]
        for symbol, symbol_actions in actions_for(spec).items()
    }
    step, heading, angle = spec.step_at(n), spec.heading.value, spec.angle.value

    def loop() -> Any:
        return pen_loop(
            word.symbols, word.args, actions, angle, heading, step, spec.style.width_factor
        )

    log(f"{case}: parametric drawing")
    timing, base = paired(lambda: drawer.interpret(spec, word, n), repeat, loop, min(repeat, 3))
    geometry, (segments, _) = timing.result, base.result
    if geometry.segment_count != len(segments):
        raise AssertionError(f"{case}: the pen loop drew {len(segments)} segments")
    row = Row(case, "parametric drawing", timing.seconds, timing.runs, timing.peak_mb)
    row.baseline_seconds, row.baseline_runs = base.seconds, base.runs
    made_in_bulk = "its first arguments an array" if word.firsts is not None else "tuples only"
    row.note = (
        f"{len(word):,} modules ({made_in_bulk}), {len(segments):,} segments; "
        "baseline: the pen loop"
    )
    return [row, rewriting_row(spec, n, repeat, log)]


def rewriting_row(spec: Any, n: int, repeat: int, log: Callable[[str], None]) -> Row:
    """Rewriting a parametric word (in bulk where it is long enough, as every stage does)
    against the loop a module at a time (lsyspipe's own, as it was before the bulk)."""
    case = f"{spec.name} n={n}"

    def loop() -> Any:
        word = spec.axiom_word
        for k in range(1, n + 1):
            word = rewrite._rewrite_loop(spec, word, k)
        return word

    log(f"{case}: parametric rewriting")
    timing, base = paired(lambda: rewrite.expand(spec, n), repeat, loop, min(repeat, 3))
    if timing.result != base.result:
        raise AssertionError(f"{case}: the bulk and the loop made different words")
    row = Row(case, "parametric rewriting", timing.seconds, timing.runs, timing.peak_mb)
    row.baseline_seconds, row.baseline_runs = base.seconds, base.runs
    row.note = f"{len(timing.result):,} modules; baseline: the loop, a module at a time"
    return row


#: Plotting: (spec, n), the default order (vpype's linemerge and greedy linesort).
PLOT_CASES = [("heighway-dragon", 16), ("fractal-plant", 7)]
QUICK_PLOT_CASES = [("heighway-dragon", 8)]


def run_plot(name: str, n: int, repeat: int, out: Path, log: Callable[[str], None]) -> list[Row]:
    """A plotter's page of a spec (drawn, laid out, merged, sorted and written as SVG),
    timed whole; its figures in the note. Not run where vpype is not installed."""
    try:
        import vpype  # noqa: F401
    except ImportError:
        return []
    case = f"{name} n={n}"
    log(f"{case}: plot")
    path = out / "plot.svg"

    def page() -> Any:
        doc = pipeline.plot(SPECS / f"{name}.yaml", n)
        pipeline.write_plot(doc, path)
        return pipeline.plot_figures(doc)

    timing, _ = paired(page, min(repeat, 3))
    figures = timing.result
    row = Row(case, "plot, SVG for a pen plotter", timing.seconds, timing.runs, timing.peak_mb)
    row.note = (
        f"{figures.strokes:,} stroke{'' if figures.strokes == 1 else 's'}; pen up "
        f"{figures.pen_up:,.0f} mm, {figures.pen_up_unsorted:,.0f} mm in the turtle's order"
    )
    return [row]


def sweep_rows(repeat: int, out: Path, log: Callable[[str], None]) -> list[Row]:
    """The Cesàro sweep's variants per second: ``lsyspipe sweep`` on two local worker
    processes, against ``--dask local``, a Dask cluster of two workers (its start included,
    as a user waits for it), whole processes taken in turn, each into a fresh folder."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        return []
    log("loop: the Cesàro sweep, local and on Dask")
    path = ROOT / "sweeps" / "cesaro-angle.yaml"
    lsyspipe = [sys.executable, "-m", "lsyspipe", "sweep", str(path), "--jobs", "2"]
    commands = {
        "local": [*lsyspipe, "-o", str(out / "sweep-local")],
        "dask": [*lsyspipe, "-o", str(out / "sweep-dask"), "--dask", "local"],
    }
    seconds: dict[str, list[float]] = {"local": [], "dask": []}
    for _ in range(min(repeat, 3)):
        for where, command in commands.items():
            shutil.rmtree(out / f"sweep-{where}", ignore_errors=True)
            seconds[where].append(process_seconds(command, 1))
    rows = (out / "sweep-local" / "cesaro-angle" / "results.csv").read_bytes()
    if rows != (out / "sweep-dask" / "cesaro-angle" / "results.csv").read_bytes():
        raise AssertionError("the sweep on Dask wrote other rows than the local run")
    here, there = statistics.median(seconds["local"]), statistics.median(seconds["dask"])
    variants = rows.decode().count("\n") - 1
    row = Row(f"cesaro-angle, {variants} variants", "sweep, local", here, len(seconds["local"]))
    row.baseline_seconds, row.baseline_runs = there, len(seconds["dask"])
    row.note = (
        f"{variants / here:.1f} variants/s here, {variants / there:.1f} on a local Dask "
        "cluster of 2 workers (baseline, its start included; whole processes)"
    )
    return [row]


def run_case(
    name: str, n: int, repeat: int, npm: Lindenmayer, out: Path, log: Callable[[str], None]
) -> list[Row]:
    spec = pipeline.load(SPECS / f"{name}.yaml")
    case = f"{name} n={n}"
    few = min(repeat, 3)  # runs of a baseline

    def ours(
        stage: str,
        work: Callable[[], Any],
        baseline: Callable[[], Any] | None = None,
        runs: int = few,
    ) -> tuple[Row, Any, Any]:
        """The row of ``stage``, lsyspipe's result and the baseline's (runs in turn)."""
        log(f"{case}: {stage}")
        timing, base = paired(work, repeat, baseline, runs)
        row = Row(case, stage, timing.seconds, timing.runs, timing.peak_mb)
        if base is None:
            return row, timing.result, None
        row.baseline_seconds, row.baseline_runs = base.seconds, base.runs
        return row, timing.result, base.result

    # Expansion, against the character loop and a copy of the same bytes.
    choices = {s: (list(r.successors), list(r.weights)) for s, r in spec.rules.items()}

    def loop() -> str:
        if spec.stochastic:
            return char_loop_stochastic(spec.axiom, choices, n, spec.seed)
        return char_loop(spec.axiom, {s: words[0] for s, (words, _) in choices.items()}, n)

    unbounded = Limits(max_symbols=10**10)
    expansion, word, text = ours(
        "expansion", lambda: rewrite.expand(spec, n, limits=unbounded), loop
    )
    if not spec.stochastic and text.encode("ascii") != word:
        raise AssertionError(f"{case}: the character loop made another word")
    del text
    copy = timed(lambda: bytearray(word), max(repeat, 5)).seconds
    expansion.extra |= {"symbols": len(word), "copy_seconds": copy}
    ratio = expansion.seconds / copy
    expansion.note = f"{len(word):,} symbols; copying them {copy * 1e3:.1f} ms ({ratio:.1f}x)"
    expansion.lindenmayer_seconds, reason = npm.expand(spec, n, few)
    if reason:
        expansion.note += f"; {reason}"

    # Interpretation, against the Python turtle loop.
    program = turtle.program_for(spec)
    step, heading = spec.step_at(n), spec.heading.value
    turtle_baseline = None
    if len(word) <= BASELINE_TURTLE_SYMBOLS:
        actions = {
            symbol: [(a.kind, a.degrees.value if a.degrees else 0.0) for a in symbol_actions]
            for symbol, symbol_actions in actions_for(spec).items()
        }
        text = word.decode("ascii")

        def turtle_baseline() -> tuple[list[Any], list[Any]]:
            return turtle_loop(text, actions, spec.angle.value, heading, step)

    interpretation, geometry, looped = ours(
        "interpretation", lambda: turtle.run(program, word, step, heading), turtle_baseline
    )
    interpretation.note = f"{geometry.segment_count:,} segments"
    segments: list[tuple[float, float, float, float]] | None = None
    if looped is not None:
        segments, _ = looped
        agreement(interpretation, segments, geometry)
    else:
        interpretation.note += f"; loop not run (over {BASELINE_TURTLE_SYMBOLS:,} symbols)"
    word = b""  # no stage below needs it: let it go
    rows = [expansion, interpretation]

    # Drawing by composition (what render, measure and the gallery use where it applies),
    # against the same turtle loop: the geometry of iteration n, from the spec.
    if compose.applies(spec):
        drawing, composed, _ = ours("drawing", lambda: compose.compose(spec, n), turtle_baseline)
        drawing.note = "composed from the drawings of n - 1, without the word"
        if segments is not None:
            agreement(drawing, segments, composed)
        rows.append(drawing)
        del composed

    # Measuring the drawn length.
    plain_segments = segments
    measuring, length, _ = ours(
        "length",
        geometry.length,
        None if plain_segments is None else lambda: length_loop(plain_segments),
    )
    measuring.note = f"L = {length:.10g}"

    # SVG writing, against one element per segment.
    style = Style(**{**asdict(spec.style), "size": PNG_SIZE})
    svg_path = out / f"{name}-{n}.svg"
    plain_path = out / f"{name}-{n}-plain.svg"
    write_plain = None
    if plain_segments is not None and len(plain_segments) <= BASELINE_IMAGE_SEGMENTS:

        def write_plain() -> str:
            text = one_element_svg(plain_segments, style)
            plain_path.write_text(text)
            return text

    svg_row, _, plain_svg = ours(
        "svg",
        lambda: render.write_svg(svg_path, render.svg_document(geometry, style)),
        write_plain,
    )
    svg_row.note = f"{svg_path.stat().st_size / 1e6:.1f} MB"
    if plain_svg is not None:
        svg_row.note += f" (one element per segment: {plain_path.stat().st_size / 1e6:.1f} MB)"

    # PNG rendering, against cairosvg of one element per segment.
    svg2png = None
    if plain_svg is not None:
        import cairosvg

        plain_bytes = plain_svg.encode("ascii")

        def svg2png() -> Any:
            return cairosvg.svg2png(bytestring=plain_bytes)

    png_row, png, _ = ours("png", lambda: render.png_drawing(geometry, style), svg2png, 2)
    png_row.note = f"{PNG_SIZE} px"
    if plain_svg is not None:
        rms = regress.compare_images(render.png_bytes(render.svg_document(geometry, style)), png)
        png_row.extra["rms_against_cairosvg"] = rms
        tolerance = regress.RMS_TOLERANCE
        png_row.note += f"; RMS {rms:.2f} against cairosvg of lsyspipe's SVG (at most {tolerance})"
    else:
        png_row.note += f"; baseline not run (over {BASELINE_IMAGE_SEGMENTS:,} segments)"
    return [*rows, measuring, svg_row, png_row]


# --- The everyday loop: whole processes, as a user runs them. --------------------------------

#: (spec, n) of the whole-process expansions, each writing its word to a file.
PROCESS_EXPANSIONS = [("heighway-dragon", 24), ("koch-curve", 13), ("fractal-plant", 12)]
#: The loop's targets: (stage, case, the least ratio of the baseline's time to lsyspipe's).
#: The row of what --check never makes (each card's plot and animation) in a cold build.
SHARE_STAGE = "plots' and animations' share of a cold build"

#: The spec whose card (everything its gallery entry makes) is timed against the commit
#: before: the slowest card of that commit.
CARD = "monopodial-tree"

LOOP_TARGETS = [
    ("gallery --check, nothing changed", "25 specs", 10.0),
    ("gallery --check, one spec changed", "25 specs", 5.0),
    ("validate, one spec", "koch-curve", 1 / 1.5),
    ("expand to a file", "heighway-dragon n=24", 8.0),
    ("expand to a file", "koch-curve n=13", 8.0),
    ("expand to a file", "fractal-plant n=12", 8.0),
    ("expand to a file, per symbol", "stochastic-plant n=13", 8.0),
    ("cold gallery --full, CPU", "25 specs", 2.0),
    ("a card, CPU", CARD, 5.0),
]

#: Prints the median CPU time of rendering a spec's card (its entry in a gallery) in this
#: process, ``runs`` times after one to import and warm what it uses.
_CARD_PROCESS = """
import statistics, sys, tempfile, time
from pathlib import Path
from lsyspipe import pipeline
from lsyspipe.gallery import entry
from lsyspipe.limits import DEFAULT
spec, runs = pipeline.load(sys.argv[1]), int(sys.argv[2])
times = []
for _ in range(runs + 1):
    with tempfile.TemporaryDirectory() as folder:
        start = time.process_time()
        entry.render_spec(spec, Path(folder), DEFAULT)
        times.append(time.process_time() - start)
print(statistics.median(times[1:]))
"""

#: The commit before the work on a cold gallery's speed (issue 24): the cold build's row
#: runs it side by side with this one, from a worktree (``--before`` names another).
BEFORE = "21070e7"

#: Runs a command and prints the CPU time (user and system) of it and of every process it
#: started, waited for as a subreaper: a gallery's workers come from a server the command
#: does not wait for, so the command's own children would leave them out.
_CPU_PROCESS = """
import ctypes, os, resource, subprocess, sys
ctypes.CDLL(None).prctl(36, 1, 0, 0, 0)  # PR_SET_CHILD_SUBREAPER
done = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
while True:
    try:
        os.wait()
    except ChildProcessError:
        break
used = resource.getrusage(resource.RUSAGE_CHILDREN)
print(used.ru_utime + used.ru_stime)
sys.exit(done.returncode)
"""

#: A worker's start: ``jobs`` workers each take one task, which imports what a gallery's
#: entry imports (already imported where the workers are forked from a server that did).
_WORKERS_PROCESS = """
import pkgutil, sys
from lsyspipe.gallery import workers
module = "lsyspipe.gallery.preload"
preload = (module,) if sys.argv[1] == "ready" else ()
jobs = int(sys.argv[2])
# Each task imports the module (where its worker has not already) and names it.
tasks = [(f"{module}:__name__",)] * jobs
for _, name in workers.run_isolated(pkgutil.resolve_name, tasks, jobs, preload=preload):
    assert name == module, name
"""

#: The random.choices loop: a stochastic word one symbol at a time.
_CHOICES_LOOP_PROCESS = """
import json, random, sys
job = json.loads(sys.argv[1])
rng = random.Random(job["seed"])
word = job["axiom"]
rules = job["rules"]
for _ in range(job["n"]):
    word = "".join(
        rng.choices(rules[c][0], rules[c][1])[0] if c in rules else c for c in word
    )
with open(sys.argv[2], "w") as out:
    out.write(word + "\\n")
"""

#: Stochastic whole-process expansions: (spec, n), timed per symbol (the words differ).
STOCHASTIC_EXPANSIONS = [("stochastic-plant", 13)]


def cpu_seconds(command: list[str], repeat: int, cwd: Path | None = None, env: Any = None) -> float:
    """The median CPU time (user and system, every process it started included) of
    ``command``, run ``repeat`` times."""
    times = []
    for _ in range(repeat):
        done = subprocess.run(
            [sys.executable, "-c", _CPU_PROCESS, *command],
            capture_output=True,
            text=True,
            cwd=cwd,
            env=env,
        )
        if done.returncode:
            raise subprocess.CalledProcessError(done.returncode, command, stderr=done.stderr)
        times.append(float(done.stdout))
    return statistics.median(times)


def before_worktree(ref: str, out: Path) -> Path | None:
    """A worktree of ``ref`` under ``out`` (None where git or the commit is not here), its
    bytecode compiled as ours is (:func:`main`), so that neither side compiles its sources
    again in every process timed."""
    target = out / "before"
    done = subprocess.run(
        ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(target), ref],
        capture_output=True,
    )
    if done.returncode:
        return None
    compileall.compile_dir(target / "lsyspipe", quiet=1)
    return target


_CHAR_LOOP_PROCESS = """
import json, sys
job = json.loads(sys.argv[1])
word = job["axiom"]
for _ in range(job["n"]):
    word = "".join(job["rules"].get(c, c) for c in word)
with open(sys.argv[2], "w") as out:
    out.write(word + "\\n")
"""

_NODE_WRITER = """
const LSystem = require('lindenmayer');
const fs = require('fs');
const job = JSON.parse(process.argv[2]);
const system = new LSystem({axiom: job.axiom, productions: job.productions});
fs.writeFileSync(process.argv[3], system.iterate(job.n) + "\\n");
"""


def process_seconds(
    command: list[str], repeat: int, cwd: Path | None = None, codes: tuple[int, ...] = (0,)
) -> float:
    """The median wall time of running ``command`` ``repeat`` times (once if slow); it must
    exit with one of ``codes``."""
    times: list[float] = []
    while len(times) < repeat and not (times and times[-1] > SLOW):
        start = time.perf_counter()
        done = subprocess.run(command, capture_output=True, cwd=cwd)
        times.append(time.perf_counter() - start)
        if done.returncode not in codes:
            raise subprocess.CalledProcessError(done.returncode, command, stderr=done.stderr)
    return statistics.median(times)


def loop_rows(
    repeat: int, npm: Lindenmayer, out: Path, log: Callable[[str], None], before: str = BEFORE
) -> list[Row]:
    """The everyday loop, each row a ratio measured side by side in this run: the gallery's
    check against a cold build, a cold build's CPU against the commit ``before``'s, a
    worker's start, the plots' and animations' share of a cold build, validate against
    importing its libraries, and whole-process expansion against the character loop and
    lindenmayer."""
    lsyspipe = [sys.executable, "-m", "lsyspipe"]
    specs = out / "specs"
    shutil.copytree(SPECS, specs)
    gallery_dir = out / "gallery"
    few = min(repeat, 3)
    rows = []

    log("loop: cold gallery, and its check")
    cold_command = [*lsyspipe, "gallery", str(specs), "-o", str(gallery_dir), "--full"]
    check = [*lsyspipe, "gallery", str(specs), "-o", str(gallery_dir), "--check"]
    cold = process_seconds(cold_command, few)
    unchanged = process_seconds(check, repeat)
    koch = specs / "koch-curve.yaml"
    koch.write_text(koch.read_text().replace('stroke: "#1d3557"', 'stroke: "#9b2226"'))
    one = process_seconds(check, few, codes=(1,))  # it finds the change: exit 1
    for stage, seconds in (("nothing changed", unchanged), ("one spec changed", one)):
        row = Row("25 specs", f"gallery --check, {stage}", seconds, repeat)
        row.baseline_seconds, row.baseline_runs = cold, few
        row.note = f"against a cold gallery --full of the same specs ({cold:.2f} s)"
        rows.append(row)

    rows += cold_against_before(before, specs, out, few, log)
    rows += sweep_rows(few, out, log)
    rows += worker_start_rows(few, log)

    log("loop: the plots' and animations' share of a cold build")
    from lsyspipe import gallery

    def build(plots: bool) -> None:
        target = out / f"share-{plots}"
        gallery.build([SPECS], target, full=True, extras=plots)
        shutil.rmtree(target)

    with_plots, without = paired(lambda: build(True), few, lambda: build(False), few)
    share = max(0.0, 1 - without.seconds / with_plots.seconds)
    row = Row("25 specs", SHARE_STAGE, with_plots.seconds, with_plots.runs)
    row.baseline_seconds, row.baseline_runs = without.seconds, without.runs
    row.extra["share"] = share
    row.note = f"they are {share:.0%} of it (target at most 25%); baseline: neither, nor the page"
    rows.append(row)

    log("loop: validate one spec")
    validate = process_seconds([*lsyspipe, "validate", str(SPECS / "koch-curve.yaml")], repeat)
    imports = process_seconds([sys.executable, "-c", "import yaml, jsonschema"], repeat)
    row = Row("koch-curve", "validate, one spec", validate, repeat)
    row.baseline_seconds, row.baseline_runs = imports, repeat
    row.note = "baseline: python -c 'import yaml, jsonschema' (target at most 1.5x it)"
    rows.append(row)

    rows += stochastic_rows(npm, out, few, log)
    for name, n in PROCESS_EXPANSIONS:
        log(f"loop: expand {name} n={n} to a file")
        spec = pipeline.load(SPECS / f"{name}.yaml")
        target = out / "word.txt"
        ours = [*lsyspipe, "expand", str(SPECS / f"{name}.yaml"), "-n", str(n)]
        seconds = process_seconds(["sh", "-c", f'"$@" > {target}', "sh", *ours], few)
        rules = {s: r.successors[0] for s, r in spec.rules.items()}
        job = json.dumps({"axiom": spec.axiom, "rules": rules, "n": n})
        loop = [sys.executable, "-c", _CHAR_LOOP_PROCESS, job, str(out / "loop.txt")]
        baseline = process_seconds(loop, 1)
        if (out / "loop.txt").read_bytes() != target.read_bytes():
            raise AssertionError(f"{name} n={n}: the character loop wrote another word")
        row = Row(f"{name} n={n}", "expand to a file", seconds, few)
        row.baseline_seconds, row.baseline_runs = baseline, 1
        row.note = f"{target.stat().st_size - 1:,} symbols; baseline: the character loop"
        if npm.folder is not None:
            (npm.folder / "write.js").write_text(_NODE_WRITER)
            node_job = json.dumps({"axiom": spec.axiom, "productions": rules, "n": n})
            node = ["node", str(npm.folder / "write.js"), node_job, str(out / "node.txt")]
            try:
                row.lindenmayer_seconds = process_seconds(node, 1, cwd=npm.folder)
            except subprocess.CalledProcessError:
                row.note += "; lindenmayer failed (out of memory?)"
        rows.append(row)
        for file in (target, out / "loop.txt", out / "node.txt"):
            file.unlink(missing_ok=True)
    return rows


def cold_against_before(
    before: str, specs: Path, out: Path, runs: int, log: Callable[[str], None]
) -> list[Row]:
    """A cold ``gallery --full`` of the bundled specs, its CPU time (the workers included)
    against the commit ``before``'s, and :data:`CARD`'s card alone (warm, in one process),
    each pair taken in turn."""
    log(f"loop: a cold gallery's CPU against {before}")
    tree = before_worktree(before, out)
    if tree is None:
        return []
    ours = [sys.executable, "-m", "lsyspipe", "gallery", str(specs), "-o", str(out / "cold-ours")]
    # Each with its own bundled specs: a spec written with what the commit before did not
    # know (constants) is refused there.
    theirs = [sys.executable, "-m", "lsyspipe", "gallery", str(tree / "specs")]
    theirs += ["-o", str(out / "cold-before")]
    env = {**os.environ, "PYTHONPATH": str(tree)}
    card = [sys.executable, "-c", _CARD_PROCESS, f"specs/{CARD}.yaml", "5"]
    mine, old, my_card, old_card = [], [], [], []
    try:
        for _ in range(runs):
            for folder in ("cold-ours", "cold-before"):
                shutil.rmtree(out / folder, ignore_errors=True)
            mine.append(cpu_seconds([*ours, "--full"], 1))
            old.append(cpu_seconds([*theirs, "--full"], 1, cwd=tree, env=env))
            my_card.append(_printed(card, ROOT))
            old_card.append(_printed(card, tree, env))
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)])
    row = Row("25 specs", "cold gallery --full, CPU", statistics.median(mine), runs)
    row.baseline_seconds, row.baseline_runs = statistics.median(old), runs
    row.note = f"CPU seconds, the workers included; baseline: the build at {before}, of its specs"
    card_row = Row(CARD, "a card, CPU", statistics.median(my_card), runs)
    card_row.baseline_seconds, card_row.baseline_runs = statistics.median(old_card), runs
    card_row.note = f"warm, in one process, median of 5 each; baseline: the card at {before}"
    return [row, card_row]


def _printed(command: list[str], cwd: Path, env: Any = None) -> float:
    """The number ``command`` prints, run in ``cwd``."""
    done = subprocess.run(command, capture_output=True, text=True, cwd=cwd, env=env, check=True)
    return float(done.stdout)


def worker_start_rows(runs: int, log: Callable[[str], None]) -> list[Row]:
    """Four workers started ready (forked from a server that imported the drawing libraries
    once) against four that each import them, CPU time of the whole run (the server's own
    start, a Python and the imports once, is in it)."""
    log("loop: a worker's start")
    ready = cpu_seconds([sys.executable, "-c", _WORKERS_PROCESS, "ready", "4"], runs)
    cold = cpu_seconds([sys.executable, "-c", _WORKERS_PROCESS, "cold", "4"], runs)
    row = Row("4 workers", "workers started ready, CPU", ready, runs)
    row.baseline_seconds, row.baseline_runs = cold, runs
    row.note = "baseline: each worker forked bare, importing numpy, cairocffi and the stages"
    return [row]


def stochastic_rows(
    npm: Lindenmayer, out: Path, runs: int, log: Callable[[str], None]
) -> list[Row]:
    """Whole-process stochastic expansion to a file, per symbol, against the
    ``random.choices`` loop and lindenmayer (their words are others: other random draws)."""
    rows = []
    for name, n in STOCHASTIC_EXPANSIONS:
        log(f"loop: expand {name} n={n} to a file")
        spec = pipeline.load(SPECS / f"{name}.yaml")
        target = out / "word.txt"
        ours = [sys.executable, "-m", "lsyspipe", "expand", str(SPECS / f"{name}.yaml")]
        ours += ["-n", str(n), "--max-symbols", str(10**10)]
        seconds = process_seconds(["sh", "-c", f'"$@" > {target}', "sh", *ours], runs)
        symbols = target.stat().st_size - 1
        rules = {s: (list(r.successors), list(r.weights)) for s, r in spec.rules.items()}
        job = json.dumps({"axiom": spec.axiom, "rules": rules, "n": n, "seed": spec.seed})
        loop_target = out / "loop.txt"
        baseline = process_seconds(
            [sys.executable, "-c", _CHOICES_LOOP_PROCESS, job, str(loop_target)], 1
        )
        loop_symbols = loop_target.stat().st_size - 1
        row = Row(f"{name} n={n}", "expand to a file, per symbol", seconds / symbols, runs)
        row.baseline_seconds, row.baseline_runs = baseline / loop_symbols, 1
        row.note = (
            f"{symbols:,} symbols, {seconds * 1e9 / symbols:.0f} ns each; the random.choices "
            f"loop {loop_symbols:,} symbols, {baseline * 1e9 / loop_symbols:.0f} ns each"
        )
        if npm.folder is not None:
            (npm.folder / "write.js").write_text(_NODE_WRITER)
            productions = {
                s: {"successors": [{"weight": w, "successor": x} for x, w in zip(*c, strict=True)]}
                for s, c in rules.items()
            }
            node_job = json.dumps({"axiom": spec.axiom, "productions": productions, "n": n})
            node_target = out / "node.txt"
            node = ["node", str(npm.folder / "write.js"), node_job, str(node_target)]
            try:
                node_seconds = process_seconds(node, 1, cwd=npm.folder)
                node_symbols = node_target.stat().st_size - 1
                row.lindenmayer_seconds = node_seconds / node_symbols
                row.note += f"; lindenmayer {node_seconds * 1e9 / node_symbols:.0f} ns each"
            except subprocess.CalledProcessError:
                row.note += "; lindenmayer failed (out of memory?)"
        rows.append(row)
        for file in (target, loop_target, out / "node.txt"):
            file.unlink(missing_ok=True)
    return rows


def loop_checks(rows: list[Row]) -> list[str]:
    """The loop's rows against their targets."""
    found = {(r.stage, r.case): r for r in rows}
    lines = []
    for stage, case, least in LOOP_TARGETS:
        row = found.get((stage, case))
        if row is None or row.ratio is None:
            continue
        verdict = "ok" if row.ratio >= least else "BELOW TARGET"
        lines.append(
            f"{stage} {case}: {row.ratio:.2f}x the baseline (target {least:.2f}x) {verdict}"
        )
        if row.lindenmayer_seconds:
            ratio = row.lindenmayer_seconds / row.seconds
            verdict = "ok" if ratio >= least else "BELOW TARGET"
            lines.append(
                f"{stage} {case}: {ratio:.2f}x lindenmayer (target {least:.2f}x) {verdict}"
            )
    sweep = next((r for r in rows if r.stage == "sweep, local"), None)
    if sweep is not None and sweep.ratio is not None:  # the Dask run is the baseline here
        verdict = "ok" if sweep.ratio <= 1.5 else "BELOW TARGET"
        lines.append(f"sweep on Dask: {sweep.ratio:.2f}x the local run (target 1.50x) {verdict}")
    share = next((r for r in rows if r.stage == SHARE_STAGE), None)
    if share is not None:
        verdict = "ok" if share.extra["share"] <= 0.25 else "BELOW TARGET"
        lines.append(f"{SHARE_STAGE}: {share.extra['share']:.0%} (target 25%) {verdict}")
    return lines


# --- Output. ----------------------------------------------------------------------------------


def _seconds(value: float | None) -> str:
    if value is None:
        return "-"
    if value < 1e-6:  # a time per symbol
        return f"{value * 1e9:.1f} ns"
    return f"{value * 1e3:.1f} ms" if value < 1 else f"{value:.2f} s"


def table(rows: list[Row]) -> str:
    header = ["case", "stage", "lsyspipe", "peak MB", "baseline", "ratio", "lindenmayer", "notes"]
    lines = [header]
    for row in rows:
        lines.append(
            [
                row.case,
                row.stage,
                _seconds(row.seconds),
                "-" if row.peak_mb is None else f"{row.peak_mb:.0f}",
                _seconds(row.baseline_seconds),
                "-" if row.ratio is None else f"{row.ratio:.1f}x",
                _seconds(row.lindenmayer_seconds) if row.stage == "expansion" else "",
                row.note,
            ]
        )
    widths = [max(len(line[i]) for line in lines) for i in range(len(header) - 1)]
    out = []
    for line in lines:
        padded = zip(line[:-1], widths, strict=True)
        cells = [c.ljust(w) if i < 2 else c.rjust(w) for i, (c, w) in enumerate(padded)]
        out.append("  ".join([*cells, line[-1]]).rstrip())
    return "\n".join(out)


def checks(rows: list[Row]) -> list[str]:
    found = {(r.stage, r.case): r for r in rows}
    lines = []
    for stage, name, n, least in TARGETS:
        row = found.get((stage, f"{name} n={n}"))
        if row is None or row.ratio is None:
            continue
        verdict = "ok" if row.ratio >= least else "BELOW TARGET"
        lines.append(
            f"{stage} {name} n={n}: {row.ratio:.1f}x the baseline (target {least:g}x) {verdict}"
        )
        if (stage, name, n) in AGAINST_LINDENMAYER and row.lindenmayer_seconds:
            ratio = row.lindenmayer_seconds / row.seconds
            verdict = "ok" if ratio >= least else "BELOW TARGET"
            lines.append(
                f"{stage} {name} n={n}: {ratio:.1f}x lindenmayer (target {least:g}x) {verdict}"
            )
    for row in rows:
        symbols, copy = row.extra.get("symbols", 0), row.extra.get("copy_seconds")
        if row.stage == "expansion" and symbols >= 100_000_000 and copy:
            ratio = row.seconds / copy
            verdict = "ok" if ratio <= 10 else "BELOW TARGET"
            lines.append(
                f"expansion {row.case}: {ratio:.1f}x a copy of its {symbols:,} symbols "
                f"(target within 10x) {verdict}"
            )
    return lines


def machine() -> dict[str, Any]:
    import cairocffi

    return {
        "date": time.strftime("%Y-%m-%d"),
        "platform": platform.platform(),
        "processor": platform.machine(),
        "cpus": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "cairo": cairocffi.cairo_version_string(),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="small cases only (a smoke test)")
    parser.add_argument("--only", nargs="*", metavar="NAME", help="only these specs")
    parser.add_argument("--repeat", type=int, default=5, help="runs per timing (default 5)")
    parser.add_argument("--json", type=Path, default=None, metavar="PATH", help="also write JSON")
    parser.add_argument("--no-npm", action="store_true", help="do not run lindenmayer")
    parser.add_argument(
        "--before",
        default=BEFORE,
        metavar="REF",
        help=f"the commit a cold gallery is measured against (default {BEFORE})",
    )
    parser.add_argument(
        "--no-loop", dest="loop", action="store_false", help="leave out the everyday loop's rows"
    )
    arguments = parser.parse_args(argv)

    cases = QUICK_CASES if arguments.quick else CASES
    if arguments.only:
        cases = [c for c in cases if c[0] in arguments.only]

    def log(text: str) -> None:
        if sys.stderr.isatty():
            print(f"... {text}", file=sys.stderr, flush=True)

    # What pip installs has its bytecode compiled; an editable install under
    # PYTHONDONTWRITEBYTECODE would compile lsyspipe's sources again in every process timed
    # (about 20 ms a process on this machine, a sixth of `validate`).
    compileall.compile_dir(Path(pipeline.__file__).parent, quiet=1)
    npm = Lindenmayer(wanted=not arguments.no_npm)
    rows: list[Row] = []
    try:
        with tempfile.TemporaryDirectory(prefix="lsyspipe-bench-") as folder:
            for name, n in cases:
                rows += run_case(name, n, arguments.repeat, npm, Path(folder), log)
            for name, n in QUICK_PARAMETRIC_CASES if arguments.quick else PARAMETRIC_CASES:
                if not arguments.only or name in arguments.only:
                    rows += run_parametric(name, n, arguments.repeat, log)
            for name, n in QUICK_PLOT_CASES if arguments.quick else PLOT_CASES:
                if not arguments.only or name in arguments.only:
                    rows += run_plot(name, n, arguments.repeat, Path(folder), log)
            if not arguments.quick and arguments.loop:
                loop_folder = Path(folder) / "loop"
                loop_folder.mkdir()
                rows += loop_rows(arguments.repeat, npm, loop_folder, log, arguments.before)
    finally:
        npm.close()
    about = machine()
    print(
        f"lsyspipe benchmarks, {about['date']}: {about['platform']}, {about['cpus']} CPUs, "
        f"Python {about['python']}, numpy {about['numpy']}, cairo {about['cairo']}"
    )
    print(table(rows))
    print()
    verdicts = checks(rows) + loop_checks(rows)
    for line in verdicts:
        print(line)
    if arguments.json:
        arguments.json.parent.mkdir(parents=True, exist_ok=True)
        data = {
            "machine": about,
            "rows": [{**asdict(r), "ratio": r.ratio} for r in rows],
            "checks": verdicts,
        }
        arguments.json.write_text(json.dumps(data, indent=2) + "\n")
        print(f"\nwritten: {arguments.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
