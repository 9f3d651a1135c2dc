"""``lsyspipe ...``: the command line, a thin face of :mod:`lsyspipe.pipeline`.

Each command is a pair of functions side by side: one that declares its options (the shared
ones, a spec, paths, the depth, the budgets, are declared once below and added by name), and
its handler, which calls one pipeline function and prints what it returned. Errors that
lsyspipe raises on purpose are printed without a traceback (exit 1); bad usage exits 2, as
argparse does; a bug is one line (exit 3). Heavy modules are imported inside the handlers,
so ``--help`` is instant.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
import traceback
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any, TextIO

from . import __version__
from .limits import DEFAULT, Limits  # imports nothing: --help stays instant

Commands = Any  # argparse's subparsers action, which it does not name publicly

#: The flags that set each knob a refusal's advice names (lsyspipe.errors.Advice).
FLAGS = {
    "n": "-n",
    "max_symbols": "--max-symbols",
    "max_memory": "--max-memory",
    "fps": "--fps",
    "seconds": "--seconds",
    "size": "--size",
    "only": "--only",
}


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="lsyspipe",
        description="A declarative pipeline for L-system fractals: each fractal is a YAML spec "
        "that lsyspipe validates, expands, draws and renders.",
    )
    parser.add_argument("--version", action="version", version=f"lsyspipe {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for declare in (
        _validate_command,
        _expand_command,
        _render_command,
        _animate_command,
        _measure_command,
        _verify_command,
        _import_command,
        _export_command,
        _gallery_command,
    ):
        declare(commands)
    return parser


class _Formatter(argparse.HelpFormatter):
    """argparse's own, but an epilog of examples is printed as written."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        if text.startswith("examples:"):
            return text
        return super()._fill_text(text, width, indent)


def _command(
    commands: Commands, name: str, help: str, description: str, examples: str
) -> argparse.ArgumentParser:
    """A subcommand's parser: its description, its ``--help`` ending with ``examples`` (one
    per line, ``command  # what it does``), and its own usage on a usage error."""
    lines = [line.strip() for line in examples.strip().splitlines()]
    parser: argparse.ArgumentParser = commands.add_parser(
        name,
        help=help,
        description=description,
        epilog="examples:\n" + "\n".join(f"  {line}" for line in lines),
        formatter_class=_Formatter,
    )
    parser.set_defaults(parser=parser)
    return parser


def _count(number: int, noun: str) -> str:
    """``1 spec``, ``2 specs``, ``1,000 errors``, ``3 entries``."""
    if number == 1:
        return f"1 {noun}"
    return f"{number:,} {noun[:-1] + 'ies' if noun.endswith('y') else noun + 's'}"


# --- options several commands share ---------------------------------------------------------


def _spec_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("spec", metavar="SPEC", help="a spec file")


def _paths_argument(parser: argparse.ArgumentParser, metavar: str = "PATH") -> None:
    parser.add_argument(
        "paths",
        nargs="*",
        default=["specs"],
        metavar=metavar,
        help="spec files or folders of them (default: specs/)",
    )


def _depth_option(
    parser: argparse.ArgumentParser, what: str = "the iteration", dest: str = "n"
) -> None:
    parser.add_argument(
        "-n",
        dest=dest,
        type=_natural,
        default=None,
        metavar="N",
        help=f"{what} (default: the spec's iterations)",
    )


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command ``argv`` names (default: the process's arguments); its exit status."""
    _catch_signals()
    arguments, unknown = _parser().parse_known_args(argv)
    if unknown:  # said by the command's own parser, with its own usage
        arguments.parser.error(f"unrecognized arguments: {' '.join(unknown)}")
    from .errors import LsysError  # after parsing: --help never loads numpy

    try:
        run: Callable[[argparse.Namespace], int] = arguments.run
        code = run(arguments)
    except LsysError as error:
        print(f"error: {_cut(error.worded(FLAGS))}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # `lsyspipe expand ... | head`
        _quiet_stdout()
        return 0
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 128 + _caught[0]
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


#: The signal that interrupted the command (SIGINT unless SIGTERM came).
_caught = [signal.SIGINT.value]


def _catch_signals() -> None:
    """SIGINT and SIGTERM stop the command the same way, within a second, cleaning up on
    the way out (workers ended, scratch folders removed); SIGINT even where it was ignored
    when the command started (a background job, a CI runner cancelling it)."""

    def interrupt(signum: int, frame: object) -> None:
        _caught[0] = signum
        raise KeyboardInterrupt

    for caught in (signal.SIGINT, signal.SIGTERM):
        signal.signal(caught, interrupt)


#: An error shows at most this many lines, each at most this many characters.
MOST_LINES, MOST_CHARACTERS = 10, 500


def _cut(message: str) -> str:
    """A long message cut to a readable excerpt, saying how much was left out."""
    lines = message.splitlines() or [""]
    shown = [
        line
        if len(line) <= MOST_CHARACTERS
        else f"{line[:MOST_CHARACTERS]}... ({len(line) - MOST_CHARACTERS:,} characters more)"
        for line in lines[:MOST_LINES]
    ]
    if len(lines) > MOST_LINES:
        shown.append(f"... and {_count(len(lines) - MOST_LINES, 'line')} more")
    return "\n".join(shown)


def _quiet_stdout() -> None:
    """After a closed pipe: send what is left of stdout nowhere, so that Python's flush at
    exit does not fail a second time."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)


# --- the commands, each declared beside its handler ------------------------------------------


def _validate_command(commands: Commands) -> None:
    validate = _command(
        commands,
        "validate",
        help="check spec files: everything that can be known before drawing",
        description="Check spec files against the schema and everything else that can be "
        "known before drawing (symbols, expressions, rules, branches that close, iterations "
        "within the budgets); print one line per error (file:line:column: field: message), "
        "or 'ok: N specs'. Exit 1 if any spec is wrong. Notes (a value that is valid but "
        "looks mistaken, such as an angle written in radians; a house rule of the bundled "
        "specs that a spec misses, such as a description of 80 characters or an expect "
        "block) are printed too and never fail, unless --strict.",
        examples="""
            lsyspipe validate                       # every spec in specs/
            lsyspipe validate specs/koch-curve.yaml my-specs/
            lsyspipe validate --strict              # the house rules of specs/ fail too
        """,
    )
    _paths_argument(validate)
    validate.add_argument(
        "--strict",
        action="store_true",
        help="a house rule of the bundled specs that a spec misses (the schema line first, "
        "a title, a description of at least 80 characters, an expect block) is an error",
    )
    validate.set_defaults(run=_validate)


def _validate(arguments: argparse.Namespace) -> int:
    from . import pipeline

    result = pipeline.validate(arguments.paths, strict=arguments.strict)
    for problem in result.problems:
        print(problem)
    for note in result.notes:
        print(f"note: {note}")
    if result.files == 0:
        print(f"error: no spec files (*.yaml) in {', '.join(arguments.paths)}", file=sys.stderr)
        return 1
    if not result.ok:
        errors = _count(len(result.problems), "error")
        if result.files == 1:
            print(f"{errors} in 1 spec")
        else:
            print(f"{errors} in {len(result.failed_files)} of {result.files} specs")
        return 1
    notes = f" ({_count(len(result.notes), 'note')})" if result.notes else ""
    print(f"ok: {_count(len(result.specs), 'spec')}{notes}")
    return 0


def _expand_command(commands: Commands) -> None:
    expand = _command(
        commands,
        "expand",
        help="print the word after n iterations",
        description="Print the word of a spec after N iterations, or its symbol counts.",
        examples="""
            lsyspipe expand specs/algae.yaml -n 5            # the word: ABAABABA...
            lsyspipe expand specs/koch-curve.yaml -n 1000 --counts   # exact, from the growth matrix
        """,
    )
    _spec_argument(expand)
    _depth_option(expand)
    expand.add_argument(
        "--counts",
        action="store_true",
        help="print the count of each symbol as JSON instead of the word",
    )
    _add_budget(expand)
    expand.set_defaults(run=_expand)


def _expand(arguments: argparse.Namespace) -> int:
    from . import pipeline

    spec = pipeline.load(arguments.spec)
    if arguments.counts:
        n = spec.iterations if arguments.n is None else arguments.n
        print(json.dumps(pipeline.counts(spec, n, limits=_limits(arguments))))
    else:
        _write_word(pipeline.word_pieces(spec, arguments.n, limits=_limits(arguments)))
    return 0


#: Bytes of a word written at a time.
WRITE_PIECE = 1 << 20


def _write_word(pieces: Iterable[bytes]) -> None:
    """The word and a newline to standard output as bytes, a piece at a time (none over
    :data:`WRITE_PIECE`), never copied whole (a closed pipe ends the command quietly, see
    :func:`main`)."""
    sys.stdout.flush()
    out = sys.stdout.buffer
    for piece in pieces:
        view = memoryview(piece)
        for start in range(0, len(view), WRITE_PIECE):
            out.write(view[start : start + WRITE_PIECE])
    out.write(b"\n")
    out.flush()


def _render_command(commands: Commands) -> None:
    render = _command(
        commands,
        "render",
        help="draw a spec as SVG and PNG",
        description="Draw iteration N of a spec into DIR/NAME/NAME-nN.svg and .png and print "
        "the paths written. DIR is renders/ unless -o says otherwise: the gallery's folder "
        "(outputs/) is rebuilt as a whole by 'lsyspipe gallery'.",
        examples="""
            lsyspipe render specs/koch-snowflake.yaml    # into renders/koch-snowflake/
            lsyspipe render specs/heighway-dragon.yaml -n 16 --size 2048 --format png
        """,
    )
    _spec_argument(render)
    _depth_option(render)
    render.add_argument(
        "-o", "--out", default="renders", metavar="DIR", help="output folder (default: renders/)"
    )
    render.add_argument(
        "--size",
        type=_pixels,
        default=None,
        metavar="PIXELS",
        help="pixels of the picture's longest side, 16 to 8192 (default: the spec's "
        "render.size, else 1024)",
    )
    render.add_argument(
        "--format",
        default="svg,png",
        type=_formats,
        help="comma-separated formats: svg, png (default: svg,png)",
    )
    _add_budget(render)
    _add_memory(render)
    render.set_defaults(run=_render)


def _render(arguments: argparse.Namespace) -> int:
    from . import pipeline

    spec = pipeline.load(arguments.spec)
    result = pipeline.render(
        spec,
        arguments.n,
        Path(arguments.out),
        arguments.format,
        arguments.size,
        limits=_limits(arguments),
    )
    for path in result.paths:
        print(path)
    if result.note:
        print(f"note: {result.note}", file=sys.stderr)
    return 0


def _animate_command(commands: Commands) -> None:
    animate = _command(
        commands,
        "animate",
        help="animate a spec: its iterations one by one, or its drawing stroke by stroke",
        description="Write an animation of a spec into DIR/NAME/NAME-nN-MODE.gif (.png for "
        "an APNG, .svg) and print its path. --mode iterations (the default) shows iterations "
        "0..N, one a frame, captioned; --mode drawing draws iteration N in the order the "
        "turtle draws it, in --seconds. The last frame stays 2 s, then it begins again. The "
        "same spec gives the same file on every run.",
        examples="""
            lsyspipe animate specs/koch-snowflake.yaml           # renders/koch-snowflake/
            lsyspipe animate specs/heighway-dragon.yaml --mode drawing -n 12
            lsyspipe animate specs/fractal-plant.yaml --mode drawing --format svg --seconds 10
        """,
    )
    _spec_argument(animate)
    _depth_option(animate)
    animate.add_argument(
        "-o", "--out", default="renders", metavar="DIR", help="output folder (default: renders/)"
    )
    animate.add_argument(
        "--format",
        dest="fmt",
        default="gif",
        choices=["gif", "apng", "svg"],
        help="gif, apng (an animated PNG) or svg (animated with SMIL) (default: gif)",
    )
    animate.add_argument(
        "--mode",
        default="iterations",
        choices=["iterations", "drawing"],
        help="iterations: one frame per iteration; drawing: iteration N drawn progressively "
        "(default: iterations)",
    )
    animate.add_argument(
        "--fps",
        type=_fps,
        default=None,
        metavar="F",
        help="frames a second, at most 50 (default: 1 for iterations, 15 for drawing)",
    )
    animate.add_argument(
        "--seconds",
        type=_seconds,
        default=None,
        metavar="S",
        help="how long the drawing mode takes to draw, at most 120 (default: 6)",
    )
    animate.add_argument(
        "--size",
        type=_pixels,
        default=None,
        metavar="PIXELS",
        help="pixels of a frame's longest side, 16 to 8192 (default: 400)",
    )
    _add_memory(animate)
    animate.set_defaults(run=_animate)


def _animate(arguments: argparse.Namespace) -> int:
    from . import pipeline

    if arguments.seconds is not None and arguments.mode != "drawing":
        arguments.parser.error(
            "--seconds is how long --mode drawing takes to draw; the iterations mode shows "
            "one iteration a frame (set --fps)"
        )
    spec = pipeline.load(arguments.spec)
    path = pipeline.animate(
        spec,
        arguments.n,
        Path(arguments.out),
        limits=_limits(arguments),
        mode=arguments.mode,
        fmt=arguments.fmt,
        fps=arguments.fps,
        seconds=arguments.seconds,
        size=arguments.size,
    )
    print(path)
    return 0


def _measure_command(commands: Commands) -> None:
    measure = _command(
        commands,
        "measure",
        help="measure length growth, dimensions, closure and area",
        examples="""
            lsyspipe measure specs/koch-curve.yaml -n 6      # the ratio 4/3 at every depth
            lsyspipe measure specs/koch-snowflake.yaml --dimension --json
        """,
        description="One row per iteration 0..N: word length, segments and drawn length "
        "(measured, and predicted by the growth matrix), the length ratio L(n+1)/L(n) "
        "measured and predicted, the bounds, and the area of closed curves. Words over "
        "16,777,216 symbols are followed in pieces in bounded memory (rows marked *).",
    )
    _spec_argument(measure)
    _depth_option(measure, "the last iteration measured", dest="max_n")
    measure.add_argument("--max-n", dest="max_n", type=_natural, help=argparse.SUPPRESS)
    measure.add_argument(
        "--dimension", action="store_true", help="also fit the box-counting and divider dimensions"
    )
    measure.add_argument("--json", action="store_true", help="print the rows as JSON")
    _add_budget(measure)
    measure.set_defaults(run=_measure)


def _measure(arguments: argparse.Namespace) -> int:
    from . import measure, pipeline

    spec = pipeline.load(arguments.spec)
    progress = _WordProgress(sys.stderr)
    rows = pipeline.measure_spec(
        spec, arguments.max_n, arguments.dimension, limits=_limits(arguments), progress=progress
    )
    progress.close()
    if arguments.json:
        print(json.dumps([row.as_json() for row in rows], indent=2, allow_nan=False))
        return 0
    table, right = measure.table(rows, arguments.dimension)
    _print_table(table, right=right)
    for note in pipeline.measure_notes(spec, rows, arguments.max_n):
        print(note, file=sys.stderr)
    return 0


def _verify_command(commands: Commands) -> None:
    verify = _command(
        commands,
        "verify",
        help="check that specs meet their expect blocks",
        examples="""
            lsyspipe verify                         # every spec in specs/
            lsyspipe verify specs/koch-curve.yaml
        """,
        description="Measure every stated expectation of each spec and print one line per "
        "check: spec, check, expected, measured, ok or FAIL. Exit 1 if any check fails.",
    )
    _paths_argument(verify)
    _add_budget(verify)
    _add_memory(verify)
    verify.set_defaults(run=_verify)


def _verify(arguments: argparse.Namespace) -> int:
    from . import pipeline

    checks, validation = pipeline.verify_paths(arguments.paths, limits=_limits(arguments))
    for problem in validation.problems:
        print(problem)
    if checks:
        table = [["spec", "check", "expected", "measured", ""]]
        table += [
            [c.spec, c.check, c.expected, c.measured, "ok" if c.ok else "FAIL"] for c in checks
        ]
        _print_table(table, right=())
    failed = sum(not c.ok for c in checks)
    summary = f"{len(checks) - failed} passed, {failed} failed"
    if validation.failed_files:
        summary += f"; {_count(len(validation.failed_files), 'spec')} not checked (not valid)"
    print(summary)
    return 1 if failed or not validation.ok else 0


def _import_command(commands: Commands) -> None:
    importer = _command(
        commands,
        "import",
        help="turn another program's L-system files into specs",
        description="Write one spec per entry of another program's L-system file.",
        examples="""
            lsyspipe import fractint tests/fractint/fractint.l -o fractint/
        """,
    )
    formats = importer.add_subparsers(dest="format", metavar="FORMAT", required=True)
    fractint = _command(
        formats,
        "fractint",
        help="Fractint's .l files",
        examples="""
            lsyspipe import fractint tests/fractint/fractint.l              # into fractint/
            lsyspipe import fractint tests/fractint/fractint.l --only Koch1,Dragon -o mine/
        """,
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
        action="append",
        type=_names,
        default=[],
        metavar="NAME[,NAME...]",
        help="import only these entries (names in any case; repeat or separate by commas)",
    )
    importer.set_defaults(run=_import)


def _import(arguments: argparse.Namespace) -> int:
    from . import pipeline

    only = [name for names in arguments.only for name in names]
    results = pipeline.import_fractint(arguments.file, arguments.out, only)
    written = [r for r in results if r.path is not None]
    for result in results:
        if result.error:
            print(f"{arguments.file}:{result.line}: {result.entry}: {result.error}")
    print(f"wrote {len(written)} of {_count(len(results), 'entry')} to {arguments.out}/")
    return 0 if len(written) == len(results) else 1


def _export_command(commands: Commands) -> None:
    export = _command(
        commands,
        "export",
        help="write a spec as a program that draws it (Python's turtle)",
        description="Write iteration N of a spec as a standalone Python program that draws "
        "it with the standard library's turtle: the axiom and rules as data, the rewriting "
        "loop, and the drawing loop with a stack for [ and ]. Specs with parameters, "
        "context or ABOP's drawing state are refused, with the reason.",
        examples="""
            lsyspipe export specs/koch-snowflake.yaml -o snowflake.py && python snowflake.py
            lsyspipe export specs/fractal-plant.yaml -n 4     # the program, to stdout
        """,
    )
    _spec_argument(export)
    _depth_option(export)
    export.add_argument(
        "--to",
        default="python-turtle",
        choices=["python-turtle"],
        help="what to write (default: python-turtle)",
    )
    export.add_argument("-o", "--out", metavar="FILE", help="write to FILE (default: stdout)")
    export.set_defaults(run=_export)


def _export(arguments: argparse.Namespace) -> int:
    from . import pipeline
    from .files import write_atomic

    spec = pipeline.load(arguments.spec)
    program = pipeline.export(spec, arguments.n, arguments.to)
    if arguments.out is None:
        sys.stdout.write(program)
    else:
        print(write_atomic(Path(arguments.out), program))
    return 0


def _gallery_command(commands: Commands) -> None:
    gallery = _command(
        commands,
        "gallery",
        help="render every spec into a gallery (the regression baseline)",
        examples="""
            lsyspipe gallery                        # specs/ into outputs/
            lsyspipe gallery --check                # compare a fresh rendering with outputs/
            lsyspipe gallery my-specs/ -o my-gallery/
        """,
        description="Render, measure and verify every spec into DIR (default outputs/): per "
        "spec an SVG and PNG, a strip of the first iterations, a plot and metrics.json, and "
        "an index.html. Only the specs whose inputs changed (the spec file, lsyspipe's code, "
        "the toolchain's versions; recorded in DIR/gallery.json) are rendered; the others "
        "keep their files. DIR is replaced as a whole when the new gallery is complete. With "
        "--check, render those that changed afresh into a temporary folder and compare them "
        "with DIR instead.",
    )
    _paths_argument(gallery, "SPECS")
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
    gallery.add_argument(
        "--full",
        action="store_true",
        help="render every spec afresh, even those whose inputs (the spec file, lsyspipe, the "
        "toolchain) are those their entry was made from; with --check, compare every spec",
    )
    mode = gallery.add_mutually_exclusive_group()
    mode.add_argument(
        "--check",
        action="store_true",
        help="compare a fresh rendering with DIR (pictures, fingerprints and what the page "
        "shows); write DIR/_diff/ and exit 1 on any change or failing check",
    )
    mode.add_argument(
        "--update",
        action="store_true",
        help="accept what --check found: build DIR anew from the specs (what a plain "
        "'lsyspipe gallery' does)",
    )
    gallery.add_argument(
        "--accept-failures",
        action="store_true",
        help="put the new gallery in place even where specs failed (did not render, or fail "
        "a check of their expect block), marked failed on the page; without it such a build "
        "writes no gallery and keeps the previous one",
    )
    gallery.set_defaults(run=_gallery)


def _gallery(arguments: argparse.Namespace) -> int:
    from . import pipeline

    if arguments.check and arguments.accept_failures:
        arguments.parser.error("--accept-failures goes with a build, not with --check")
    if arguments.check:
        progress = _Progress(sys.stderr, made="made")
        report = pipeline.check_gallery(
            arguments.paths,
            arguments.out,
            arguments.jobs,
            progress,
            limits=_limits(arguments),
            full=arguments.full,
        )
        progress.close()
        return _checked(report, arguments.out)
    progress = _Progress(sys.stderr)
    result = pipeline.build_gallery(
        arguments.paths,
        arguments.out,
        arguments.jobs,
        progress,
        accept_failures=arguments.accept_failures,
        limits=_limits(arguments),
        full=arguments.full,
    )
    progress.close()
    return _built(result)


def _checked(report: Any, out: str) -> int:
    """Print what a check found; its exit status."""
    for change in report.changes:
        print(f"{change.kind}: {change.name}: {change.detail}")
    if report.ok:
        print(
            f"ok: {_count(report.compared + report.unchanged, 'spec')} match {out} "
            f"({report.compared} compared afresh, {report.unchanged} unchanged: made from the "
            "same inputs)"
        )
        return 0
    pictures = report.pictures
    shown = f"the report in {report.diff_dir / 'report.html'}"
    if pictures:
        shown += f", before | after | difference of {', '.join(pictures)} beside it"
    failed = [c.name for c in report.changes if c.kind == "failed"]
    advice = "fix the failing specs" if failed else "accept with 'lsyspipe gallery --update'"
    verb = "differs from {} or fails" if len(report.changes) == 1 else "differ from {} or fail"
    said = f"{_count(len(report.changes), 'spec')} {verb.format(out)}"
    print(f"{said}: {shown}; {advice}")
    return 1


def _built(result: Any) -> int:
    """Print what a build made; its exit status."""
    for entry in result.failed:
        print(f"failed: {entry.name}: {entry.problem}")
    if result.kept:
        shown = ", ".join(result.kept[:3])
        if len(result.kept) > 3:
            shown += f" and {len(result.kept) - 3:,} more"
        print(f"kept {_count(len(result.kept), 'file')} that lsyspipe did not write: {shown}")
    failed = len(result.failed)
    if not result.replaced:
        kept = (
            f"the gallery in {result.out_dir} is kept as it was"
            if result.out_dir.exists()
            else f"no gallery was written to {result.out_dir}"
        )
        print(
            f"{failed} of {_count(len(result.entries), 'spec')} failed: {kept}; fix them, or "
            "put the gallery in place with its failures marked with --accept-failures"
        )
        return 1
    done = f"{len(result.rendered)} rendered"
    if failed:
        done += f" ({failed} failed, accepted)"
    done += f", {len(result.unchanged)} unchanged"
    if result.removed:
        done += f", {len(result.removed)} removed ({', '.join(result.removed)})"
    print(
        f"{len(result.entries) - failed} of {_count(len(result.entries), 'spec')} "
        f"ok in {result.out_dir / 'index.html'} ({done})"
    )
    return 0


# --- the shared options' types and the budgets ----------------------------------------------


def _limits(arguments: argparse.Namespace) -> Limits:
    """The limits the command's flags set (the defaults where it has none of them)."""
    flags = {name: getattr(arguments, name, None) for name in ("max_symbols", "max_memory")}
    return Limits(**{name: value for name, value in flags.items() if value is not None})


def _add_memory(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--max-memory",
        type=_bytes,
        default=DEFAULT.max_memory,
        metavar="SIZE",
        help="refuse drawings that would take more memory, e.g. 512M, 8G (default: 2G)",
    )


def _add_budget(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--max-symbols",
        type=_natural,
        default=DEFAULT.max_symbols,
        metavar="N",
        help=f"refuse words longer than N symbols (default: {DEFAULT.max_symbols:,})",
    )


def _natural(text: str) -> int:
    try:
        value = int(text.replace("_", ""))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text} is negative")
    return value


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"{text} is not a positive number")
    return value


def _pixels(text: str) -> int:
    """A picture's size in pixels, in the range of the schema's ``render.size``."""
    from .spec import schema

    value = _natural(text)
    sizes = schema()["properties"]["render"]["properties"]["size"]
    if not sizes["minimum"] <= value <= sizes["maximum"]:
        raise argparse.ArgumentTypeError(
            f"{value:,} pixels: sizes are {sizes['minimum']} to {sizes['maximum']:,} pixels"
        )
    return value


def _fps(text: str) -> float:
    """Frames a second: more than 0, at most the animations' limit."""
    value = _positive(text)
    if value > DEFAULT.max_fps:
        raise argparse.ArgumentTypeError(f"{text}: frames a second are at most {DEFAULT.max_fps:g}")
    return value


def _seconds(text: str) -> float:
    """How long a drawing takes to draw: more than 0, at most the animations' limit."""
    value = _positive(text)
    if value > DEFAULT.max_seconds:
        raise argparse.ArgumentTypeError(
            f"{text}: an animation takes at most {DEFAULT.max_seconds:g} seconds"
        )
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


def _names(text: str) -> list[str]:
    """``Koch1,Dragon``: names separated by commas."""
    names = [name.strip() for name in text.split(",") if name.strip()]
    if not names:
        raise argparse.ArgumentTypeError(f"{text!r} names no entry")
    return names


def _formats(text: str) -> list[str]:
    formats = [f.strip().lower() for f in text.split(",") if f.strip()]
    unknown = sorted(set(formats) - {"svg", "png"})
    if unknown or not formats:
        raise argparse.ArgumentTypeError(f"formats are svg and png, not {text!r}")
    return formats


class _Progress:
    """Specs done: a tqdm bar (rate, time left) on a terminal; one plain line per spec
    otherwise (logs, CI), saying whether it failed and why (``made`` for what a check's
    build says of a spec it made, whose comparison comes after)."""

    def __init__(self, stream: TextIO, made: str = "ok") -> None:
        self.stream = stream
        self.made = made
        self.bar: Any = None

    def __call__(self, entry: Any, done: int, total: int) -> None:
        if not self.stream.isatty():
            status = self.made if entry.ok else entry.status
            print(f"[{done}/{total}] {entry.name} {status}", file=self.stream)
            return
        if self.bar is None:
            from tqdm import tqdm

            self.bar = tqdm(total=total, file=self.stream, unit="spec", leave=True)
        if not entry.ok:
            self.bar.write(f"{entry.name} {entry.status}", file=self.stream)
        self.bar.set_postfix_str(entry.name, refresh=False)
        self.bar.update(done - self.bar.n)

    def close(self) -> None:
        """End the bar's line."""
        if self.bar is not None:
            self.bar.close()
            self.bar = None


class _WordProgress:
    """How much of a long word has been followed: a tqdm bar a depth on a terminal, else
    nothing."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream
        self.bar: Any = None
        self.n: int | None = None

    def __call__(self, n: int, done: int, total: int) -> None:
        if not self.stream.isatty():
            return
        if self.bar is None or n != self.n:
            from tqdm import tqdm

            self.close()
            self.n = n
            self.bar = tqdm(
                total=total, file=self.stream, desc=f"n = {n}", unit="symbol", unit_scale=True
            )
        self.bar.update(done - self.bar.n)

    def close(self) -> None:
        """End the bar's line."""
        if self.bar is not None:
            self.bar.close()
            self.bar = None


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
