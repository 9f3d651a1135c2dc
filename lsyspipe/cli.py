"""``lsyspipe ...``: the command line, a thin face of :mod:`lsyspipe.pipeline`.

Each command parses its arguments, calls one pipeline function and prints what it returned.
Errors that lsyspipe raises on purpose are printed without a traceback (exit 1); bad usage
exits 2, as argparse does.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from . import __version__

DEFAULT_MAX_SYMBOLS = 200_000_000  # mirrors rewrite.DEFAULT_MAX_SYMBOLS; --help stays instant
DEFAULT_MAX_MEMORY = 2 << 30  # mirrors compose.DEFAULT_MAX_MEMORY


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="lsyspipe",
        description="A declarative pipeline for L-system fractals: each fractal is a YAML spec "
        "that lsyspipe validates, expands, draws and renders.",
    )
    parser.add_argument("--version", action="version", version=f"lsyspipe {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    validate = commands.add_parser(
        "validate",
        help="check spec files against the schema",
        description="Check spec files; print one line per error (file:line:column: field: "
        "message), or 'ok: N specs'. Exit 1 if any spec is wrong.",
    )
    validate.add_argument(
        "paths",
        nargs="*",
        default=["specs"],
        metavar="PATH",
        help="spec files or folders of them (default: specs/)",
    )

    expand = commands.add_parser(
        "expand",
        help="print the word after n iterations",
        description="Print the word of a spec after N iterations, or its symbol counts.",
    )
    expand.add_argument("spec", metavar="SPEC", help="a spec file")
    expand.add_argument(
        "-n", type=_natural, default=None, help="iterations (default: the spec's iterations)"
    )
    expand.add_argument(
        "--counts",
        action="store_true",
        help="print the count of each symbol as JSON instead of the word",
    )
    _add_budget(expand)

    render = commands.add_parser(
        "render",
        help="draw a spec as SVG and PNG",
        description="Draw iteration N of a spec into DIR/NAME/NAME-nN.svg and .png and print "
        "the paths written.",
    )
    render.add_argument("spec", metavar="SPEC", help="a spec file")
    render.add_argument(
        "-n", type=_natural, default=None, help="iterations (default: the spec's iterations)"
    )
    render.add_argument(
        "-o", "--out", default="outputs", metavar="DIR", help="output folder (default: outputs/)"
    )
    render.add_argument(
        "--format",
        default="svg,png",
        type=_formats,
        help="comma-separated formats: svg, png (default: svg,png)",
    )
    _add_budget(render)
    _add_memory(render)

    measure = commands.add_parser(
        "measure",
        help="measure length growth, dimensions, closure and area",
        description="One row per iteration 0..N: word length, segments and drawn length "
        "(measured, and predicted by the growth matrix), the length ratio L(n+1)/L(n) "
        "measured and predicted, the bounds, and the area of closed curves. Words over "
        "16,777,216 symbols are followed in pieces in bounded memory (rows marked *).",
    )
    measure.add_argument("spec", metavar="SPEC", help="a spec file")
    measure.add_argument(
        "--max-n",
        type=_natural,
        default=None,
        metavar="N",
        help="last iteration (default: the spec's iterations)",
    )
    measure.add_argument(
        "--dimension", action="store_true", help="also fit the box-counting and divider dimensions"
    )
    measure.add_argument("--json", action="store_true", help="print the rows as JSON")
    _add_budget(measure)

    verify = commands.add_parser(
        "verify",
        help="check that specs meet their expect blocks",
        description="Measure every stated expectation of each spec and print one line per "
        "check: spec, check, expected, measured, ok or FAIL. Exit 1 if any check fails.",
    )
    verify.add_argument(
        "paths",
        nargs="*",
        default=["specs"],
        metavar="PATH",
        help="spec files or folders of them (default: specs/)",
    )
    _add_budget(verify)
    _add_memory(verify)

    importer = commands.add_parser(
        "import",
        help="turn another program's L-system files into specs",
        description="Write one spec per entry of another program's L-system file.",
    )
    formats = importer.add_subparsers(dest="format", metavar="FORMAT", required=True)
    fractint = formats.add_parser(
        "fractint",
        help="Fractint's .l files",
        description="Translate each entry of a Fractint .l file into DIR/NAME.yaml (NAME: the "
        "entry's name in lower case, words joined by hyphens), its comments as the "
        "description. Fractint's commands map onto actions: F D draw, G M move, + - | \\nn "
        "/nn turn, ! swaps + and -, @nn @Inn @Qnn scale the step, Cnn <nn >nn pick colours "
        "of Fractint's default palette. An entry that cannot be expressed is reported with "
        "the reason and the others are written; exit 1 if any was not.",
    )
    fractint.add_argument("file", metavar="FILE", help="a Fractint .l file")
    fractint.add_argument(
        "-o", "--out", default="fractint", metavar="DIR", help="output folder (default: fractint/)"
    )
    fractint.add_argument(
        "--only",
        nargs="+",
        default=(),
        metavar="NAME",
        help="import only these entries (names in any case)",
    )

    gallery = commands.add_parser(
        "gallery",
        help="render every spec into a gallery (the regression baseline)",
        description="Render, measure and verify every spec into DIR (default outputs/): per "
        "spec an SVG and PNG, a strip of the first iterations, a plot and metrics.json, and "
        "an index.html. DIR is replaced as a whole when the new gallery is complete. With "
        "--check, render afresh into a temporary folder and compare with DIR instead.",
    )
    gallery.add_argument(
        "paths",
        nargs="*",
        default=["specs"],
        metavar="SPECS",
        help="spec files or folders of them (default: specs/)",
    )
    gallery.add_argument(
        "-o",
        "--out",
        default="outputs",
        metavar="DIR",
        help="the gallery folder (default: outputs/)",
    )
    gallery.add_argument(
        "--jobs",
        type=_natural,
        default=None,
        metavar="N",
        help="worker processes (default: the number of CPUs)",
    )
    _add_memory(gallery)
    mode = gallery.add_mutually_exclusive_group()
    mode.add_argument(
        "--check",
        action="store_true",
        help="compare a fresh rendering with DIR; write DIR/_diff/ and exit 1 on any change",
    )
    mode.add_argument(
        "--update",
        action="store_true",
        help="accept a fresh rendering as the new baseline even where specs failed "
        "(without it, a build with failures keeps the previous gallery)",
    )
    return parser


def _add_memory(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--max-memory",
        type=_bytes,
        default=DEFAULT_MAX_MEMORY,
        metavar="SIZE",
        help="refuse drawings that would take more memory, e.g. 512M, 8G (default: 2G)",
    )


def _add_budget(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--max-symbols",
        type=_natural,
        default=DEFAULT_MAX_SYMBOLS,
        metavar="N",
        help=f"refuse words longer than N symbols (default: {DEFAULT_MAX_SYMBOLS:,})",
    )


def _natural(text: str) -> int:
    try:
        value = int(text.replace("_", ""))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text} is negative")
    return value


def _bytes(text: str) -> int:
    """``512M``, ``2G``, ``1.5G`` or a number of bytes."""
    units = {"K": 1 << 10, "M": 1 << 20, "G": 1 << 30, "T": 1 << 40}
    cleaned = text.strip().upper().removesuffix("B").removesuffix("I")
    factor = units.get(cleaned[-1:], 1)
    try:
        value = float(cleaned[:-1] if cleaned[-1:] in units else cleaned) * factor
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a size (say 512M or 2G)") from None
    if not 0 < value < 1 << 60:
        raise argparse.ArgumentTypeError(f"{text!r} is not a size (say 512M or 2G)")
    return int(value)


def _formats(text: str) -> list[str]:
    formats = [f.strip().lower() for f in text.split(",") if f.strip()]
    unknown = sorted(set(formats) - {"svg", "png"})
    if unknown or not formats:
        raise argparse.ArgumentTypeError(f"formats are svg and png, not {text!r}")
    return formats


def main(argv: Sequence[str] | None = None) -> int:
    arguments = _parser().parse_args(argv)
    from .errors import LsysError  # after parsing: --help never loads numpy

    try:
        code: int = globals()[f"_{arguments.command}"](arguments)
    except LsysError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # `lsyspipe expand ... | head`
        _quiet_stdout()
        return 0
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except Exception as error:  # a bug: one line, reported as one, never hidden
        if os.environ.get("LSYSPIPE_DEBUG") == "1":
            traceback.print_exc()
        message = " ".join(str(error).split())[:300]
        print(
            f"internal error: {type(error).__name__}: {message} (lsyspipe {__version__}, please "
            "report; rerun with LSYSPIPE_DEBUG=1 for the traceback)",
            file=sys.stderr,
        )
        return 3
    return code


def _quiet_stdout() -> None:
    """After a closed pipe: send what is left of stdout nowhere, so that Python's flush at
    exit does not fail a second time."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)


def _validate(arguments: argparse.Namespace) -> int:
    from . import pipeline

    result = pipeline.validate(arguments.paths)
    for problem in result.problems:
        print(problem)
    if result.files == 0:
        print(f"no spec files in {', '.join(arguments.paths)}", file=sys.stderr)
        return 1
    if not result.ok:
        print(
            f"{len(result.problems)} error(s) in {len(result.failed_files)} of {result.files} specs"
        )
        return 1
    print(f"ok: {len(result.specs)} specs")
    return 0


def _expand(arguments: argparse.Namespace) -> int:
    from . import pipeline

    spec = pipeline.load(arguments.spec)
    n = spec.iterations if arguments.n is None else arguments.n
    if arguments.counts:
        print(json.dumps(pipeline.counts(spec, n, arguments.max_symbols)))
    else:
        word = pipeline.expand(spec, n, arguments.max_symbols)
        text = word.decode("ascii") if isinstance(word, bytes) else word.text()
        sys.stdout.write(text + "\n")
    return 0


def _render(arguments: argparse.Namespace) -> int:
    from . import pipeline

    spec = pipeline.load(arguments.spec)
    result = pipeline.render(
        spec,
        arguments.n,
        Path(arguments.out),
        arguments.format,
        arguments.max_symbols,
        arguments.max_memory,
    )
    for path in result.paths:
        print(path)
    if result.note:
        print(f"note: {result.note}", file=sys.stderr)
    return 0


def _measure(arguments: argparse.Namespace) -> int:
    from . import measure, pipeline, predict

    spec = pipeline.load(arguments.spec)
    progress = _WordProgress(sys.stderr)
    rows = pipeline.measure_spec(
        spec, arguments.max_n, arguments.dimension, arguments.max_symbols, progress
    )
    progress.close()
    if arguments.json:
        print(json.dumps([row.as_json() for row in rows], indent=2, allow_nan=False))
        return 0
    header = ["n", "symbols", "segments", "predicted", "length", "predicted"]
    header += ["L(n+1)/L(n)", "predicted", "bounds"]
    if any(row.area is not None for row in rows):
        header += ["area", "area/area(0)"]
    if arguments.dimension:
        header += ["box dim", "divider dim"]
    table = [header]
    for row in rows:
        cells = [
            f"{row.n}{'*' if row.streamed else ''}",
            f"{row.symbols:,}",
            f"{row.segments:,}",
            "-" if row.predicted_segments is None else f"{row.predicted_segments:,}",
            f"{row.length:.10g}",
            _maybe(row.predicted_length, ".10g"),
            _maybe(row.length_ratio, ".10g"),
            row.predicted_length_ratio_exact or "-",
            _bounds(row.bounds),
        ]
        if "area" in header:
            cells += [_maybe(row.area, ".6g"), _maybe(row.area_ratio, ".6f")]
        if arguments.dimension:
            for fit in (row.box_dimension, row.divider_dimension):
                cells.append("-" if fit is None else f"{fit.value:.4f}")
        table.append(cells)
    _print_table(table, right=[i for i in range(len(header)) if header[i] != "bounds"])
    if any(row.streamed for row in rows):
        print(
            "* followed in pieces, never held whole (no dimensions at that depth)",
            file=sys.stderr,
        )
    if not rows[-1].segments:
        print(f"note: {spec.name} draws nothing", file=sys.stderr)
    notes = (predict.predictions(spec).reason, measure.fixed_point_note(spec, arguments.max_n))
    for reason in notes:
        if reason:
            print(f"note: {reason}", file=sys.stderr)
    return 0


def _import(arguments: argparse.Namespace) -> int:
    from . import pipeline

    results = pipeline.import_fractint(arguments.file, arguments.out, arguments.only)
    written = [r for r in results if r.path is not None]
    for result in results:
        if result.error:
            print(f"{arguments.file}:{result.line}: {result.entry}: {result.error}")
    print(f"wrote {len(written)} of {len(results)} entries to {arguments.out}/")
    return 0 if len(written) == len(results) else 1


def _bounds(bounds: Any) -> str:
    """``[xmin, xmax] x [ymin, ymax]``, float noise far below the drawing's size shown as 0."""
    if bounds is None:
        return "-"
    values = [bounds.xmin, bounds.xmax, bounds.ymin, bounds.ymax]
    noise = 1e-12 * max(abs(v) for v in values)
    a, b, c, d = (0.0 if abs(v) <= noise else v for v in values)
    return f"[{a:.4g}, {b:.4g}] x [{c:.4g}, {d:.4g}]"


def _verify(arguments: argparse.Namespace) -> int:
    from . import pipeline

    checks, validation = pipeline.verify_paths(
        arguments.paths, arguments.max_symbols, arguments.max_memory
    )
    for problem in validation.problems:
        print(problem)
    table = [["spec", "check", "expected", "measured", ""]]
    table += [[c.spec, c.check, c.expected, c.measured, "ok" if c.ok else "FAIL"] for c in checks]
    _print_table(table, right=())
    failed = sum(not c.ok for c in checks)
    print(f"{len(checks) - failed} passed, {failed} failed")
    return 1 if failed or not validation.ok else 0


def _gallery(arguments: argparse.Namespace) -> int:
    from . import gallery, regress

    progress = _Progress(sys.stderr)
    if arguments.check:
        report = regress.check(
            arguments.paths, arguments.out, arguments.jobs, progress, arguments.max_memory
        )
        progress.close()
        for change in report.changes:
            print(f"{change.kind}: {change.name}: {change.detail}")
        if report.ok:
            print(f"ok: {report.compared} specs match {arguments.out}")
            return 0
        print(
            f"{len(report.changes)} spec(s) differ from {arguments.out}; before | after | "
            f"difference in {Path(arguments.out) / regress.DIFF_FOLDER}/; accept with "
            "'lsyspipe gallery --update'"
        )
        return 1
    result = gallery.build(
        arguments.paths,
        arguments.out,
        arguments.jobs,
        progress,
        replace_failed=arguments.update,
        max_memory=arguments.max_memory,
    )
    progress.close()
    for entry in result.failed:
        print(f"failed: {entry.name}: {entry.error}")
    if not result.replaced:
        print(
            f"{len(result.failed)} of {len(result.entries)} specs failed: the gallery in "
            f"{result.out_dir} is kept as it was; accept one with failures with --update"
        )
        return 1
    print(
        f"{len(result.entries) - len(result.failed)} of {len(result.entries)} specs in "
        f"{result.out_dir / 'index.html'}"
    )
    return 1 if result.failed else 0


class _Bar:
    """A progress bar redrawn in place on a terminal line; ``close`` ends the line."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream
        self.tty = stream.isatty()
        self.shown = False

    def show(self, text: str, done: int, total: int) -> None:
        width = 30
        filled = width * done // max(total, 1)
        bar = "#" * filled + "-" * (width - filled)
        self.stream.write(f"\r{text.format(bar=f'[{bar}]')}")
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        if self.shown:
            self.stream.write("\n")
            self.shown = False


class _Progress(_Bar):
    """Specs done: a bar on a terminal; one plain line per spec otherwise (logs, CI)."""

    def __call__(self, entry: Any, done: int, total: int) -> None:
        if self.tty:
            self.show(f"{{bar}} {done}/{total} {entry.name:<28.28}", done, total)
        else:
            status = "ok" if entry.ok else "FAILED"
            print(f"[{done}/{total}] {entry.name} {status}", file=self.stream)


class _WordProgress(_Bar):
    """How much of a long word has been followed: a bar on a terminal, else nothing."""

    def __call__(self, n: int, done: int, total: int) -> None:
        if self.tty:
            self.show(f"n = {n}: {{bar}} {done:,} of {total:,} symbols", done, total)


def _maybe(value: float | None, form: str) -> str:
    return "-" if value is None else format(value, form)


def _print_table(rows: list[list[str]], right: Sequence[int] | None = None) -> None:
    """Columns padded to their widest cell; numbers (all but the last column) right-aligned."""
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    right = range(len(widths) - 1) if right is None else right
    for row in rows:
        cells = [
            cell.rjust(w) if i in right else cell.ljust(w)
            for i, (cell, w) in enumerate(zip(row, widths, strict=True))
        ]
        print("  ".join(cells).rstrip())


if __name__ == "__main__":
    sys.exit(main())
