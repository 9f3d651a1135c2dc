"""``lsyspipe plot``: a spec as a pen plotter's page, and what plotting it takes."""

from __future__ import annotations

import argparse
from pathlib import Path

from .. import folders
from ..limits import DEFAULT
from .options import (
    Commands,
    add_budget,
    add_memory,
    command,
    count,
    depth_option,
    limits_of,
    natural,
    spec_argument,
)


def plot_command(commands: Commands) -> None:
    """Declare ``lsyspipe plot``."""
    plot = command(
        commands,
        "plot",
        help="write a spec as a pen plotter's page (SVG in millimetres, or HPGL)",
        description="Write iteration N of a spec as a page for a pen plotter, through vpype "
        "(pip install 'lsyspipe[plot]'): the drawing's strokes (one per run of joined "
        "segments, merged where they meet end to end), one layer per pen colour, ordered to "
        "cut the pen's travel in the air, fitted inside the page's margins; then print the "
        "strokes, the pen-down and pen-up lengths (the turtle's order's beside them) and an "
        "estimated plotting time. FILE is plots/NAME/NAME-nN.svg (.hpgl) unless -o says "
        "otherwise.",
        examples="""
            lsyspipe plot specs/heighway-dragon.yaml --page a4     # one stroke, no travel
            lsyspipe plot specs/fractal-plant.yaml --sort two-opt --page a3 --landscape
            lsyspipe plot specs/fractal-plant.yaml --format hpgl --device hp7475a
        """,
    )
    spec_argument(plot)
    depth_option(plot)
    plot.add_argument("-o", "--out", metavar="FILE", help="the file to write")
    plot.add_argument(
        "--page", default="a4", help="a4, a3, letter, ... or WxH such as 210x297mm (default a4)"
    )
    plot.add_argument("--margin", default="15mm", help="kept clear all round (default 15mm)")
    plot.add_argument("--landscape", action="store_true", help="the page's longer side across")
    plot.add_argument("--format", help="svg or hpgl (default: by -o's suffix, else svg)")
    plot.add_argument("--device", help="the HPGL plotter, one of vpype's (e.g. hp7475a)")
    plot.add_argument(
        "--sort",
        default="greedy",
        help="the strokes' order: none (the turtle's), greedy (vpype's linesort) or two-opt "
        "(with its 2-opt pass) (default greedy)",
    )
    plot.add_argument(
        "--speed", type=float, default=40.0, metavar="MM_PER_S", help="for the time estimate"
    )
    add_budget(plot)
    add_memory(plot)
    for flag, default, what in (
        ("--max-plot-points", DEFAULT.max_plot_points, "a plot of more points"),
        ("--max-two-opt-strokes", DEFAULT.max_two_opt_strokes, "2-opt over more strokes"),
    ):
        plot.add_argument(
            flag,
            type=natural,
            default=default,
            metavar="N",
            help=f"refuse {what} (default: {default:,})",
        )
    plot.set_defaults(run=_plot)


def _plot(arguments: argparse.Namespace) -> int:
    from .. import pipeline

    fmt = arguments.format or ("hpgl" if str(arguments.out).endswith(".hpgl") else "svg")
    spec = pipeline.load(arguments.spec)
    doc = pipeline.plot(
        spec,
        arguments.n,
        page=arguments.page,
        margin=arguments.margin,
        landscape=arguments.landscape,
        sort=arguments.sort,
        speed=arguments.speed,
        limits=limits_of(arguments),
    )
    n = spec.iterations if arguments.n is None else arguments.n
    out = arguments.out or Path(folders.PLOTS, spec.name, f"{spec.name}-n{n}.{fmt}")
    print(pipeline.write_plot(doc, out, fmt, arguments.device))
    figures = pipeline.plot_figures(doc)
    minutes, seconds = divmod(round(figures.seconds), 60)
    print(
        f"{count(figures.strokes, 'stroke')}; pen down {figures.pen_down:,.1f} mm, pen up "
        f"{figures.pen_up:,.1f} mm (in the turtle's order {figures.pen_up_unsorted:,.1f} mm); "
        f"about {minutes} min {seconds} s at {figures.speed:g} mm/s"
    )
    return 0
