"""The Python API of lsyspipe; the CLI is a thin face of these functions.

>>> from lsyspipe import pipeline
>>> spec = pipeline.load("specs/koch-curve.yaml")            # doctest: +SKIP
>>> result = pipeline.render(spec, n=4, out_dir="outputs")   # doctest: +SKIP
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypedDict, Unpack

from . import folders
from .errors import Advice, ExpansionLimitError, LsysError, Problem, SpecError, SpecValidationError
from .files import write_atomic
from .limits import DEFAULT, Limits
from .results import Drawing, Rendered, Strip

# Only what every command needs: each function imports the stages it runs, so that
# `lsyspipe validate` never loads numpy or cairo.
from .rewriting import budget
from .spec import find_spec_files, load_spec_text
from .spec.model import Spec
from .spec.validation import checked_size

if TYPE_CHECKING:  # the types of the stages' results
    from . import gallery
    from .drawing.geometry import Geometry
    from .exchange import fractint
    from .gallery import regress
    from .measurement import measure, verify
    from .pictures import animate as animate_stage
    from .pictures.animate import Animation
    from .rewriting import rewrite

__all__ = [
    "DEFAULT_RENDERS",
    "DEFAULT_SPECS",
    "FORMATS",
    "AnimationOptions",
    "Drawing",
    "Rendered",
    "SpecLike",
    "Strip",
    "Validation",
    "animate",
    "animation",
    "as_spec",
    "build_gallery",
    "check_gallery",
    "checks",
    "counts",
    "draw",
    "expand",
    "export",
    "import_fractint",
    "load",
    "loads",
    "measure_notes",
    "measure_spec",
    "plot",
    "plot_figures",
    "render",
    "show",
    "strip",
    "sweep",
    "validate",
    "verify_paths",
    "word_pieces",
    "write_plot",
]

DEFAULT_SPECS = Path(folders.SPECS)
#: Where ``render`` writes by default: not the gallery, which is rebuilt as a whole.
DEFAULT_RENDERS = Path(folders.RENDERS)
FORMATS = ("svg", "png")
#: Exact counts are printed in full: at most this many digits (Python prints 4,300 at most).
MAX_COUNT_DIGITS = 4_000
MAX_COUNT = 10**MAX_COUNT_DIGITS


@dataclass(frozen=True)
class Validation:
    """What :func:`validate` found: the specs that loaded, every problem of the others, and
    the notes on those that loaded (:mod:`lsyspipe.spec.advice`: likely mistakes, and the house
    rules of the bundled specs, which are problems with ``strict``)."""

    specs: tuple[Spec, ...]
    problems: tuple[Problem, ...]
    files: int
    failed_files: tuple[str, ...] = field(default=())
    notes: tuple[Problem, ...] = field(default=())

    @property
    def ok(self) -> bool:
        """Whether no spec had a problem."""
        return not self.problems


def load(path: str | Path) -> Spec:
    """The spec at ``path``, checked (a :class:`~lsyspipe.errors.SpecError` otherwise)."""
    return _load_text(path)[0]


def loads(source: str | Mapping[str, Any], file: str = "<string>") -> Spec:
    """The spec written as YAML ``source``, or given as a mapping of its fields (what the
    YAML would hold), checked as a file is; ``file`` names it in the errors.

    >>> loads("name: koch\\naxiom: F\\nrules: {F: F+F--F+F}\\nangle: 60").name
    'koch'
    >>> loads({"name": "algae", "axiom": "A", "rules": {"A": "AB", "B": "A"}}).axiom
    'A'
    """
    from .spec import loads as load_text

    if isinstance(source, Mapping):
        import yaml

        source = yaml.safe_dump(dict(source), sort_keys=False, allow_unicode=True)
    return load_text(source, file=file)


#: What every function here that takes a spec takes: a :class:`~lsyspipe.spec.model.Spec`, the
#: path of a spec file, YAML text (a string with a line break or a colon, and not a file's
#: name), or a mapping of the spec's fields.
SpecLike = Spec | str | Path | Mapping[str, Any]


def as_spec(spec: SpecLike) -> Spec:
    """``spec`` as a :class:`~lsyspipe.spec.model.Spec` (see :data:`SpecLike`), loaded and
    checked where it is not one already."""
    if isinstance(spec, Spec):
        return spec
    if isinstance(spec, Mapping):
        return loads(spec)
    if isinstance(spec, str) and ("\n" in spec or ":" in spec) and not Path(spec).is_file():
        return loads(spec)
    return load(spec)


#: How the loader words ``iterations`` over the schema's maximum (the budgets then say
#: nothing: the spec is not built).
_TOO_MANY = "more iterations than a spec may ask for"


def _load_text(path: str | Path) -> tuple[Spec, str]:
    """:func:`~lsyspipe.spec.load_spec_text`, an ``iterations`` over the schema's maximum
    saying the deepest depth that fits the budgets (found by loading the spec at depth 0)."""
    try:
        return load_spec_text(path)
    except SpecValidationError as error:
        over = [p for p in error.problems if p.field == ("iterations",) and _TOO_MANY in p.message]
        if not over:
            raise
        fits = budget.deepest_within_schema(Path(path), over[0])
        if fits is None:
            raise
        said = f"{over[0].message}; the deepest that fits the budgets is {fits}: lower it to {fits}"
        problems = [replace(p, message=said) if p is over[0] else p for p in error.problems]
        raise SpecValidationError(problems) from None


def _depth(spec: Spec, n: int | None, limits: Limits, drawing: bool = True) -> int:
    """``n``, or the spec's ``iterations`` where it is None, refused before any work where
    it is over the budget for drawing it (expanding it, without ``drawing``), naming the
    deepest that fits (located in the spec, for its ``iterations``)."""
    if n is not None:
        budget.check_requested(spec, n, limits=limits, drawing=drawing)
        return n
    budget.check_iterations(spec, limits=limits, drawing=drawing)
    return spec.iterations


def validate(
    paths: Iterable[str | Path] = (DEFAULT_SPECS,),
    *,
    limits: Limits = DEFAULT,
    strict: bool = False,
) -> Validation:
    """Load every spec file named or found in the folders named, collecting all problems:
    what the loader finds, and a spec's ``iterations`` over the budgets (what every command
    that draws it would refuse); and the notes of :mod:`lsyspipe.spec.advice` on those that
    load. With ``strict``, a house rule of the bundled specs that a spec misses (a
    description, an ``expect`` block...) is a problem, not a note."""
    from .spec import advice

    files = find_spec_files(paths)
    specs: list[Spec] = []
    problems: list[Problem] = []
    notes: list[Problem] = []
    failed: list[str] = []
    for file in files:
        try:
            spec, text = _load_text(file)
            budget.check_spec_depths(spec, limits=limits)
        except SpecError as error:
            problems += error.problems
            failed.append(str(file))
            continue
        specs.append(spec)
        notes += advice.notes(spec)
        house = advice.house_rules(spec, text)
        if strict and house:
            problems += house
            failed.append(str(file))
        else:
            notes += house
    return Validation(tuple(specs), tuple(problems), len(files), tuple(failed), tuple(notes))


def expand(spec: SpecLike, n: int | None = None, *, limits: Limits = DEFAULT) -> rewrite.Word:
    """The word after ``n`` iterations (default the spec's ``iterations``), refused past
    the limits."""
    spec = as_spec(spec)
    from .rewriting import rewrite

    return rewrite.expand_checked(spec, _depth(spec, n, limits, drawing=False), limits)


def word_pieces(
    spec: SpecLike, n: int | None = None, *, limits: Limits = DEFAULT
) -> Iterator[bytes]:
    """The word after ``n`` iterations (default the spec's ``iterations``) as consecutive
    pieces of text, for writing: a deterministic context-free word as its derivation's
    memoised subtrees, never joined (no copy of the whole word is made); any other word
    whole, its modules written out."""
    spec = as_spec(spec)
    from .rewriting import rewrite

    depth = _depth(spec, n, limits, drawing=False)
    if spec.stochastic or spec.general:
        word = rewrite.expand_checked(spec, depth, limits)
        yield word if isinstance(word, bytes) else word.text().encode("ascii")
        return
    yield from rewrite.expand_chunks(spec, depth, join=False)  # checked by _depth


def counts(spec: SpecLike, n: int, *, limits: Limits = DEFAULT) -> dict[str, int]:
    """How many of each symbol the word after ``n`` iterations holds.

    Deterministic context-free systems are answered exactly by the growth matrix, without
    expanding, for any n; the others count the expanded word (modules by their symbol).
    """
    spec = as_spec(spec)
    from .rewriting import growth

    if spec.predictable:
        depth = growth.effective_depth(spec, n)
        longest, where = growth.max_word_length(spec, depth, stop_above=MAX_COUNT)
        if longest > MAX_COUNT:
            raise ExpansionLimitError(
                f"{spec.name}: the word at n={where:,} has more than {MAX_COUNT_DIGITS:,} "
                "digits of symbols: too many to count exactly and print",
                predicted=longest,
                budget=MAX_COUNT,
                advice=Advice("n"),
            )
        return {s: c for s, c in growth.symbol_counts(spec, depth).items() if c}
    word = expand(spec, n, limits=limits)
    symbols = word.decode("ascii") if isinstance(word, bytes) else word.symbols
    return dict(sorted(Counter(symbols).items()))


def draw(spec: SpecLike, n: int, *, limits: Limits = DEFAULT) -> Geometry:
    """The geometry of iteration ``n`` (composed from the iteration before where that
    applies, see :mod:`lsyspipe.drawing.drawer`), refused before any work where the growth matrix
    says it would take more than the limits allow."""
    from .drawing import drawer

    return drawer.drawing(drawer.plan(as_spec(spec), n, limits=limits))[1]


def show(spec: SpecLike, n: int | None = None, *, limits: Limits = DEFAULT) -> Drawing:
    """``spec`` drawn at ``n`` (default its iterations), to display in a notebook:
    ``lsyspipe.show("specs/koch-snowflake.yaml")``."""
    from .drawing import drawer

    planned = drawer.plan(as_spec(spec), n, limits=limits)
    return Drawing(planned.spec, planned.depth, drawer.drawing(planned)[1])


def strip(
    spec: SpecLike, n: int | None = None, panel: int = 200, *, limits: Limits = DEFAULT
) -> Strip:
    """Iterations 0..``n`` of ``spec`` side by side, each in a square of ``panel`` pixels;
    by default those of the gallery's strip (0 to the spec's iterations, at most six of
    them, evenly spaced)."""
    from .drawing import drawer
    from .gallery import strip_depths
    from .pictures.render import svg_strip

    spec = as_spec(spec)
    planned = drawer.plan(spec, n, limits=limits)
    shown = strip_depths(planned.depth) if n is None else list(range(planned.depth + 1))
    if spec.general:  # each word from the one before: every iteration is made
        every = [g for _, g in drawer.drawings(planned)]
        drawings = [every[k] for k in shown]
    else:  # only the iterations shown
        drawings = [drawer.drawing(planned, k)[1] for k in shown]
    style = replace(spec.style, size=checked_size(panel))
    return Strip(svg_strip(drawings, style, [f"n = {k}" for k in shown]))


def render(
    spec: SpecLike,
    n: int | None = None,
    out_dir: str | Path = DEFAULT_RENDERS,
    formats: Sequence[str] = FORMATS,
    size: int | None = None,
    *,
    limits: Limits = DEFAULT,
) -> Rendered:
    """Draw iteration ``n`` (default the spec's ``iterations``) into
    ``out_dir/NAME/NAME-nN.svg`` and ``.png``, ``size`` pixels on the longest side (default
    the spec's ``render.size``)."""
    from .drawing import drawer

    spec = as_spec(spec)
    from .pictures.render import svg_document, write_png, write_svg

    unknown = sorted(set(formats) - set(FORMATS))
    if unknown:
        raise LsysError(f"unknown format {', '.join(unknown)} (formats: {', '.join(FORMATS)})")
    if size is not None:
        spec = replace(spec, style=replace(spec.style, size=checked_size(size)))
    planned = drawer.plan(spec, n, limits=limits)
    depth, geometry = planned.depth, drawer.drawing(planned)[1]
    note = spec.empty_note
    stem = Path(out_dir) / spec.name / f"{spec.name}-n{depth}"
    paths = []
    if "svg" in formats:
        title = f"{spec.display_title}, n = {depth}"
        svg = svg_document(geometry, spec.style, title=title, empty_note=note)
        paths.append(write_svg(stem.with_suffix(".svg"), svg))
    if "png" in formats:
        paths.append(write_png(stem.with_suffix(".png"), geometry, spec.style, note))
    return Rendered(spec, depth, geometry, tuple(paths))


def measure_spec(
    spec: SpecLike,
    max_n: int | None = None,
    dimension: bool = False,
    *,
    limits: Limits = DEFAULT,
    progress: measure.Progress | None = None,
) -> list[measure.Row]:
    """The measurements of iterations 0..max_n (see
    :func:`lsyspipe.measurement.measure.measure`)."""
    spec = as_spec(spec)
    from .measurement import measure

    return measure.measure(spec, max_n, dimension, limits=limits, progress=progress)


def measure_notes(
    spec: SpecLike, rows: Sequence[measure.Row], max_n: int | None = None
) -> list[str]:
    """What a reader of :func:`measure_spec`'s rows should know, one line each (see
    :func:`lsyspipe.measurement.measure.notes`)."""
    from .measurement import measure

    return measure.notes(as_spec(spec), rows, max_n)


def build_gallery(
    paths: Iterable[str | Path] = (DEFAULT_SPECS,),
    out_dir: str | Path = folders.GALLERY,
    jobs: int | None = None,
    progress: gallery.Progress | None = None,
    accept_failures: bool = False,
    *,
    limits: Limits = DEFAULT,
    full: bool = False,
    sweep_progress: Callable[[gallery.Family, int, int], None] | None = None,
) -> gallery.GalleryResult:
    """Render the specs found in ``paths`` into the gallery ``out_dir``, keeping the entries
    whose inputs are unchanged (all rendered with ``full``); see
    :func:`lsyspipe.gallery.build`. A gallery of the bundled specs holds the bundled
    sweeps' pages too (``sweeps/NAME/``, their unchanged rows reused), ``sweep_progress``
    told of each."""
    from . import gallery

    families = None
    sweeps = sorted(Path(folders.SWEEPS).glob("*.yaml"))
    bundled = Path(DEFAULT_SPECS).resolve()
    if sweeps and all(Path(p).resolve() == bundled for p in paths):
        from .sweep import report

        def families(folder: Path, previous: Path | None) -> list[gallery.Family]:
            return report.into_gallery(
                sweeps, folder, previous, jobs=jobs, limits=limits, progress=sweep_progress
            )

    return gallery.build(
        paths,
        out_dir,
        jobs,
        progress,
        accept_failures=accept_failures,
        limits=limits,
        full=full,
        families=families,
    )


def check_gallery(
    paths: Iterable[str | Path] = (DEFAULT_SPECS,),
    baseline: str | Path = folders.GALLERY,
    jobs: int | None = None,
    progress: gallery.Progress | None = None,
    *,
    limits: Limits = DEFAULT,
    full: bool = False,
) -> regress.CheckReport:
    """Compare the specs whose inputs changed (all of them with ``full``) with the gallery
    ``baseline`` (see :func:`lsyspipe.gallery.regress.check`)."""
    from .gallery import regress

    return regress.check(paths, baseline, jobs, progress, limits=limits, full=full)


class AnimationOptions(TypedDict, total=False):
    """What an animation may be asked for, by keyword (see
    :class:`lsyspipe.pictures.animate.Request`):
    ``mode``, ``fmt``, ``fps``, ``seconds`` and ``size``."""

    mode: str
    fmt: str
    fps: float | None
    seconds: float | None
    size: int | None


def animation(
    spec: SpecLike,
    n: int | None = None,
    *,
    limits: Limits = DEFAULT,
    **options: Unpack[AnimationOptions],
) -> Animation:
    """``spec`` growing to iteration ``n`` (default its ``iterations``), or iteration ``n``
    being drawn (``mode="drawing"``), as a GIF, an APNG or an animated SVG (see
    :mod:`lsyspipe.pictures.animate`); a notebook plays it."""
    from .drawing import drawer

    spec = as_spec(spec)
    from .pictures import animate as animation_stage

    return animation_stage.animate(drawer.plan(spec, n, limits=limits), _request(options))


def _request(options: AnimationOptions) -> animate_stage.Request:
    """The animation ``options`` ask for, its size checked."""
    from .pictures.animate import DEFAULT_SIZE, Request

    size = options.get("size")
    return Request(
        options.get("mode", "iterations"),
        options.get("fmt", "gif"),
        options.get("fps"),
        options.get("seconds"),
        DEFAULT_SIZE if size is None else checked_size(size),
    )


def animate(
    spec: SpecLike,
    n: int | None = None,
    out_dir: str | Path = DEFAULT_RENDERS,
    *,
    limits: Limits = DEFAULT,
    **options: Unpack[AnimationOptions],
) -> Path:
    """:func:`animation` written to ``out_dir/NAME/NAME-nN-MODE.gif`` (``.png`` for an
    APNG, ``.svg``)."""
    from .drawing import drawer
    from .pictures import animate as animation_stage

    spec = as_spec(spec)
    planned, request = drawer.plan(spec, n, limits=limits), _request(options)
    made = animation_stage.animate(planned, request)
    stem = f"{spec.name}-n{planned.depth}-{request.mode}"
    path = Path(out_dir) / spec.name / f"{stem}{made.suffix}"
    return write_atomic(path, made.data)


#: What ``export`` can write a spec as.
EXPORTS = ("python-turtle",)


def export(spec: SpecLike, n: int | None = None, to: str = "python-turtle") -> str:
    """``spec`` at iteration ``n`` (default its ``iterations``) as a program of ``to``: a
    standalone Python program drawing it with the standard library's turtle."""
    spec = as_spec(spec)
    from .exchange import export as exporter

    if to not in EXPORTS:
        raise LsysError(f"cannot export to {to!r} (exports: {', '.join(EXPORTS)})")
    depth = spec.iterations if n is None else n
    exporter.check(spec, depth)  # refused before drawing, with the reason
    bounds = draw(spec, depth).bounds()
    window = None if bounds is None else (bounds.xmin, bounds.ymin, bounds.xmax, bounds.ymax)
    return exporter.program(spec, depth, window)


def plot(
    spec: SpecLike,
    n: int | None = None,
    *,
    page: str = "a4",
    margin: str = "15mm",
    landscape: bool = False,
    sort: str = "greedy",
    speed: float = 40.0,
    limits: Limits = DEFAULT,
) -> Any:
    """Iteration ``n`` (default the spec's ``iterations``) as a pen plotter's page: a
    ``vpype.Document``, a layer per pen, its strokes ordered by ``sort`` (``none``,
    ``greedy``, ``two-opt``); its figures (:func:`plot_figures`) at ``speed`` mm/s. Needs
    the ``plot`` extra (vpype)."""
    spec = as_spec(spec)
    from .drawing import drawer
    from .exchange import plotter

    sheet = plotter.page(page, margin, landscape)
    planned = drawer.plan(spec, n, limits=limits)
    plotter.check_strokes(spec, planned.depth, None, sort, limits=limits)  # before drawing
    geometry = drawer.drawing(planned)[1]
    return plotter.plotted(spec, planned.depth, geometry, sheet, sort, speed, limits=limits)


def plot_figures(doc: Any) -> Any:
    """What plotting the page :func:`plot` made takes (``plotter.Figures``)."""
    from .exchange import plotter

    return doc.property(plotter.FIGURES)


def write_plot(doc: Any, path: str | Path, fmt: str = "svg", device: str | None = None) -> Path:
    """Write the page :func:`plot` made as ``fmt`` (``svg``, or ``hpgl`` for ``device``)."""
    from .exchange import plotter

    if fmt not in plotter.FORMATS:
        raise LsysError(f"cannot write {fmt!r} (formats: {', '.join(plotter.FORMATS)})")
    return write_atomic(path, plotter.written(doc, fmt, doc.property(plotter.SHEET), device))


def import_fractint(
    path: str | Path, out_dir: str | Path = folders.FRACTINT, only: Sequence[str] = ()
) -> list[fractint.Imported]:
    """Write a spec for each entry of the Fractint ``.l`` file ``path`` (or those in
    ``only``) into ``out_dir``; see :mod:`lsyspipe.exchange.fractint`."""
    from .exchange import fractint

    return fractint.import_file(path, out_dir, only)


def checks(spec: SpecLike, *, limits: Limits = DEFAULT) -> list[verify.Check]:
    """The checks of ``spec``'s ``expect`` block, in the order of the format."""
    from .measurement import verify

    return verify.verify(as_spec(spec), limits=limits)


def sweep(path: str | Path, out: str | Path = folders.SWEPT, **options: Any) -> Any:
    """The sweep file at ``path`` run into ``out/NAME`` with ``options`` (those of
    :func:`lsyspipe.sweep.run.run`): its rows, plots and page; its ``Outcome``."""
    from .sweep import model, report, run

    swept = model.load_sweep(path)
    done = run.run(swept, Path(out), **options)
    report.write_report(swept, done.folder, done.rows, done.found)
    return done


def verify_paths(
    paths: Iterable[str | Path] = (DEFAULT_SPECS,),
    *,
    limits: Limits = DEFAULT,
) -> tuple[list[verify.Check], Validation]:
    """Check the ``expect`` block of every spec found; specs that do not load are in the
    returned :class:`Validation`."""
    from .measurement import verify

    validation = validate(paths, limits=limits)
    return verify.verify_all(validation.specs, limits=limits), validation
