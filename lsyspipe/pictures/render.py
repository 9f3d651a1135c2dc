"""Rendering: :class:`~lsyspipe.drawing.geometry.Geometry` -> SVG text, and -> PNG.

The geometry is in y-up mathematical coordinates; the SVG's y axis points down, so y is
flipped here and nowhere else, and no picture comes out mirrored. Coordinates are written as
integers in tenths of a pixel (the ``viewBox`` is ten times the pixel size): compact, exact
to well under a pixel, and fast to format. Each run of joined segments is one ``M ... L ...``
in a single ``<path>``; a drawing whose segments differ in width or colour has one
``<path>`` per (width, colour), and its filled polygons come after the lines.

A PNG of a drawing (:func:`png_drawing`) is drawn straight with cairo through cairocffi, the
library cairosvg itself draws with: the same frame, the same integer coordinates, strokes and
leaves as the SVG, so the pixels are those cairosvg makes of :func:`svg_document`, without
writing and parsing the text. The paths reach cairo as path data that numpy lays out
(:mod:`lsyspipe.pictures.cairopath`), every stroke of a drawing at once, not one call per
point. A strip (:func:`png_strip`) is drawn straight too,
its panels and captions placed as cairosvg places a nested ``<svg>`` and a ``<text>``, its
leaves as it draws an SVG arc, so that it is cairosvg's picture, byte for byte
(:mod:`lsyspipe.pictures.strip`). The note of
an empty drawing goes through cairosvg (:func:`png_bytes`).
"""

from __future__ import annotations

import functools
import io
import math
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from html import escape
from pathlib import Path
from typing import Any

import numpy as np

from ..drawing.geometry import Bounds, Geometry, Polygon, polylines, run_starts
from ..errors import RenderError
from ..files import write_atomic
from ..spec.model import Style
from . import cairopath, libcairo

__all__ = [
    "SUBPIXELS",
    "Frame",
    "caption_font",
    "caption_height",
    "fit_frame",
    "paint_marks",
    "painted",
    "painted_panel",
    "panel_pixels",
    "png_bytes",
    "png_drawing",
    "rgb",
    "svg_document",
    "svg_drawn",
    "svg_growth",
    "svg_strip",
    "write_png",
    "write_svg",
]

#: Units of the SVG coordinates per pixel.
SUBPIXELS = 10
#: The blank border around the drawing, as a fraction of the image's longer side.
MARGIN = 0.02
#: Points cairo strokes at a time: its stroker takes up to about 500 bytes a point (the
#: Heighway dragon at n = 22, 4 million points in one stroke, peaked at 2.3 GB).
_STROKE_BLOCK = 1 << 18
#: Points formatted or handed to cairo at a time.
_BLOCK = 1 << 20


@dataclass(frozen=True)
class Frame:
    """Where the drawing lands: pixel width and height, and the map from geometry to units."""

    width: int
    height: int
    scale: float
    xmin: float
    ymax: float
    margin: float

    def units(self, points: np.ndarray) -> np.ndarray:
        """Geometry points ``(..., 2)`` -> integer SVG units, y flipped."""
        out = np.empty(points.shape, dtype=np.float64)
        out[..., 0] = (points[..., 0] - self.xmin) * self.scale + self.margin
        out[..., 1] = (self.ymax - points[..., 1]) * self.scale + self.margin
        return np.rint(out * SUBPIXELS).astype(np.int64)


def fit_frame(geometry: Geometry, style: Style, bounds: Bounds | None = None) -> Frame:
    """The frame ``geometry`` fits, or ``bounds`` if given (frames that must all agree)."""
    bounds = bounds or geometry.bounds()
    size = style.size
    widest = 0.0
    if geometry.segment_count:  # the widest stroke of :func:`_strokes`
        widths = geometry.widths
        widest = style.stroke_width * (1.0 if widths is None else float(widths.max()))
    # A stroke wider than a quarter of the picture is drawn, but widens the frame no more.
    margin = min(max(MARGIN * size, style.stroke_width, widest, style.leaf_size), size / 4) + 1
    if bounds is None:
        return Frame(size, size, 1.0, 0.0, 0.0, margin)
    extent = bounds.size or 1.0
    scale = (size - 2 * margin) / extent
    if not math.isfinite(scale):  # a drawing too small for floats to enlarge: a point
        scale = 0.0
    width = max(1, _ceil(bounds.width * scale + 2 * margin))
    height = max(1, _ceil(bounds.height * scale + 2 * margin))
    return Frame(width, height, scale, bounds.xmin, bounds.ymax, margin)


def _ceil(pixels: float) -> int:
    """The whole pixels that hold ``pixels``, blind to float noise: 512.0000000001 is 512."""
    return math.ceil(pixels - 1e-6)


def svg_document(geometry: Geometry, style: Style, title: str = "", empty_note: str = "") -> str:
    """The SVG text of ``geometry`` drawn in ``style``.

    An empty drawing gives a blank image that says ``empty_note`` (or that it draws nothing).
    """
    frame = fit_frame(geometry, style)
    return "".join(
        [
            _svg_open(frame.width, frame.height, SUBPIXELS),
            f"<title>{escape(title)}</title>\n" if title else "",
            _content(geometry, style, frame, empty_note),
            "</svg>\n",
        ]
    )


def svg_strip(
    geometries: Sequence[Geometry],
    style: Style,
    labels: Sequence[str],
    bounds: Bounds | None = None,
) -> str:
    """The drawings side by side, each fitted to a square panel of ``style.size`` pixels
    (or all to ``bounds``) and captioned by its label: the construction step by step."""
    panel = style.size
    width, height = panel * len(geometries), panel + caption_height(panel)
    parts = [_svg_open(width, height), _background(style)]
    for i, (geometry, label) in enumerate(zip(geometries, labels, strict=True)):
        parts.append(_panel(geometry, style, label, i * panel, bounds))
    parts.append("</svg>\n")
    return "".join(parts)


def svg_growth(
    geometries: Sequence[Geometry],
    style: Style,
    labels: Sequence[str],
    times: Sequence[float],
    period: float,
    bounds: Bounds | None = None,
) -> str:
    """An animated SVG (SMIL, no script) of one panel as :func:`svg_strip` draws it: panel
    ``i`` is shown from ``times[i]`` to ``times[i + 1]`` seconds (the last to the end of the
    ``period``), and the whole repeats."""
    panel = style.size
    parts = [_svg_open(panel, panel + caption_height(panel)), _background(style)]
    ends = [*times[1:], period]
    for geometry, label, start, end in zip(geometries, labels, times, ends, strict=True):
        parts.append(_shown(_panel(geometry, style, label, 0, bounds), start, end, period))
    parts.append("</svg>\n")
    return "".join(parts)


def svg_drawn(
    whole: Geometry, parts: Sequence[Geometry], style: Style, times: Sequence[float], period: float
) -> str:
    """An animated SVG (SMIL, no script) of ``whole`` drawn part by part: part ``i`` appears
    at ``times[i]`` seconds and stays to the end of the ``period``; the whole repeats."""
    frame = fit_frame(whole, style)
    out = [_svg_open(frame.width, frame.height, SUBPIXELS), _background(style)]
    for part, start in zip(parts, times, strict=True):
        out.append(_shown(_marks(part, style, frame), start, period, period))
    out.append("</svg>\n")
    return "".join(out)


def _svg_open(width: int, height: int, units: int = 1) -> str:
    """The start of an SVG of ``width`` by ``height`` pixels, ``units`` to a pixel inside."""
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width * units} {height * units}">\n'
    )


def caption_height(panel: int) -> int:
    """The height of the caption under a strip's panel of ``panel`` pixels."""
    return max(12, panel // 10)


def caption_font(panel: int, label: str) -> int:
    """The caption's font size: a long one is set smaller to fit its panel (a letter is
    about 0.6 of its size wide)."""
    return min(caption_height(panel) * 2 // 3, int(panel / 0.6 / max(1, len(label) + 2)))


def _background(style: Style) -> str:
    return f'<rect width="100%" height="100%" fill="{escape(style.background)}"/>\n'


def _panel(geometry: Geometry, style: Style, label: str, left: int, bounds: Bounds | None) -> str:
    """One square panel of a strip, ``left`` pixels from the left: the drawing, its caption."""
    panel, caption = style.size, caption_height(style.size)
    font = caption_font(panel, label)
    frame = fit_frame(geometry, style, bounds)
    x = left + (panel - frame.width) // 2
    y = (panel - frame.height) // 2
    return "".join(
        [
            f'<svg x="{x}" y="{y}" width="{frame.width}" height="{frame.height}" '
            f'viewBox="0 0 {frame.width * SUBPIXELS} {frame.height * SUBPIXELS}">\n',
            _content(geometry, style, frame, "nothing to draw"),
            "</svg>\n",
            f'<text x="{left + panel // 2}" y="{panel + caption * 3 // 4}" '
            f'text-anchor="middle" font-family="sans-serif" font-size="{font}" '
            f'fill="{escape(style.stroke)}">{escape(label)}</text>\n',
        ]
    )


def _shown(layer: str, start: float, end: float, period: float) -> str:
    """``layer`` visible from ``start`` to ``end`` seconds of every ``period``."""
    if start <= 0 and end >= period:
        return layer
    if start <= 0:
        values, times = "visible;hidden", f"0;{end / period:.6f}"
    elif end >= period:
        values, times = "hidden;visible", f"0;{start / period:.6f}"
    else:
        values, times = "hidden;visible;hidden", f"0;{start / period:.6f};{end / period:.6f}"
    return (
        f'<g visibility="{values.split(";")[0]}">'
        f'<animate attributeName="visibility" values="{values}" keyTimes="{times}" '
        f'dur="{period:g}s" calcMode="discrete" repeatCount="indefinite"/>\n{layer}</g>\n'
    )


def _content(geometry: Geometry, style: Style, frame: Frame, empty_note: str) -> str:
    """The background, lines, leaves (or a note that nothing is drawn) of one frame."""
    parts = [_background(style), _marks(geometry, style, frame)]
    if geometry.is_empty:
        note = empty_note or "nothing to draw"
        parts.append(
            f'<text x="50%" y="50%" text-anchor="middle" font-family="sans-serif" '
            f'font-size="{frame.width * SUBPIXELS // 20}" fill="{escape(style.stroke)}">'
            f"{escape(note)}</text>\n"
        )
    return "".join(parts)


def _marks(geometry: Geometry, style: Style, frame: Frame) -> str:
    """The lines, polygons and leaves of a drawing, on no background."""
    parts = []
    for lines, color, width in _strokes(geometry, style):
        parts.append(
            f'<path fill="none" stroke="{escape(color)}" '
            f'stroke-width="{width * SUBPIXELS:g}" stroke-linecap="round" '
            f'stroke-linejoin="round" d="{_path_data(lines, frame)}"/>\n'
        )
    for polygon in geometry.polygons:
        parts.append(
            f'<path fill="{escape(_color(style, polygon.color))}" stroke="none" '
            f'd="{_polygon_data(polygon, frame)}"/>\n'
        )
    if geometry.leaves.shape[0]:
        parts.append(
            f'<path fill="{escape(style.leaf_color)}" stroke="none" '
            f'd="{_circles(geometry.leaves, frame, style.leaf_size)}"/>\n'
        )
    return "".join(parts)


def _strokes(geometry: Geometry, style: Style) -> Iterator[tuple[Geometry, str, float]]:
    """The drawing's lines by stroke: each part, its colour and its width in pixels."""
    if not geometry.segment_count:
        return
    strokes, looks = _stroke_looks(geometry, style)
    if geometry.widths is None and geometry.colors is None:
        yield geometry, *looks[0]
        return
    for k, look in enumerate(looks):
        part = Geometry(geometry.vertices, geometry.draws[strokes == k], geometry.leaves[:0])
        yield part, *look


def _stroke_looks(geometry: Geometry, style: Style) -> tuple[np.ndarray, list[tuple[str, float]]]:
    """Each segment's stroke, and each stroke's colour and width in pixels: stroke ``k`` is
    the ``k``-th (width, colour) the pen used, or the style's own where it set neither."""
    count = geometry.segment_count
    if geometry.widths is None and geometry.colors is None:
        return np.zeros(count, np.int64), [(style.stroke, style.stroke_width)]
    widths = np.ones(count) if geometry.widths is None else geometry.widths
    colors = np.zeros(count, np.int64) if geometry.colors is None else geometry.colors
    keys = np.stack([widths, colors.astype(np.float64)], axis=1)
    unique, first, which = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    used = np.argsort(first)  # in the order the pen first used them
    rank = np.empty_like(used)
    rank[used] = np.arange(len(used))
    pairs = unique[used].tolist()
    looks = [(_color(style, int(color)), style.stroke_width * width) for width, color in pairs]
    return rank[which.ravel()], looks


def _color(style: Style, index: int) -> str:
    colors = style.colors
    return colors[index % len(colors)]


def _polygon_data(polygon: Polygon, frame: Frame) -> str:
    x, *rest = frame.units(polygon.points).ravel().tolist()
    return f"M{x} " + " ".join(map(str, rest)) + "Z"


def _path_data(geometry: Geometry, frame: Frame) -> str:
    """``M x y x y ...`` for each polyline (after an ``M``, further pairs are line-tos).

    A block of points at a time, its numbers formatted at once; each polyline's ``M`` then
    takes the place of the space before its first number, found from the digit counts."""
    parts = []
    for units, first in _blocks(geometry, frame):
        numbers = units.ravel()  # never negative: inside the frame
        text = bytearray(" " + " ".join(map(str, numbers.tolist())), "ascii")
        digits = np.ones(numbers.size, dtype=np.int64)
        positive = numbers > 0
        digits[positive] = np.floor(np.log10(numbers[positive])).astype(np.int64) + 1
        separators = np.cumsum(digits + 1) - (digits + 1)  # the space before each number
        np.frombuffer(text, dtype=np.uint8)[separators[0::2][first]] = ord("M")
        parts.append(text)
    return b"".join(parts).decode("ascii")


def _blocks(
    geometry: Geometry, frame: Frame, block: int = _BLOCK
) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """The drawing's polylines as integer SVG units, ``block`` points at a time, with
    whether each point begins a polyline: memory stays bounded for any drawing."""
    points, firsts = geometry.paths()
    is_first = np.zeros(len(points), dtype=bool)
    is_first[firsts] = True
    for low in range(0, len(points), block):
        yield frame.units(points[low : low + block]), is_first[low : low + block]


def _circles(points: np.ndarray, frame: Frame, radius: float) -> str:
    r = max(1, round(radius * SUBPIXELS))
    centres = frame.units(points)
    return "".join(
        f"M{x - r} {y}a{r} {r} 0 1 0 {2 * r} 0a{r} {r} 0 1 0 {-2 * r} 0"
        for x, y in centres.tolist()
    )


def png_bytes(svg: str) -> bytes:
    """Rasterise SVG text with cairosvg at the SVG's own pixel size."""
    libcairo.cairocffi()  # before cairosvg imports it, the quick way
    import cairosvg  # heavy: imported only when a PNG is asked for

    try:
        data: bytes = cairosvg.svg2png(bytestring=svg.encode("utf-8"))
    except Exception as error:  # cairosvg raises many types; the user gets one
        raise RenderError(f"cairosvg could not render the SVG: {error}") from error
    return data


def png_drawing(geometry: Geometry, style: Style, empty_note: str = "") -> bytes:
    """The PNG of :func:`svg_document` of ``geometry``, drawn directly with cairo: what
    cairosvg makes of the SVG (the same pixels on the bundled specs; round leaves differ by
    an RMS of 0.1)."""
    if geometry.is_empty:  # the picture is a note: text, which cairosvg lays out
        return png_bytes(svg_document(geometry, style, empty_note=empty_note))
    cairo = libcairo.cairocffi()  # what cairosvg draws with; imported only for a PNG

    frame = fit_frame(geometry, style)
    surface, context = _canvas(cairo, frame.width, frame.height, style)
    paint_marks(cairo, context, geometry, style, frame)
    out = io.BytesIO()
    surface.write_to_png(out)
    return out.getvalue()


def painted(whole: Geometry, parts: Iterable[Geometry], style: Style) -> Iterator[np.ndarray]:
    """The picture of ``whole`` as it is drawn: after each of ``parts`` (pieces of it, in
    order) is painted over the ones before, the pixels so far (:func:`_colours`).
    One canvas throughout, so the work is the drawing's once, not once a frame."""
    cairo = libcairo.cairocffi()

    frame = fit_frame(whole, style)
    surface, context = _canvas(cairo, frame.width, frame.height, style)
    for part in parts:
        paint_marks(cairo, context, part, style, frame)
        surface.flush()
        yield _colours(surface, frame.width)


def panel_pixels(
    geometry: Geometry,
    style: Style,
    label: str,
    bounds: Bounds | None = None,
    painted: Any = None,
) -> np.ndarray:
    """One panel of :func:`svg_strip` (the drawing fitted to its square, the caption under
    it) as pixels (:func:`_colours`), drawn straight with cairo: what cairosvg makes
    of the panel, without writing and parsing its text. ``painted``: the drawing's panel
    without a caption (:func:`painted_panel`) when it is painted already, as for frames of
    a drawing that stopped growing; the caption is drawn over a copy."""
    cairo = libcairo.cairocffi()
    drawn = painted if painted is not None else painted_panel(geometry, style, bounds)
    surface = cairo.ImageSurface(cairo.FORMAT_ARGB32, drawn.get_width(), drawn.get_height())
    context = cairo.Context(surface)
    context.set_source_surface(drawn)
    context.set_operator(cairo.OPERATOR_SOURCE)  # its pixels as they are
    context.paint()
    context.set_operator(cairo.OPERATOR_OVER)
    panel, caption = style.size, caption_height(style.size)
    _centred(context, label, panel / 2, panel + caption * 3 // 4, caption_font(panel, label), style)
    surface.flush()
    return _colours(surface, panel)


def painted_panel(geometry: Geometry, style: Style, bounds: Bounds | None = None) -> Any:
    """The cairo surface of a panel of :func:`panel_pixels` before its caption."""
    cairo = libcairo.cairocffi()
    panel, caption = style.size, caption_height(style.size)
    frame = fit_frame(geometry, style, bounds)
    surface, context = _canvas(cairo, panel, panel + caption, style)
    x, y = (panel - frame.width) // 2, (panel - frame.height) // 2
    context.translate(x * SUBPIXELS, y * SUBPIXELS)  # in SVG units, as the canvas is
    paint_marks(cairo, context, geometry, style, frame)
    context.identity_matrix()  # the text in pixels
    if geometry.is_empty:
        _centred(context, "nothing to draw", panel / 2, panel / 2, frame.width // 20, style)
    surface.flush()
    return surface


def _centred(context: Any, text: str, x: float, y: float, size: float, style: Style) -> None:
    """``text`` centred on ``x`` on the baseline ``y``, as SVG's ``text-anchor="middle"``."""
    context.select_font_face("sans-serif")
    context.set_font_size(size)
    context.set_source_rgb(*rgb(style.stroke))
    context.move_to(x - context.text_extents(text)[4] / 2, y)  # half its advance
    context.show_text(text)


def _colours(surface: Any, width: int) -> np.ndarray:
    """A cairo surface's pixels as ``(height, width)`` colours ``0xRRGGBB``: cairo's are
    words ``0xAARRGGBB`` (native-endian), and every pixel of ours is opaque."""
    stride = surface.get_stride() // 4
    words = np.frombuffer(surface.get_data(), np.uint32).reshape(-1, stride)
    colours: np.ndarray = words[:, :width] & 0xFFFFFF
    return colours


def _canvas(cairo: Any, width: int, height: int, style: Style) -> tuple[Any, Any]:
    """A cairo surface of ``width`` by ``height`` pixels painted with the background, and
    its context in SVG units."""
    surface = cairo.ImageSurface(cairo.FORMAT_ARGB32, width, height)
    context = cairo.Context(surface)
    context.set_source_rgb(*rgb(style.background))
    context.paint()
    context.scale(1 / SUBPIXELS, 1 / SUBPIXELS)  # as the SVG's viewBox does
    context.set_line_cap(cairo.LINE_CAP_ROUND)
    context.set_line_join(cairo.LINE_JOIN_ROUND)
    return surface, context


def paint_marks(
    cairo: Any,
    context: Any,
    geometry: Geometry,
    style: Style,
    frame: Frame,
    leaves: bool = True,
) -> None:
    """Lines, then polygons, then (with ``leaves``) leaves, as :func:`_marks` writes them."""
    if geometry.path_points > _STROKE_BLOCK:  # a stroke at a time, in blocks
        for lines, color, width in _strokes(geometry, style):
            context.set_line_width(width * SUBPIXELS)
            context.set_source_rgb(*rgb(color))
            _stroke_path(cairo, context, lines, frame)
    elif geometry.segment_count:
        _stroke_all(cairo, context, geometry, style, frame)
    if geometry.polygons:
        _fill_polygons(cairo, context, geometry, style, frame)
    if leaves and geometry.leaves.shape[0]:
        radius = max(1, round(style.leaf_size * SUBPIXELS))
        context.set_source_rgb(*rgb(style.leaf_color))
        centres = frame.units(geometry.leaves).tolist()
        for low in range(0, len(centres), _STROKE_BLOCK // 16):  # an arc is ~16 path items
            for x, y in centres[low : low + _STROKE_BLOCK // 16]:
                context.new_sub_path()
                context.arc(x, y, radius, 0, 2 * math.pi)
            context.fill()


def _fill_polygons(
    cairo: Any, context: Any, geometry: Geometry, style: Style, frame: Frame
) -> None:
    """Fill each polygon in turn. A plant has thousands of small leaves, so the path data
    of them all are laid out at once (:func:`~lsyspipe.pictures.cairopath.polygon_items`)
    and each polygon's handed to cairo as a slice of them, its colour set only where it
    changes, and the context's status checked once at the end (cairocffi's methods check it
    after every call, which costs more than the call)."""
    lib, pointer, polygons = cairo.cairo, context._pointer, geometry.polygons
    units = frame.units(np.concatenate([polygon.points for polygon in polygons]))
    sizes = np.array([len(polygon.points) for polygon in polygons])
    data, starts, items = cairopath.polygon_items(cairo, units, sizes)
    path, first = cairopath.path_of(cairo, data)
    color = None
    for polygon, start, length in zip(polygons, starts.tolist(), items.tolist(), strict=True):
        path.data, path.num_data = first + start, length
        lib.cairo_append_path(pointer, path)
        if polygon.color != color:
            lib.cairo_set_source_rgb(pointer, *rgb(_color(style, polygon.color)))
            color = polygon.color
        lib.cairo_fill(pointer)
    context._check_status()


def _stroke_all(cairo: Any, context: Any, geometry: Geometry, style: Style, frame: Frame) -> None:
    """Stroke a drawing of at most :data:`_STROKE_BLOCK` path points as :func:`_strokes`
    parts it, each part's polylines one path: the segments ordered by stroke (in the pen's
    order within each), laid out as polylines that also break where the stroke changes,
    and each stroke's path handed to cairo as a slice of the path data of them all. A plant
    has a stroke for each width, and building each part alone cost more than stroking it;
    the context's status is checked once, at the end, as :func:`_fill_polygons` does."""
    lib, pointer = cairo.cairo, context._pointer
    strokes, looks = _stroke_looks(geometry, style)
    if len(looks) == 1:  # the drawing's own polylines, as they are
        points, firsts = geometry.paths()
        at = [0, len(points)]
    else:
        order = np.argsort(strokes, kind="stable")
        strokes = strokes[order]
        starts, ends = geometry.starts[order], geometry.ends[order]
        runs = run_starts(starts, ends, strokes[1:] != strokes[:-1])
        points, firsts = polylines(starts, ends, runs)
        # A stroke's first point follows the segments and polylines of the strokes before.
        begins = np.searchsorted(strokes, np.arange(len(looks) + 1))
        at = (begins + np.searchsorted(runs, begins)).tolist()
    is_first = np.zeros(len(points), dtype=bool)
    is_first[firsts] = True
    items = cairopath.polyline_items(cairo, frame.units(points), is_first)
    path, first = cairopath.path_of(cairo, items)
    for k, (color, width) in enumerate(looks):
        lib.cairo_set_line_width(pointer, width * SUBPIXELS)
        lib.cairo_set_source_rgb(pointer, *rgb(color))
        path.data, path.num_data = first + 2 * at[k], 2 * (at[k + 1] - at[k])
        lib.cairo_append_path(pointer, path)
        lib.cairo_stroke(pointer)
    context._check_status()


def _stroke_path(cairo: Any, context: Any, geometry: Geometry, frame: Frame) -> None:
    """Stroke the drawing's polylines, a block of points at a time: cairo's stroker takes
    some hundred bytes a point of the path it strokes (running out of memory inside it is a
    crash), so no path it is handed is longer than :data:`_STROKE_BLOCK`. A polyline that
    goes on into the next block starts there again from its last point; round caps on both
    sides of the cut cover what the round join would have. Drawings of fewer points are
    stroked by :func:`_stroke_all`."""
    last: np.ndarray | None = None
    for units, first in _blocks(geometry, frame, _STROKE_BLOCK):
        if last is not None and not first[0]:
            units = np.concatenate([last[None], units])
            first = np.concatenate([[True], first])
        data = cairopath.polyline_items(cairo, units, first)
        path, _ = cairopath.path_of(cairo, data)
        cairo.cairo.cairo_append_path(context._pointer, path)
        context.stroke()
        last = units[-1]


@functools.cache
def rgb(color: str) -> tuple[float, float, float]:
    """A CSS hex colour (#rgb or #rrggbb, as the schema allows) as cairo's 0..1 floats."""
    digits = color.lstrip("#")
    if len(digits) == 3:
        digits = "".join(d * 2 for d in digits)
    return tuple(int(digits[i : i + 2], 16) / 255 for i in (0, 2, 4))  # type: ignore[return-value]


def write_svg(path: str | Path, svg: str) -> Path:
    """Write the SVG text ``svg`` to ``path`` atomically."""
    return write_atomic(path, svg)


def write_png(path: str | Path, geometry: Geometry, style: Style, empty_note: str = "") -> Path:
    """Draw ``geometry`` in ``style`` as a PNG at ``path``, atomically."""
    return write_atomic(path, png_drawing(geometry, style, empty_note))
