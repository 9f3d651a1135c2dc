"""``lsyspipe ...``: the command line, a thin face of :mod:`lsyspipe.pipeline`.

Each command is a pair of functions side by side, in :mod:`lsyspipe.cli.commands`: one that
declares its options (the shared ones, a spec, paths, the depth, the budgets, are declared
once in :mod:`lsyspipe.cli.options` and added by name), and its handler, which calls one
pipeline function and prints what it returned. Errors that
lsyspipe raises on purpose are printed without a traceback (exit 1); bad usage exits 2, as
argparse does; a bug is one line (exit 3). Heavy modules are imported inside the handlers,
so ``--help`` is instant.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import traceback
from collections.abc import Callable, Sequence

from .. import __version__
from .commands import (
    animate_command,
    expand_command,
    export_command,
    import_command,
    measure_command,
    render_command,
    validate_command,
    verify_command,
)
from .gallery import gallery_command
from .options import count
from .plot import plot_command
from .serve import serve_command
from .sweep import sweep_command

__all__ = ["FLAGS", "main"]

#: The flags that set each knob a refusal's advice names (lsyspipe.errors.Advice).
FLAGS = {
    "n": "-n",
    "max_symbols": "--max-symbols",
    "max_memory": "--max-memory",
    "max_plot_points": "--max-plot-points",
    "max_two_opt_strokes": "--max-two-opt-strokes",
    "max_sweep_symbols": "--max-sweep-symbols",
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
        validate_command,
        expand_command,
        render_command,
        animate_command,
        measure_command,
        verify_command,
        import_command,
        export_command,
        plot_command,
        serve_command,
        sweep_command,
        gallery_command,
    ):
        declare(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command ``argv`` names (default: the process's arguments); its exit status."""
    _catch_signals()
    arguments, unknown = _parser().parse_known_args(argv)
    if unknown:  # said by the command's own parser, with its own usage
        arguments.parser.error(f"unrecognized arguments: {' '.join(unknown)}")
    from ..errors import LsysError  # after parsing: --help never loads numpy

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
        shown.append(f"... and {count(len(lines) - MOST_LINES, 'line')} more")
    return "\n".join(shown)


def _quiet_stdout() -> None:
    """After a closed pipe: send what is left of stdout nowhere, so that Python's flush at
    exit does not fail a second time."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)


if __name__ == "__main__":
    sys.exit(main())
