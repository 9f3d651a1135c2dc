"""Plotter output: a drawing as a pen plotter draws it, through vpype (an optional extra).

A plotter wants strokes, not pixels: each run of joined segments is one stroke (the pen
stays down along it), one layer per colour (a pen each: the stroke colour or each colour
of the palette, and the leaves'), laid on a page in real units, fitted inside its margins
with the aspect ratio kept. vpype, the plotter community's library, then merges strokes
that meet end to end (``linemerge``) and orders them to cut the pen's travel in the air
(``linesort``, greedy or with its 2-opt pass), and writes the page: SVG in millimetres with
one Inkscape layer per pen, or HPGL for one of its devices. A closed stroke may start at
any of its points: each is begun where the pen's travel in and out is the shortest.

Units are vpype's: CSS pixels (96 to the inch); the figures are in millimetres.
"""

from __future__ import annotations

import copy
import io
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import Advice, ExpansionLimitError, LsysError
from ..limits import DEFAULT, Limits

if TYPE_CHECKING:
    from ..drawing.geometry import Geometry
    from ..spec.model import Spec, Style

__all__ = [
    "FIGURES",
    "FORMATS",
    "INSTALL",
    "SHEET",
    "SORTS",
    "SPEED",
    "Figures",
    "Page",
    "arranged",
    "check_strokes",
    "check_two_opt",
    "document",
    "figures",
    "page",
    "plotted",
    "predicted_points",
    "written",
]

#: How strokes are ordered: the turtle's order, vpype's greedy ``linesort``, and its 2-opt.
SORTS = ("none", "greedy", "two-opt")
#: What a page is written as.
FORMATS = ("svg", "hpgl")
#: What to do where vpype is not installed.
INSTALL = "plotter output needs vpype, an optional extra: pip install 'lsyspipe[plot]'"
#: CSS pixels (vpype's unit) to the millimetre.
PER_MM = 96 / 25.4
#: Strokes closer than this end to end are merged (vpype's own default, 0.05 mm).
MERGE_TOLERANCE = 0.05 * PER_MM
#: A pen's lift and drop, in seconds, for the time estimate.
LIFT_SECONDS = 0.1
#: How many depths below a refused one a plot's refusal looks at for the deepest that fits.
FITS_LOOKED_AT = 64
#: Points a circle of a leaf is drawn with.
LEAF_POINTS = 16
#: The speed the time estimate assumes where none is given, in millimetres a second.
SPEED = 40.0
#: The document properties (vpype metadata) that hold a plot's figures and its page.
FIGURES, SHEET = "lsyspipe_figures", "lsyspipe_page"


def vpype() -> Any:
    """The vpype module, or the refusal that says how to install it."""
    try:
        import vpype as vp
    except ImportError:
        raise LsysError(INSTALL) from None
    return vp


@dataclass(frozen=True)
class Page:
    """A sheet: its name as given (``a4``, ``210x297mm``), its width and height and the
    margin kept clear on every side, in CSS pixels."""

    name: str
    width: float
    height: float
    margin: float


def page(size: str = "a4", margin: str = "15mm", landscape: bool = False) -> Page:
    """The page ``size`` names (one of vpype's, or ``WxH`` with units), its longer side
    across where ``landscape``, with ``margin`` clear all round."""
    vp = vpype()
    try:
        width, height = vp.convert_page_size(size)
    except ValueError:
        names = ", ".join(n for n in vp.PAGE_SIZES if n != "tight")
        raise LsysError(
            f"page {size!r}: not a page size ({names}, or WxH such as 210x297mm)"
        ) from None
    try:
        clear = vp.convert_length(margin)
    except ValueError:
        raise LsysError(f"margin {margin!r}: not a length (such as 15mm, 0.5in, 1cm)") from None
    if landscape != (width > height):
        width, height = height, width
    if clear < 0 or 2 * clear >= min(width, height):
        raise LsysError(f"margin {margin}: leaves nothing of the page {size} to draw on")
    return Page(size, width, height, clear)


def plotted(
    spec: Spec,
    n: int,
    geometry: Geometry,
    sheet: Page,
    sort: str,
    speed: float = SPEED,
    *,
    limits: Limits = DEFAULT,
) -> Any:
    """The page of ``geometry``, iteration ``n`` of ``spec``: its strokes ordered by
    ``sort``, refused first where their points are over the limits; its figures and its
    page in the document's properties (:data:`FIGURES`, :data:`SHEET`)."""
    check_strokes(spec, n, points_of(geometry), sort, limits=limits)  # as drawn
    turtle_order = document(geometry, spec.style, sheet)
    if sort == "two-opt":
        check_two_opt(spec.name, n, _strokes(turtle_order), limits=limits)
    doc = arranged(turtle_order, sort)
    doc.set_property(FIGURES, figures(doc, turtle_order, speed))
    doc.set_property(SHEET, sheet)
    return doc


def check_strokes(
    spec: Spec, n: int, points: int | None, sort: str, *, limits: Limits = DEFAULT
) -> None:
    """Refuse a plot of iteration ``n`` whose strokes have ``points`` points (segment ends,
    polygon corners, leaves' circles; predicted where None, before anything is drawn)
    over ``max_plot_points``, naming the deepest depth known to fit."""
    if sort not in SORTS:
        raise LsysError(f"cannot sort by {sort!r} (sorts: {', '.join(SORTS)})")
    most = limits.max_plot_points
    points = predicted_points(spec, n) if points is None else points
    if points is None or points <= most:
        return
    fits = None  # the deepest depth known to fit: looked for among the few below n
    if spec.predictable:
        below = range(n - 1, max(n - 1 - FITS_LOOKED_AT, -1), -1)
        fits = next((k for k in below if (predicted_points(spec, k) or 0) <= most), None)
    raise ExpansionLimitError(
        f"{spec.name}: plotting n={n} takes {points:,} points, over the budget of {most:,}",
        predicted=points,
        budget=most,
        advice=Advice("n", raised=("max_plot_points",), fits=fits),
    )


def check_two_opt(name: str, n: int, strokes: int, *, limits: Limits = DEFAULT) -> None:
    """Refuse to order ``strokes`` strokes by 2-opt, whose passes grow with the square of
    the strokes, over ``max_two_opt_strokes`` (before any pass)."""
    most = limits.max_two_opt_strokes
    if strokes > most:
        raise ExpansionLimitError(
            f"{name}: ordering the {strokes:,} strokes of n={n} by 2-opt is over the budget "
            f"of {most:,} strokes",
            predicted=strokes,
            budget=most,
            advice=Advice("n", raised=("max_two_opt_strokes",), other="order them greedily"),
        )


def predicted_points(spec: Spec, n: int) -> int | None:
    """At most how many points the strokes of iteration ``n`` have, from the growth matrix:
    a point per segment, and one more for each stroke, which begins at the start, after a
    move and after a ``]``; every leaf a circle. None where the word is not known before it
    is made (stochastic rules, context, parameters)."""
    if not spec.predictable:
        return None
    from ..rewriting import growth
    from ..spec.actions import KINDS, actions_for

    each = {}  # a symbol's points, as above
    for symbol, actions in actions_for(spec).items():
        does = [KINDS[a.kind].does for a in actions]
        breaks = does.count("move") + does.count("pop")
        each[symbol] = does.count("draw") + breaks + does.count("leaf") * (LEAF_POINTS + 1)
    counts = growth.symbol_counts(spec, growth.effective_depth(spec, n))
    return 1 + sum(count * each.get(s, 0) for s, count in counts.items())


def points_of(geometry: Geometry) -> int:
    """The points the strokes of ``geometry`` have."""
    segments, runs = geometry.segment_count, geometry.run_count
    corners = sum(len(p.points) + 1 for p in geometry.polygons)
    return int(segments + runs + corners + geometry.leaves.shape[0] * (LEAF_POINTS + 1))


def document(geometry: Geometry, style: Style, sheet: Page) -> Any:
    """The drawing's strokes on ``sheet`` as a ``vpype.Document``: a layer per colour (its
    name and colour set), in the turtle's order, fitted and centred inside the margins."""
    vp = vpype()
    doc = vp.Document(page_size=(sheet.width, sheet.height))
    bounds = geometry.bounds()
    if bounds is None:
        return doc
    room = (sheet.width - 2 * sheet.margin, sheet.height - 2 * sheet.margin)
    scale = min(room[0] / (bounds.width or math.inf), room[1] / (bounds.height or math.inf))
    scale = scale if math.isfinite(scale) else 1.0
    left = (sheet.width - bounds.width * scale) / 2
    top = (sheet.height - bounds.height * scale) / 2

    def placed(points: np.ndarray) -> np.ndarray:  # y up to y down, onto the page
        x = (points[:, 0] - bounds.xmin) * scale + left
        y = (bounds.ymax - points[:, 1]) * scale + top
        return x + 1j * y

    extent = max(bounds.width, bounds.height) * scale  # the drawing's size on the page
    for layer, (color, lines) in enumerate(_layers(geometry, style, placed, extent), 1):
        collection = vp.LineCollection(lines)
        collection.set_property(vp.METADATA_FIELD_COLOR, vp.Color(color))
        collection.set_property(vp.METADATA_FIELD_NAME, f"pen {layer} {color}")
        doc.add(collection, layer, with_metadata=True)
    return doc


def _layers(
    geometry: Geometry, style: Style, placed: Any, extent: float
) -> list[tuple[str, list[np.ndarray]]]:
    """Each colour's strokes: the runs of each colour index's segments, the polygons'
    outlines, closed, in their colour; the leaves as circles in theirs, as large on a
    drawing ``extent`` across as on the picture."""
    from ..drawing.geometry import Geometry

    pens: dict[str, list[np.ndarray]] = {}
    colors = (
        np.zeros(geometry.segment_count, np.int64) if geometry.colors is None else geometry.colors
    )
    for index in dict.fromkeys(colors.tolist()):  # in the order the pen first used them
        part = Geometry(geometry.vertices, geometry.draws[colors == index], geometry.leaves[:0])
        lines = pens.setdefault(style.colors[index % len(style.colors)], [])
        points, firsts = part.paths()  # placed at once, then cut into runs
        lines += np.split(placed(points), firsts[1:]) if firsts.size else []
    for polygon in geometry.polygons:
        outline = placed(np.concatenate([polygon.points, polygon.points[:1]]))
        pens.setdefault(style.colors[polygon.color % len(style.colors)], []).append(outline)
    if geometry.leaves.shape[0]:
        radius = style.leaf_size / style.size * extent
        turn = np.exp(2j * np.pi * np.arange(LEAF_POINTS + 1) / LEAF_POINTS) * radius
        circles = [centre + turn for centre in placed(geometry.leaves)]
        pens.setdefault(style.leaf_color, []).extend(circles)
    return list(pens.items())


def arranged(doc: Any, sort: str) -> Any:
    """``doc`` as it is best plotted: strokes meeting end to end merged (as vpype's
    ``linemerge`` merges them, :func:`lsyspipe.exchange.merging.merge`) and ordered by
    vpype's ``linesort``, each closed stroke begun where the travel to and from it is
    shortest; for ``two-opt``, ordered with ``linesort --two-opt`` with and without merging
    first, whichever leaves the shorter travel; as it is for ``none``."""
    if sort == "none":
        return doc
    from .merging import merge

    merged = copy.deepcopy(doc)  # vpype's commands change the layers
    for collection in merged.layers.values():
        merge(collection, MERGE_TOLERANCE)
    if sort == "greedy":
        return _ordered(merged, "linesort")
    starts = [merged]
    if _strokes(merged) < _strokes(doc):  # merging first is not always the better start
        starts.append(copy.deepcopy(doc))
    return min((_ordered(start, "linesort --two-opt") for start in starts), key=_pen_up)


def _strokes(doc: Any) -> int:
    """The strokes of ``doc``, all its layers'."""
    return sum(len(layer) for layer in doc.layers.values())


def _ordered(doc: Any, pipeline: str) -> Any:
    """``doc`` through the vpype ``pipeline`` (which changes it), its closed strokes
    reseamed."""
    import vpype_cli

    done = vpype_cli.execute(pipeline, doc)
    for collection in done.layers.values():
        _reseamed(collection)
    return done


def _reseamed(collection: Any) -> None:
    """Each closed stroke of ``collection`` begun at the point that makes the pen's travel
    from the stroke before and to the stroke after the shortest (it may stay as it is)."""
    lines = collection.lines
    for i, line in enumerate(lines):
        if len(line) < 4 or abs(line[-1] - line[0]) > MERGE_TOLERANCE:
            continue
        before = lines[i - 1][-1] if i else None
        after = lines[i + 1][0] if i + 1 < len(lines) else None
        ring = line[:-1]
        cost = np.zeros(len(ring))
        for end in (e for e in (before, after) if e is not None):
            cost += np.abs(ring - end)
        at = int(np.argmin(cost))
        if at and cost[at] < cost[0]:
            lines[i] = np.concatenate([ring[at:], ring[: at + 1]])


@dataclass(frozen=True)
class Figures:
    """What plotting a page takes: its strokes, the pen's travel down (drawing) and up
    (between strokes) in millimetres, the travel up in the turtle's order, and an estimate
    of the time at ``speed`` millimetres a second with a pen lift per stroke."""

    strokes: int
    pen_down: float
    pen_up: float
    pen_up_unsorted: float
    seconds: float
    speed: float


def figures(doc: Any, unsorted: Any, speed: float) -> Figures:
    """The figures of ``doc``, against the ``unsorted`` one's pen-up travel."""
    strokes = _strokes(doc)
    down, up = float(doc.length()) / PER_MM, _pen_up(doc) / PER_MM
    seconds = (down + up) / speed + strokes * LIFT_SECONDS
    return Figures(strokes, down, up, _pen_up(unsorted) / PER_MM, seconds, speed)


def _pen_up(doc: Any) -> float:
    """The pen's travel in the air: between the strokes of each layer (a pen each), not
    from one pen's last stroke to the next pen's first."""
    return float(sum(float(layer.pen_up_length()[0]) for layer in doc.layers.values()))


def written(doc: Any, fmt: str, sheet: Page, device: str | None = None) -> str:
    """The page as ``fmt``: SVG (in millimetres, one Inkscape layer per pen), or HPGL for
    ``device`` (one of vpype's, whose papers include ``sheet``'s name)."""
    vp = vpype()
    out = io.StringIO()
    if fmt == "svg":
        vp.write_svg(out, doc, source_string="lsyspipe", set_date=False)
        return out.getvalue()
    landscape = sheet.width > sheet.height
    try:
        vp.write_hpgl(out, doc, sheet.name, landscape, False, device, None, quiet=True)
    except ValueError as error:
        devices = ", ".join(sorted(vp.config_manager.get_plotter_list()))
        raise LsysError(f"hpgl: {error} (devices: {devices})") from None
    return out.getvalue()
