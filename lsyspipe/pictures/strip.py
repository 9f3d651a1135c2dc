"""A strip's PNG drawn straight with cairo, byte for byte what cairosvg makes of
:func:`~lsyspipe.pictures.render.svg_strip`, without writing and parsing the SVG.

cairosvg enters each panel's nested ``<svg>`` by moving to it, clipping to its frame and
scaling by its ``viewBox``, sets a ``<text>`` letter by letter, each where the advances of
the ones before end, and turns the SVG arcs of the leaves into cairo's arcs at a tolerance
of its own: the same calls with the same numbers here give the same pixels.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from typing import Any

from ..drawing.geometry import Bounds, Geometry
from ..spec.model import Style
from . import libcairo
from .render import SUBPIXELS, Frame, caption_font, caption_height, fit_frame, paint_marks, rgb

__all__ = ["png_strip"]


def png_strip(
    geometries: Sequence[Geometry],
    style: Style,
    labels: Sequence[str],
    bounds: Bounds | None = None,
) -> bytes:
    """The PNG of :func:`svg_strip`, drawn straight with cairo: what cairosvg makes of the
    strip (each panel clipped to its frame and scaled as a nested ``<svg>`` is, each
    caption set letter by letter as cairosvg sets a ``<text>``), without writing and
    parsing its text."""
    cairo = libcairo.cairocffi()

    panel, caption = style.size, caption_height(style.size)
    surface = cairo.ImageSurface(cairo.FORMAT_ARGB32, panel * len(geometries), panel + caption)
    context = cairo.Context(surface)
    context.set_source_rgb(*rgb(style.background))
    context.paint()
    context.set_line_cap(cairo.LINE_CAP_ROUND)
    context.set_line_join(cairo.LINE_JOIN_ROUND)
    for i, (geometry, label) in enumerate(zip(geometries, labels, strict=True)):
        left = i * panel
        frame = fit_frame(geometry, style, bounds)
        context.save()
        _nested(context, left + (panel - frame.width) // 2, (panel - frame.height) // 2, frame)
        paint_marks(cairo, context, geometry, style, frame, leaves=False)
        _svg_leaves(context, geometry, style, frame)
        if geometry.is_empty:
            width, height = frame.width * SUBPIXELS, frame.height * SUBPIXELS
            _svg_text(context, "nothing to draw", width * 0.5, height * 0.5, width // 20, style)
        context.restore()
        font = caption_font(panel, label)
        _svg_text(context, label, left + panel // 2, panel + caption * 3 // 4, font, style)
    out = io.BytesIO()
    surface.write_to_png(out)
    return out.getvalue()


def _nested(context: Any, x: int, y: int, frame: Frame) -> None:
    """Enter a panel's nested ``<svg>`` as cairosvg does: moved to ``(x, y)``, clipped to
    the frame, scaled from its ``viewBox`` (the same products, so the same pixels)."""
    width, height = frame.width, frame.height
    context.translate(x, y)
    context.rectangle(0, 0, width, height)
    context.clip()
    scale = min(width / (width * SUBPIXELS), height / (height * SUBPIXELS))
    context.scale(scale, scale)
    context.translate(
        (width / scale - width * SUBPIXELS) / 2, (height / scale - height * SUBPIXELS) / 2
    )


def _svg_leaves(context: Any, geometry: Geometry, style: Style, frame: Frame) -> None:
    """The leaves as cairosvg draws :func:`_circles`' path: each circle two arcs of an SVG
    ``a`` command, turned into cairo's arcs by the same steps (its centre found from the
    end points, its angles by ``atan2``), flattened at cairosvg's tolerance."""
    if not geometry.leaves.shape[0]:
        return
    r = float(max(1, round(style.leaf_size * SUBPIXELS)))
    context.save()
    context.set_tolerance(0.00001)
    context.set_source_rgb(*rgb(style.leaf_color))
    for x, y in frame.units(geometry.leaves).tolist():
        x1, y1 = float(x - r), float(y)
        context.move_to(x1, y1)
        for x3 in (2 * r, -2 * r):
            _svg_arc(context, x1, y1, x3, r)
            x1 += x3
    context.fill()
    context.restore()


def _svg_arc(context: Any, x1: float, y1: float, x3: float, r: float) -> None:
    """``a r r 0 1 0 x3 0`` from ``(x1, y1)``, as cairosvg draws it."""
    xe, ye = _rotated(x3, 0.0, -0.0)
    angle = math.atan2(ye, xe)
    xe = math.hypot(xe, ye)
    rx = max(r, xe / 2)
    xc = xe / 2
    yc = (rx**2 - xc**2) ** 0.5
    xe, ye = _rotated(xe, 0, angle)
    xc, yc = _rotated(xc, yc, angle)
    context.save()
    context.translate(x1, y1)
    context.rotate(0.0)
    context.scale(1, 1.0)
    context.arc_negative(xc, yc, rx, math.atan2(0 - yc, 0 - xc), math.atan2(ye - yc, xe - xc))
    context.restore()


def _rotated(x: float, y: float, angle: float) -> tuple[float, float]:
    return x * math.cos(angle) - y * math.sin(angle), y * math.cos(angle) + x * math.sin(angle)


def _svg_text(context: Any, text: str, x: float, y: float, size: float, style: Style) -> None:
    """``text`` centred on ``x`` on the baseline ``y``, as cairosvg sets an SVG ``<text>``
    with ``text-anchor="middle"``: centred on its ink, one letter at a time, each where
    the advances of the ones before end."""
    context.select_font_face("sans-serif")
    context.set_font_size(float(size))
    context.set_source_rgb(*rgb(style.stroke))
    x_bearing, _, width, _ = context.text_extents(text)[:4]
    align, x = -(width / 2 + x_bearing), float(x)
    for letter in text:
        advance = context.text_extents(letter)[4]
        context.move_to(x, float(y))
        context.rel_move_to(align, 0)
        if not letter.isspace():
            context.show_text(letter)
        x += advance
