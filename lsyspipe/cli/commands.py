"""Each command: a function that declares its options and, beside it, its handler, which
calls one function of :mod:`lsyspipe.pipeline` and prints what it returned. Heavy modules
are imported inside the handlers, so that ``--help`` is instant."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Iterable
from pathlib import Path

from .. import folders
from .options import (
    Commands,
    WordProgress,
    add_budget,
    add_memory,
    command,
    count,
    depth_option,
    entry_names,
    fps_value,
    limits_of,
    natural,
    out_option,
    paths_argument,
    picture_formats,
    print_table,
    seconds_value,
    size_option,
    spec_argument,
)


def validate_command(commands: Commands) -> None:
    """Declare ``lsyspipe validate``."""
    validate = command(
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
    paths_argument(validate)
    validate.add_argument(
        "--strict",
        action="store_true",
        help="a house rule of the bundled specs that a spec misses (the schema line first, "
        "a title, a description of at least 80 characters, an expect block) is an error",
    )
    validate.set_defaults(run=_validate)


def _validate(arguments: argparse.Namespace) -> int:
    from .. import pipeline

    result = pipeline.validate(arguments.paths, strict=arguments.strict)
    for problem in result.problems:
        print(problem)
    for note in result.notes:
        print(f"note: {note}")
    if result.files == 0:
        print(f"error: no spec files (*.yaml) in {', '.join(arguments.paths)}", file=sys.stderr)
        return 1
    if not result.ok:
        errors = count(len(result.problems), "error")
        if result.files == 1:
            print(f"{errors} in 1 spec")
        else:
            print(f"{errors} in {len(result.failed_files)} of {result.files} specs")
        return 1
    notes = f" ({count(len(result.notes), 'note')})" if result.notes else ""
    print(f"ok: {count(len(result.specs), 'spec')}{notes}")
    return 0


def expand_command(commands: Commands) -> None:
    """Declare ``lsyspipe expand``."""
    expand = command(
        commands,
        "expand",
        help="print the word after n iterations",
        description="Print the word of a spec after N iterations, or its symbol counts.",
        examples="""
            lsyspipe expand specs/algae.yaml -n 5            # the word: ABAABABA...
            lsyspipe expand specs/koch-curve.yaml -n 1000 --counts   # exact, from the growth matrix
        """,
    )
    spec_argument(expand)
    depth_option(expand)
    expand.add_argument(
        "--counts",
        action="store_true",
        help="print the count of each symbol as JSON instead of the word",
    )
    add_budget(expand)
    expand.set_defaults(run=_expand)


def _expand(arguments: argparse.Namespace) -> int:
    from .. import pipeline

    spec = pipeline.load(arguments.spec)
    if arguments.counts:
        n = spec.iterations if arguments.n is None else arguments.n
        print(json.dumps(pipeline.counts(spec, n, limits=limits_of(arguments))))
    else:
        _write_word(pipeline.word_pieces(spec, arguments.n, limits=limits_of(arguments)))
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


def render_command(commands: Commands) -> None:
    """Declare ``lsyspipe render``."""
    render = command(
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
    spec_argument(render)
    depth_option(render)
    out_option(render, folders.RENDERS)
    size_option(render, "the picture's", "the spec's render.size, else 1024")
    render.add_argument(
        "--format",
        default="svg,png",
        type=picture_formats,
        help="comma-separated formats: svg, png (default: svg,png)",
    )
    add_budget(render)
    add_memory(render)
    render.set_defaults(run=_render)


def _render(arguments: argparse.Namespace) -> int:
    from .. import pipeline

    spec = pipeline.load(arguments.spec)
    result = pipeline.render(
        spec,
        arguments.n,
        Path(arguments.out),
        arguments.format,
        arguments.size,
        limits=limits_of(arguments),
    )
    for path in result.paths:
        print(path)
    if result.note:
        print(f"note: {result.note}", file=sys.stderr)
    return 0


def animate_command(commands: Commands) -> None:
    """Declare ``lsyspipe animate``."""
    animate = command(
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
    spec_argument(animate)
    depth_option(animate)
    out_option(animate, folders.RENDERS)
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
        type=fps_value,
        default=None,
        metavar="F",
        help="frames a second, at most 50 (default: 1 for iterations, 15 for drawing)",
    )
    animate.add_argument(
        "--seconds",
        type=seconds_value,
        default=None,
        metavar="S",
        help="how long the drawing mode takes to draw, at most 120 (default: 6)",
    )
    size_option(animate, "a frame's", "400")
    add_memory(animate)
    animate.set_defaults(run=_animate)


def _animate(arguments: argparse.Namespace) -> int:
    from .. import pipeline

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
        limits=limits_of(arguments),
        mode=arguments.mode,
        fmt=arguments.fmt,
        fps=arguments.fps,
        seconds=arguments.seconds,
        size=arguments.size,
    )
    print(path)
    return 0


def measure_command(commands: Commands) -> None:
    """Declare ``lsyspipe measure``."""
    measure = command(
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
    spec_argument(measure)
    depth_option(measure, "the last iteration measured", dest="max_n")
    measure.add_argument("--max-n", dest="max_n", type=natural, help=argparse.SUPPRESS)
    measure.add_argument(
        "--dimension", action="store_true", help="also fit the box-counting and divider dimensions"
    )
    measure.add_argument("--json", action="store_true", help="print the rows as JSON")
    add_budget(measure)
    measure.set_defaults(run=_measure)


def _measure(arguments: argparse.Namespace) -> int:
    from .. import pipeline
    from ..measurement import measure

    spec = pipeline.load(arguments.spec)
    progress = WordProgress(sys.stderr)
    rows = pipeline.measure_spec(
        spec, arguments.max_n, arguments.dimension, limits=limits_of(arguments), progress=progress
    )
    progress.close()
    if arguments.json:
        print(json.dumps([row.as_json() for row in rows], indent=2, allow_nan=False))
        return 0
    table, right = measure.table(rows, arguments.dimension)
    print_table(table, right=right)
    for note in pipeline.measure_notes(spec, rows, arguments.max_n):
        print(note, file=sys.stderr)
    return 0


def verify_command(commands: Commands) -> None:
    """Declare ``lsyspipe verify``."""
    verify = command(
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
    paths_argument(verify)
    add_budget(verify)
    add_memory(verify)
    verify.set_defaults(run=_verify)


def _verify(arguments: argparse.Namespace) -> int:
    from .. import pipeline

    checks, validation = pipeline.verify_paths(arguments.paths, limits=limits_of(arguments))
    for problem in validation.problems:
        print(problem)
    if checks:
        table = [["spec", "check", "expected", "measured", ""]]
        table += [
            [c.spec, c.check, c.expected, c.measured, "ok" if c.ok else "FAIL"] for c in checks
        ]
        print_table(table, right=())
    failed = sum(not c.ok for c in checks)
    summary = f"{len(checks) - failed} passed, {failed} failed"
    if validation.failed_files:
        summary += f"; {count(len(validation.failed_files), 'spec')} not checked (not valid)"
    print(summary)
    return 1 if failed or not validation.ok else 0


def import_command(commands: Commands) -> None:
    """Declare ``lsyspipe import`` and its formats."""
    importer = command(
        commands,
        "import",
        help="turn another program's L-system files into specs",
        description="Write one spec per entry of another program's L-system file.",
        examples="""
            lsyspipe import fractint tests/fractint/fractint.l -o fractint/
        """,
    )
    formats = importer.add_subparsers(dest="format", metavar="FORMAT", required=True)
    fractint = command(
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
    out_option(fractint, folders.FRACTINT)
    fractint.add_argument(
        "--only",
        action="append",
        type=entry_names,
        default=[],
        metavar="NAME[,NAME...]",
        help="import only these entries (names in any case; repeat or separate by commas)",
    )
    importer.set_defaults(run=_import)


def _import(arguments: argparse.Namespace) -> int:
    from .. import pipeline

    only = [name for names in arguments.only for name in names]
    results = pipeline.import_fractint(arguments.file, arguments.out, only)
    written = [r for r in results if r.path is not None]
    for result in results:
        if result.error:
            print(f"{arguments.file}:{result.line}: {result.entry}: {result.error}")
    print(f"wrote {len(written)} of {count(len(results), 'entry')} to {arguments.out}/")
    return 0 if len(written) == len(results) else 1


def export_command(commands: Commands) -> None:
    """Declare ``lsyspipe export``."""
    export = command(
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
    spec_argument(export)
    depth_option(export)
    export.add_argument(
        "--to",
        default="python-turtle",
        choices=["python-turtle"],
        help="what to write (default: python-turtle)",
    )
    export.add_argument("-o", "--out", metavar="FILE", help="write to FILE (default: stdout)")
    export.set_defaults(run=_export)


def _export(arguments: argparse.Namespace) -> int:
    from .. import pipeline
    from ..files import write_atomic

    spec = pipeline.load(arguments.spec)
    program = pipeline.export(spec, arguments.n, arguments.to)
    if arguments.out is None:
        sys.stdout.write(program)
    else:
        print(write_atomic(Path(arguments.out), program))
    return 0
