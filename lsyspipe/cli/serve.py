"""``lsyspipe serve``: the live page, until Ctrl-C."""

from __future__ import annotations

import argparse
import webbrowser

from .options import Commands, add_budget, add_memory, command, paths_argument


def serve_command(commands: Commands) -> None:
    """Declare ``lsyspipe serve``."""
    serve = command(
        commands,
        "serve",
        help="a live page that redraws each spec when its file is saved",
        description="Serve a page of the specs under PATH (default specs/) at "
        "http://HOST:PORT/: the list of them, and for each its drawing, the strip of its "
        "iterations, its measurements and its checks, redrawn by itself within a second of "
        "every save of its file (a file that no longer loads shows its located problems "
        "over its last good drawing). Controls for the depth, the angle and the seed redraw "
        "it without touching the file, and say the YAML lines that keep the change. It "
        "answers only requests for HOST (127.0.0.1 unless told) and shows only the specs "
        "under PATH. Needs the optional extra: pip install 'lsyspipe[serve]'. Ctrl-C stops it.",
        examples="""
            lsyspipe serve                          # specs/ at http://127.0.0.1:8000/
            lsyspipe serve my-specs/ --port 8765 --open
        """,
    )
    paths_argument(serve)
    serve.add_argument(
        "--host", default="127.0.0.1", help="the address to listen on (default 127.0.0.1)"
    )
    serve.add_argument("--port", type=_port, default=8000, help="the port (default 8000)")
    serve.add_argument("--open", action="store_true", help="open the page in a browser")
    add_budget(serve)
    add_memory(serve)
    serve.set_defaults(run=_serve)


def _port(text: str) -> int:
    """A port number, 1 to 65535."""
    try:
        port = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a port number") from None
    if not 1 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"{port} is not a port number (1 to 65535)")
    return port


def _serve(arguments: argparse.Namespace) -> int:
    from pathlib import Path

    from ..errors import LsysError
    from .options import limits_of

    try:  # the live page is a face of lsyspipe.pipeline, as this command line is
        from ..live import app
    except ImportError:
        from ..live import INSTALL

        raise LsysError(INSTALL) from None

    def ready(url: str) -> None:
        print(f"serving {url} (Ctrl-C stops it)", flush=True)
        if arguments.open:
            webbrowser.open(url)

    paths = [Path(p) for p in arguments.paths]
    app.run(paths, arguments.host, arguments.port, ready=ready, limits=limits_of(arguments))
    return 0
