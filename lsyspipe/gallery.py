"""The gallery: every spec rendered, measured and verified, with an ``index.html``.

Per spec, in ``DIR/NAME/``: the drawing at its default depth (``NAME.svg``, ``NAME.png``), the
construction step by step (``NAME-strip.png``), a log-log plot of length growth and of the
divider measurement (``NAME-plot.png``) and ``metrics.json`` with the geometry's fingerprint.
``DIR/gallery.json`` lists what the gallery holds; :mod:`lsyspipe.regress` compares two.

The gallery is built in a temporary folder beside ``DIR`` and put in place only when done,
so an interrupted or failed run leaves the previous gallery as it was. Each spec is one task
of :mod:`lsyspipe.workers`: one that fails (an error, a crash, its time or memory spent) is
reported and the others still render.
"""

from __future__ import annotations

import contextlib
import fcntl
import functools
import json
import os
import shutil
import tempfile
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

# Only what a build needs to know what to make: the drawing stages are imported where a
# spec is rendered (in the workers), so a build or a check with nothing to render is light.
from . import __version__, digests, workers
from .errors import LsysError, OutputError
from .files import os_reason, read_input, write_atomic
from .limits import DEFAULT, Limits
from .model import Spec
from .spec import MAX_FILE_BYTES, find_spec_files, load_spec_text, loads

if TYPE_CHECKING:
    import jinja2

    from . import chart, measure
    from .geometry import Geometry

__all__ = [
    "COMPARED",
    "DIFF_FOLDER",
    "MANIFEST",
    "SPEC_FILES",
    "Entry",
    "GalleryResult",
    "build",
    "spec_files",
]

MANIFEST = "gallery.json"
#: A previous gallery's manifest or metrics are read only up to this size.
MAX_KEPT_FILE = 64 << 20
#: The folder of a gallery where ``gallery --check`` puts its pictures of what changed.
DIFF_FOLDER = "_diff"
#: The files the gallery writes into a spec's folder NAME.
SPEC_FILES = (
    "{name}.svg",
    "{name}.png",
    "{name}-strip.png",
    "{name}-plot.png",
    "{name}-growth.gif",
    "metrics.json",
)
#: Of those, the pictures made from what ``gallery --check`` compares, which it never makes.
UNCOMPARED = ("{name}-plot.png", "{name}-growth.gif")
#: Of those, the pictures ``gallery --check`` compares (with the geometry's fingerprint):
#: all that a check's build makes.
COMPARED = ("{name}.png", "{name}-strip.png")
#: Longest side of the gallery's pictures, in pixels: enough for the page, small in git.
IMAGE_SIZE = 480
STRIP_PANEL = 150
#: The strip shows at most STRIP_DEPTH + 1 iterations, from 0 to the spec's (strip_depths).
STRIP_DEPTH = 5
#: Longest side of a card's animation of the iterations, in pixels.
GROWTH_SIZE = 240

Progress = Callable[["Entry", int, int], None]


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
class GalleryResult:
    """What a build made: every spec's entry, and whether the gallery was put in place."""

    out_dir: Path
    entries: tuple[Entry, ...]
    replaced: bool = True  # False: a spec failed, and no gallery was put in place
    kept: tuple[str, ...] = ()  # files in the folder that the gallery did not write, kept
    unchanged: tuple[str, ...] = ()  # specs whose inputs were unchanged: their files kept
    removed: tuple[str, ...] = ()  # specs of the previous gallery that are gone

    @property
    def rendered(self) -> tuple[str, ...]:
        """The specs rendered afresh (failures included)."""
        unchanged = set(self.unchanged)
        return tuple(e.name for e in self.entries if e.name not in unchanged)

    @property
    def failed(self) -> tuple[Entry, ...]:
        """The entries of the specs that failed: not rendered, or failing their checks."""
        return tuple(e for e in self.entries if not e.ok)


def build(
    paths: Iterable[str | Path] = ("specs",),
    out_dir: str | Path = "outputs",
    jobs: int | None = None,
    progress: Progress | None = None,
    accept_failures: bool = False,
    *,
    limits: Limits = DEFAULT,
    full: bool = False,
    extras: bool = True,
    compare: Callable[[Path], Any] | None = None,
) -> GalleryResult:
    """Render every spec found in ``paths`` into a fresh gallery at ``out_dir``.

    A spec whose inputs (:mod:`lsyspipe.digests`) are those its entry in the previous
    gallery was made from keeps its files; the others are rendered, all of them with
    ``full``. ``out_dir`` is replaced as a whole, so it must be missing, empty, or a gallery
    already. A build in which a spec failed (did not render, or fails a check of its
    ``expect`` block) puts no gallery in place, keeping the previous one, unless
    ``accept_failures`` (the result says which). Each spec has the limits'
    ``worker_seconds`` to render;
    without ``extras``, the SVG, the pictures of :data:`UNCOMPARED` and the page are not
    made (what ``gallery --check`` builds: the pictures of :data:`COMPARED` and the metrics
    the page shows). ``compare(folder)``, where given, is run in the worker on a spec's fresh
    files; what it returns is the entry's ``compared``.
    """
    out = Path(out_dir)
    files = _files_to_build(paths, out)
    with _locked(out):
        _remove_leftovers(out)
        made_from = input_digests(files)
        previous = {} if full else previous_digests(out)
        staging = _scratch(out, "staging")
        try:
            reused = _reuse(files, made_from, previous, out, staging, extras)
            fresh = [f for f in files if f.stem not in reused]
            task = (limits, extras, compare)
            rendered = _render_all(fresh, staging, jobs, progress, limits, task)
            entries = [entry for _, entry in _paired(files, rendered, reused)]
            if progress:
                for done, name in enumerate(sorted(reused), start=len(fresh) + 1):
                    progress(reused[name], done, len(files))
            _write_index(staging, entries, made_from, page=extras)
            kept = any(not e.ok for e in entries) and not accept_failures
            foreign: list[str] = []
            if kept:
                shutil.rmtree(staging)
            else:
                foreign = _carry_foreign_files(out, staging)
                _swap_into_place(staging, out)
        except BaseException:
            shutil.rmtree(staging, ignore_errors=True)
            raise
    return GalleryResult(
        out,
        tuple(entries),
        replaced=not kept,
        kept=tuple(foreign),
        unchanged=tuple(sorted(reused)),
        removed=tuple(sorted(set(previous) - {f.stem for f in files})),
    )


def _files_to_build(paths: Iterable[str | Path], out: Path) -> list[Path]:
    """The spec files of ``paths``, refused before any work where ``out`` cannot be a
    gallery, two specs share a name, or there are none."""
    _check_replaceable(out)
    files = spec_files(paths)
    _check_unique_names(files)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputError(out.parent, os_reason(error)) from None
    return files


def spec_files(paths: Iterable[str | Path]) -> list[Path]:
    """The spec files named or found in the folders ``paths`` names, refused where there
    are none: what a build or a check of a gallery is made of."""
    files = find_spec_files(paths)
    if not files:
        raise LsysError(f"no spec files (*.yaml) in {', '.join(map(str, paths))}")
    return files


def _paired(
    files: Sequence[Path], rendered: Sequence[Entry], reused: dict[str, Entry]
) -> list[tuple[Path, Entry]]:
    """Each file with its entry, in the files' order."""
    fresh = iter(rendered)
    return [(f, reused[f.stem] if f.stem in reused else next(fresh)) for f in files]


def input_digests(files: Sequence[Path]) -> dict[str, str]:
    """Each spec's digest of what its entry is made from, by the spec's name (its stem)."""
    code, tools = digests.code_digest(), digests.toolchain()
    found = {}
    for file in files:
        try:
            data = read_input(file, MAX_FILE_BYTES, "spec file")
        except LsysError:
            continue  # rendered, and its error said, like any spec that does not load
        found[file.stem] = digests.spec_digest(data, code, tools)
    return found


def previous_digests(out: Path) -> dict[str, str]:
    """The digests a gallery's manifest records (nothing where there is no gallery, or its
    manifest is not one this version wrote)."""
    try:
        manifest = json.loads(read_input(out / MANIFEST, MAX_KEPT_FILE, "manifest"))
    except (LsysError, ValueError, UnicodeDecodeError):
        return {}
    made_from = manifest.get("made_from") if isinstance(manifest, dict) else None
    if not isinstance(made_from, dict):
        return {}
    return {k: v for k, v in made_from.items() if isinstance(k, str) and isinstance(v, str)}


def _reuse(
    files: Sequence[Path],
    made_from: dict[str, str],
    previous: dict[str, str],
    out: Path,
    staging: Path,
    extras: bool,
) -> dict[str, Entry]:
    """The entries of the previous gallery whose inputs are unchanged, their files copied
    (linked where the file system allows) into ``staging``."""
    reused = {}
    for file in files:
        name = file.stem
        if name not in made_from or previous.get(name) != made_from[name]:
            continue
        wanted = [f.format(name=name) for f in SPEC_FILES if extras or f not in UNCOMPARED]
        folder = out / name
        try:
            metrics = json.loads(read_input(folder / "metrics.json", MAX_KEPT_FILE, "metrics"))
            if not all((folder / f).is_file() for f in wanted) or not isinstance(metrics, dict):
                continue
            (staging / name).mkdir(parents=True)
            for f in wanted:
                _link_or_copy(folder / f, staging / name / f)
        except (OSError, LsysError, ValueError, UnicodeDecodeError):
            shutil.rmtree(staging / name, ignore_errors=True)
            continue  # made afresh, as if it had changed
        reused[name] = Entry(name, str(file), metrics)
    return reused


def _link_or_copy(source: Path, target: Path) -> None:
    """``target`` the same file as ``source``: a hard link, or a copy."""
    try:
        os.link(source, target)
    except OSError:
        shutil.copy2(source, target)


def _carry_foreign_files(out: Path, staging: Path) -> list[str]:
    """Copy into the new gallery every file of the old one that the gallery did not write
    (a picture ``render`` put there, a note), so that replacing the folder loses none of
    them; their paths, relative to ``out``."""
    if not out.is_dir():
        return []
    carried = []
    for path in sorted(out.rglob("*")):
        relative = path.relative_to(out)
        if path.is_dir() or _written_by_gallery(relative):
            continue
        target = staging / relative
        if target.exists():
            continue
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(path, target, follow_symlinks=False)
        except OSError as error:
            reason = f"cannot be kept in the new gallery: {os_reason(error)}"
            raise OutputError(path, reason) from None
        carried.append(str(relative))
    return carried


def _written_by_gallery(relative: Path) -> bool:
    """Whether a file at ``relative`` in a gallery is one the gallery (or its check) writes."""
    parts = relative.parts
    if parts[0] == DIFF_FOLDER or parts[0].startswith(SCRATCH):
        return True
    if len(parts) == 1:
        return parts[0] in ("index.html", MANIFEST)
    return len(parts) == 2 and parts[1] in [f.format(name=parts[0]) for f in SPEC_FILES]


def _check_unique_names(files: Sequence[Path]) -> None:
    """Two files of one stem would be rendered into one folder: refuse before any work."""
    seen: dict[str, Path] = {}
    for file in files:
        if file.stem in seen:
            raise LsysError(
                f"{seen[file.stem]} and {file} are both named {file.stem!r}: a gallery holds "
                "one spec of a name; rename or leave out one of them"
            )
        seen[file.stem] = file


#: Scratch folders beside the gallery start with this (and .gitignore names it).
SCRATCH = ".lsyspipe-"


def _scratch(out: Path, kind: str) -> Path:
    try:
        return Path(tempfile.mkdtemp(prefix=f"{SCRATCH}{kind}-{out.name}-", dir=out.parent))
    except OSError as error:
        raise OutputError(out.parent, os_reason(error)) from None


def _remove_leftovers(out: Path) -> None:
    """Scratch folders of earlier builds into ``out`` that were killed before they could
    clean up (the lock says no build is running)."""
    for kind in ("staging", "old"):
        for folder in out.parent.glob(f"{SCRATCH}{kind}-{out.name}-*"):
            shutil.rmtree(folder, ignore_errors=True)


@contextlib.contextmanager
def _locked(out: Path) -> Iterator[None]:
    """Hold the lock of ``out`` for a build: a second build into it is refused at once.

    The lock is the folder that holds ``out`` (the one the swap writes to), so that no lock
    file is left behind; while one build runs, another into a gallery of that folder is
    refused too."""
    try:
        descriptor = os.open(out.parent, os.O_RDONLY | os.O_DIRECTORY)
    except OSError as error:
        raise OutputError(out.parent, os_reason(error)) from None
    try:
        fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(descriptor)
        raise LsysError(
            f"another build is writing a gallery in {out.parent}: wait for it to finish"
        ) from None
    try:
        yield
    finally:
        os.close(descriptor)  # releases the lock


def _check_replaceable(out: Path) -> None:
    """Refuse, before any work, a folder that is not a gallery or cannot be replaced."""
    if out.exists() and not out.is_dir():
        raise LsysError(f"{out} is a file, not a gallery folder")
    for folder in (out, out.parent):  # renaming a folder writes to both
        if folder.exists() and not os.access(folder, os.W_OK):
            raise OutputError(folder, "not writable, so the gallery cannot be put in place")
    if out.is_dir() and any(out.iterdir()) and not (out / MANIFEST).exists():
        raise LsysError(
            f"{out} is not empty and holds no {MANIFEST}: it is not a gallery, so it is left "
            "alone; name another folder with -o"
        )


def _render_all(
    files: Sequence[Path],
    staging: Path,
    jobs: int | None,
    progress: Progress | None,
    limits: Limits,
    task: tuple[Any, ...],
) -> list[Entry]:
    """Render ``files`` into ``staging`` in at most ``jobs`` isolated workers (default one
    a processor), in the files' order; ``task`` is the rest of :func:`_render_one`'s
    arguments. Each spec is loaded here, as a worker is ready for it: one that does not
    load is its error without a worker, and the workers, sent the text that loaded, never
    import the schema's library (loading the first while they start costs nothing)."""
    if not files:
        return []
    entries: dict[int, Entry] = {}
    done = 0

    def finished(index: int, entry: Entry) -> None:
        nonlocal done
        entries[index], done = entry, done + 1
        if progress:
            progress(entry, done, len(files))

    sent: list[int] = []  # the files' indices, in the order their tasks were taken

    def loaded() -> Iterator[tuple[Any, ...]]:
        for index, file in enumerate(files):
            try:
                _, text = load_spec_text(file)
            except LsysError as error:
                finished(index, Entry(file.stem, str(file), error=str(error)))
                continue
            sent.append(index)
            yield (str(file), text, str(staging), *task)

    jobs = min(jobs or os.cpu_count() or 1, len(files))
    for taken, outcome in workers.run_isolated(_render_one, loaded(), jobs, limits=limits):
        index = sent[taken]
        file = files[index]
        if isinstance(outcome, workers.Failure):
            finished(index, Entry(file.stem, str(file), error=f"{file}: {outcome.reason}"))
        else:
            finished(index, outcome)
    return [entries[i] for i in range(len(files))]


def _render_one(
    file: str,
    text: str,
    staging: str,
    limits: Limits,
    extras: bool = True,
    compare: Callable[[Path], Any] | None = None,
) -> Entry:
    """Worker: everything the gallery shows of one spec, from the ``text`` its caller
    loaded it from. Runs in a pool process."""
    try:
        spec = loads(text, file=file, stem=Path(file).stem, schema_checked=True)
    except LsysError as error:  # its caller loaded it: this would be a bug
        return Entry(Path(file).stem, file, error=str(error))
    folder = Path(staging) / spec.name
    try:
        metrics = _render_spec(spec, folder, limits, extras)
    except LsysError as error:
        return Entry(spec.name, file, error=str(error))
    return Entry(spec.name, file, metrics, compared=compare(folder) if compare else None)


def _render_spec(spec: Spec, folder: Path, limits: Limits, extras: bool = True) -> dict[str, Any]:
    """Every file of one spec's entry (the SVG, the plot and the animation only with
    ``extras``); its metrics, which hold everything the page shows of it."""
    from . import drawer, measure
    from .render import png_bytes, png_drawing, svg_document, svg_strip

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
    strip = svg_strip(
        [drawings[n] for n in shown], replace(style, size=STRIP_PANEL), [f"n = {n}" for n in shown]
    )
    write_atomic(folder / f"{spec.name}-strip.png", png_bytes(strip))
    rows = measure.measure_drawings(spec, [symbols for symbols, _ in drawn], drawings)
    metrics = _metrics(spec, rows, drawing)
    metrics["words"] = _words(spec, [symbols for symbols, _ in drawn]) if drawing.is_empty else None
    if extras:
        from . import animate

        write_atomic(folder / f"{spec.name}-plot.png", _plot(spec, rows, metrics))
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
    from .rewrite import expand

    shown = []
    for n in strip_depths(spec.iterations):
        if lengths[n] > 1_000_000:
            break
        word = expand(spec, n)
        text = word.decode("ascii") if isinstance(word, bytes) else word.text()
        cut = text[:WORD_CHARACTERS] + ("…" if len(text) > WORD_CHARACTERS else "")
        shown.append({"n": n, "symbols": lengths[n], "text": cut})
    return shown


def strip_depths(depth: int) -> list[int]:
    """The iterations a strip of a spec drawn to ``depth`` shows: 0 .. ``depth``, evenly
    spaced where there are more than :data:`STRIP_DEPTH` of them, so the strip spans them.

    >>> strip_depths(3), strip_depths(30)
    ([0, 1, 2, 3], [0, 6, 12, 18, 24, 30])
    """
    if depth <= STRIP_DEPTH:
        return list(range(depth + 1))
    return [(k * depth + STRIP_DEPTH // 2) // STRIP_DEPTH for k in range(STRIP_DEPTH + 1)]


def _metrics(spec: Spec, rows: list[measure.Row], drawing: Geometry) -> dict[str, Any]:
    from . import measure, predict, verify
    from .geometry import fingerprint

    similarity = predict.similarity_dimension(spec)
    box = measure.box_dimension(drawing)
    divider = measure.divider_lengths(drawing)
    divider_fit = measure.divider_dimension(drawing, divider)  # the walk made once
    checks = verify.verify(spec)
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


def _plot(spec: Spec, rows: list[measure.Row], metrics: dict[str, Any]) -> bytes:
    """Two log-log panels: drawn length against step size over the iterations (against the
    iteration where the step stays the same), and the divider's measured length against its
    ruler at the default depth; each with its fitted line and, where the growth matrix gives
    a similarity dimension D, the slope 1 - D it predicts."""
    from . import chart

    similarity = metrics["similarity_dimension"]
    lengths = _lengths_panel(spec, rows, similarity)
    if metrics["divider"] is None:  # not one connected path: no divider panel at all
        return chart.png(lengths)
    return chart.png(lengths, _divider_panel(spec, metrics, similarity))


def _lengths_panel(spec: Spec, rows: list[measure.Row], similarity: float | None) -> chart.Panel:
    """Drawn length over the iterations: against the step where it shrinks, with the slope
    1 - D through the last point; else against n."""
    from . import chart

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

    from . import chart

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


def _swap_into_place(staging: Path, out: Path) -> None:
    """Put the finished gallery where the old one was; the old one goes only then."""
    try:
        os.chmod(staging, 0o755)
        if not out.exists():
            os.replace(staging, out)
            return
        old = _scratch(out, "old")
        try:
            os.replace(out, old / out.name)
            os.replace(staging, out)
        except BaseException:  # an OSError, or Ctrl-C between the two: no gallery at out
            if not out.exists():
                os.replace(old / out.name, out)  # the previous gallery back where it was
            old.rmdir()
            raise
        shutil.rmtree(old)
    except OSError as error:
        raise OutputError(out, os_reason(error)) from None


def _write_index(
    folder: Path, entries: Sequence[Entry], made_from: dict[str, str], page: bool = True
) -> None:
    """The manifest (fingerprints, failures, what each entry was made from) and, with
    ``page``, the page."""
    manifest = {
        "lsyspipe": __version__,
        "specs": {e.name: e.metrics["fingerprint"] for e in entries if e.metrics},
        "failed": {e.name: e.problem for e in entries if not e.ok},
        "made_from": {e.name: made_from[e.name] for e in entries if e.ok and e.name in made_from},
        "code": digests.code_digest(),
        "toolchain": digests.toolchain(),
    }
    write_atomic(folder / MANIFEST, json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    if page:
        write_atomic(folder / "index.html", index_html(entries))


def index_html(entries: Sequence[Entry]) -> str:
    """The gallery page, from ``templates/index.html``: a summary table, then one card per
    spec that rendered (those failing a check marked so), then the specs that did not."""
    return _page_template().render(
        specs=[e.metrics for e in entries if e.metrics],
        failed=[e for e in entries if not e.rendered],
        version=__version__,
    )


def spec_html(metrics: dict[str, Any]) -> str:
    """What the page shows of one spec (its row of the table and its card), from its
    metrics: what ``gallery --check`` compares besides the pictures."""
    macros = _page_template().environment.get_template("spec.html").module
    return str(macros.row(metrics)) + str(macros.card(metrics))  # type: ignore[attr-defined]


def page_differences(before: dict[str, Any], after: dict[str, Any]) -> list[str]:
    """The fields of a spec's metrics whose change alters what the page shows of it (a
    field of ``summary`` by its own name): empty where the page shows the same."""
    shown = spec_html(before)
    if spec_html(after) == shown:
        return []
    fields = []
    for key in sorted(set(before) | set(after)):
        if key == "summary" and isinstance(before.get(key), dict):
            parts = set(before[key]) | set(after.get(key) or {})
            for part in sorted(parts):
                summary = {**before[key], part: (after.get(key) or {}).get(part)}
                if spec_html({**before, key: summary}) != shown:
                    fields.append(part)
        elif spec_html({**before, key: after.get(key)}) != shown:
            fields.append(key)
    return fields or ["the page"]


@functools.cache
def _page_template() -> jinja2.Template:
    """The page's template, escaping every value it is given (jinja2's autoescape)."""
    import jinja2

    environment = jinja2.Environment(
        loader=jinja2.PackageLoader("lsyspipe", "templates"),
        autoescape=True,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        undefined=jinja2.StrictUndefined,
    )
    environment.filters.update(num=_num, stated=_stated_text, thousands="{:,}".format)
    return environment.get_template("index.html")


def _num(value: float | None, digits: int = 4) -> str:
    """A measured number to ``digits`` significant digits, or ``-``."""
    return "-" if value is None else f"{value:.{digits}g}"


def _stated_text(stated: dict[str, Any] | None) -> str:
    """A stated number as the spec wrote it, or ``-``."""
    return "-" if stated is None else str(stated["text"])
