"""The command line's shared parts: how a command is declared (its help ending with
examples, its own usage on a mistake), the options several commands take, the types that
check an option's value (a mistake is a usage error, exit 2), the limits the flags set, and
the progress shown while a command works."""

from __future__ import annotations

import argparse
import dataclasses
import math
from collections.abc import Sequence
from typing import Any, TextIO

from .. import folders
from ..limits import DEFAULT, Limits  # imports nothing: --help stays instant

Commands = Any  # argparse's subparsers action, which it does not name publicly


class Formatter(argparse.HelpFormatter):
    """argparse's own, but an epilog of examples is printed as written."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        if text.startswith("examples:"):
            return text
        return super()._fill_text(text, width, indent)


def command(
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
        formatter_class=Formatter,
    )
    parser.set_defaults(parser=parser)
    return parser


def count(number: int, noun: str) -> str:
    """``1 spec``, ``2 specs``, ``1,000 errors``, ``3 entries``."""
    if number == 1:
        return f"1 {noun}"
    return f"{number:,} {noun[:-1] + 'ies' if noun.endswith('y') else noun + 's'}"


def spec_argument(parser: argparse.ArgumentParser) -> None:
    """``SPEC``: the one spec file a command takes."""
    parser.add_argument("spec", metavar="SPEC", help="a spec file")


def paths_argument(parser: argparse.ArgumentParser, metavar: str = "PATH") -> None:
    """``PATH ...``: spec files or folders of them, by default the specs folder."""
    parser.add_argument(
        "paths",
        nargs="*",
        default=[folders.SPECS],
        metavar=metavar,
        help=f"spec files or folders of them (default: {folders.SPECS}/)",
    )


def out_option(parser: argparse.ArgumentParser, folder: str, what: str = "output folder") -> None:
    """``-o DIR``: where the command writes, by default ``folder`` (:mod:`lsyspipe.folders`)."""
    parser.add_argument(
        "-o", "--out", default=folder, metavar="DIR", help=f"{what} (default: {folder}/)"
    )


def size_option(parser: argparse.ArgumentParser, what: str, default: str) -> None:
    """``--size PIXELS``: the pixels of ``what`` longest side (the schema's range)."""
    parser.add_argument(
        "--size",
        type=pixels,
        default=None,
        metavar="PIXELS",
        help=f"pixels of {what} longest side, 16 to 8192 (default: {default})",
    )


def depth_option(
    parser: argparse.ArgumentParser, what: str = "the iteration", dest: str = "n"
) -> None:
    """``-n N``: the depth, by default the spec's iterations."""
    parser.add_argument(
        "-n",
        dest=dest,
        type=natural,
        default=None,
        metavar="N",
        help=f"{what} (default: the spec's iterations)",
    )


def limits_of(arguments: argparse.Namespace) -> Limits:
    """The limits the command's flags set (the defaults where it has none of them)."""
    flags = {f.name: getattr(arguments, f.name, None) for f in dataclasses.fields(Limits)}
    return Limits(**{name: value for name, value in flags.items() if value is not None})


def add_memory(parser: argparse.ArgumentParser) -> None:
    """``--max-memory SIZE``: what a drawing may take."""
    parser.add_argument(
        "--max-memory",
        type=size_in_bytes,
        default=DEFAULT.max_memory,
        metavar="SIZE",
        help="refuse drawings that would take more memory, e.g. 512M, 8G (default: 2G)",
    )


def add_budget(parser: argparse.ArgumentParser) -> None:
    """``--max-symbols N``: the longest word."""
    parser.add_argument(
        "--max-symbols",
        type=natural,
        default=DEFAULT.max_symbols,
        metavar="N",
        help=f"refuse words longer than N symbols (default: {DEFAULT.max_symbols:,})",
    )


def natural(text: str) -> int:
    """A whole number, 0 or more (``1_000`` allowed)."""
    try:
        value = int(text.replace("_", ""))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text} is negative")
    return value


def positive(text: str) -> float:
    """A finite number above 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"{text} is not a positive number")
    return value


def pixels(text: str) -> int:
    """A picture's size in pixels, in the range of the schema's ``render.size``."""
    from ..spec import schema

    value = natural(text)
    sizes = schema()["properties"]["render"]["properties"]["size"]
    if not sizes["minimum"] <= value <= sizes["maximum"]:
        raise argparse.ArgumentTypeError(
            f"{value:,} pixels: sizes are {sizes['minimum']} to {sizes['maximum']:,} pixels"
        )
    return value


def fps_value(text: str) -> float:
    """Frames a second: more than 0, at most the animations' limit."""
    value = positive(text)
    if value > DEFAULT.max_fps:
        raise argparse.ArgumentTypeError(f"{text}: frames a second are at most {DEFAULT.max_fps:g}")
    return value


def seconds_value(text: str) -> float:
    """How long a drawing takes to draw: more than 0, at most the animations' limit."""
    value = positive(text)
    if value > DEFAULT.max_seconds:
        raise argparse.ArgumentTypeError(
            f"{text}: an animation takes at most {DEFAULT.max_seconds:g} seconds"
        )
    return value


def size_in_bytes(text: str) -> int:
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


def entry_names(text: str) -> list[str]:
    """``Koch1,Dragon``: names separated by commas."""
    names = [name.strip() for name in text.split(",") if name.strip()]
    if not names:
        raise argparse.ArgumentTypeError(f"{text!r} names no entry")
    return names


def picture_formats(text: str) -> list[str]:
    """Comma-separated picture formats: svg, png."""
    formats = [f.strip().lower() for f in text.split(",") if f.strip()]
    unknown = sorted(set(formats) - {"svg", "png"})
    if unknown or not formats:
        raise argparse.ArgumentTypeError(f"formats are svg and png, not {text!r}")
    return formats


class Progress:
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


class WordProgress:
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


def print_table(rows: list[list[str]], right: Sequence[int] | None = None) -> None:
    """Columns padded to their widest cell; numbers (all but the last column) right-aligned."""
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    right = range(len(widths) - 1) if right is None else right
    for row in rows:
        cells = [
            cell.rjust(w) if i in right else cell.ljust(w)
            for i, (cell, w) in enumerate(zip(row, widths, strict=True))
        ]
        print("  ".join(cells).rstrip())
