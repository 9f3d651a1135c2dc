"""``lsyspipe ...``: the command line, a thin face of :mod:`lsyspipe.pipeline`.

Each command parses its arguments, calls one pipeline function and prints what it returned.
Errors that lsyspipe raises on purpose are printed without a traceback (exit 1); bad usage
exits 2, as argparse does.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from . import __version__

DEFAULT_MAX_SYMBOLS = 200_000_000  # mirrors rewrite.DEFAULT_MAX_SYMBOLS; --help stays instant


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
    return parser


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
        sys.stderr.close()
        return 0
    return code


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
        sys.stdout.write(word.decode("ascii") + "\n")
    return 0


def _render(arguments: argparse.Namespace) -> int:
    from . import pipeline

    spec = pipeline.load(arguments.spec)
    result = pipeline.render(
        spec, arguments.n, Path(arguments.out), arguments.format, arguments.max_symbols
    )
    for path in result.paths:
        print(path)
    if result.note:
        print(f"note: {result.note}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
