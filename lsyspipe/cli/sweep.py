"""``lsyspipe sweep``: a family of fractals measured, here or on a Dask cluster."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from .. import folders
from ..limits import DEFAULT
from .options import Commands, add_budget, add_memory, command, count, natural, out_option


def sweep_command(commands: Commands) -> None:
    """Declare ``lsyspipe sweep``."""
    sweep = command(
        commands,
        "sweep",
        help="measure a family of fractals: one spec's parameters varied, checked against theory",
        description="Run the sweep FILE: vary a spec's constants or fields over a grid (every "
        "combination), measure each variant and check it against the sweep's expectations "
        "(expressions of the varied names). Writes DIR/NAME/results.csv (a row per variant, "
        "the same bytes on every run), timings.json, a plot of each measure against each "
        "varied name with the expected curve, a contact sheet and index.html. Rows whose "
        "variant is unchanged are reused from the run before; an interrupted run keeps "
        "its finished rows. Exit 1 when a variant fails an expectation.",
        examples="""
            lsyspipe sweep sweeps/koch-length.yaml           # into swept/koch-length/
            lsyspipe sweep sweeps/cesaro-angle.yaml --jobs 2
            lsyspipe sweep sweeps/plant-seeds.yaml --dask local --jobs 2
            lsyspipe sweep sweeps/plant-seeds.yaml --dask tcp://scheduler:8786
        """,
    )
    sweep.add_argument("file", metavar="FILE", help="a sweep file")
    out_option(sweep, folders.SWEPT)
    sweep.add_argument(
        "--jobs", type=natural, default=None, help="worker processes (default: one a core)"
    )
    sweep.add_argument(
        "--dask",
        metavar="ADDRESS",
        help="run on the Dask scheduler at ADDRESS (tcp://HOST:PORT), or 'local' for a cluster "
        "of --jobs workers here (pip install 'lsyspipe[dask]')",
    )
    add_budget(sweep)
    add_memory(sweep)
    sweep.add_argument(
        "--max-sweep-symbols",
        type=natural,
        default=DEFAULT.max_sweep_symbols,
        metavar="N",
        help="refuse sweeps whose words come to more symbols "
        f"(default: {DEFAULT.max_sweep_symbols:,})",
    )
    sweep.set_defaults(run=_sweep)


def _sweep(arguments: argparse.Namespace) -> int:
    from pathlib import Path

    from .. import pipeline
    from .options import limits_of

    bar: Any = None

    def progress(done: int, total: int, variant: Any, ok: bool) -> None:
        nonlocal bar
        values = ", ".join(f"{k} = {v:g}" for k, v in variant.values.items())
        if not sys.stderr.isatty():
            print(f"[{done}/{total}] {values}{'' if ok else ' failed'}", file=sys.stderr)
            return
        if bar is None:
            from tqdm import tqdm

            bar = tqdm(total=total, file=sys.stderr, unit="variant", initial=done - 1)
        bar.set_postfix_str(values, refresh=False)
        bar.update(1)

    try:
        done = pipeline.sweep(
            arguments.file,
            Path(arguments.out),
            jobs=arguments.jobs,
            dask=arguments.dask,
            limits=limits_of(arguments),
            progress=progress,
        )
    finally:
        if bar is not None:
            bar.close()
    made = len(done.rows) - done.reused
    print(
        f"{count(len(done.rows), 'variant')} in {done.folder / 'index.html'} "
        f"({made} measured, {done.reused} reused)"
    )
    if done.failed:
        shown = ", ".join(map(str, done.failed[:20]))
        print(
            f"failed: {count(len(done.failed), 'variant')} ({shown}): see results.csv",
            file=sys.stderr,
        )
        return 1
    return 0
