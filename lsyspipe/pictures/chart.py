"""Small charts drawn with cairo: panels side by side, each with log (or linear) axes,
labelled ticks, series of points and lines, and a legend, as one PNG.

The gallery's plots are two panels of a few points each; drawing them with cairo, which
lsyspipe draws its pictures with already, takes a few milliseconds, where matplotlib took
over a hundred (its tick and text machinery), most of a cold gallery's time.

>>> panel = Panel("length", "step", "L", [Series([1, 0.1], [1, 2], label="drawn")])
>>> png(panel, width=320).startswith(b"\\x89PNG")
True
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from . import libcairo
from .render import rgb

__all__ = [
    "Panel",
    "Series",
    "linear_ticks",
    "log_ticks",
    "png",
]

#: Margins of a panel's plotting box, in pixels: left, right, top, bottom.
MARGINS = (64, 14, 28, 46)
#: How a dashed and a dotted line are drawn (cairo's on and off lengths).
DASHES = {"dashed": [5.0, 3.0], "dotted": [1.5, 2.0]}
#: Text sizes, in pixels: titles and axis labels, tick labels and legends (a plot is shown
#: at its own size, so these are what a reader sees).
FONT_SIZE = 14.0
SMALL_FONT_SIZE = 12.0


@dataclass(frozen=True)
class Series:
    """Points ``xs``, ``ys`` drawn as ``style``: ``points``, ``line``, ``points-line``,
    ``dashed`` or ``dotted``, in ``color`` (``#rrggbb``); labelled in the legend."""

    xs: Sequence[float]
    ys: Sequence[float]
    style: str = "points-line"
    color: str = "#1d3557"
    label: str = ""


@dataclass(frozen=True)
class Panel:
    """One chart: its title, axis labels, series, and whether each axis is logarithmic
    (and x runs right to left); with no series, ``note`` is written in its middle."""

    title: str
    xlabel: str = ""
    ylabel: str = ""
    series: Sequence[Series] = field(default_factory=list)
    log_x: bool = True
    log_y: bool = True
    invert_x: bool = False
    note: str = ""


def png(*panels: Panel, width: int = 960, height: int = 380) -> bytes:
    """The panels side by side in one PNG of ``width`` x ``height`` pixels."""
    cairo = libcairo.cairocffi()  # what lsyspipe draws its pictures with

    surface = cairo.ImageSurface(cairo.FORMAT_RGB24, width, height)
    context = cairo.Context(surface)
    context.set_source_rgb(1, 1, 1)
    context.paint()
    context.select_font_face("sans-serif")
    share = width / len(panels)
    for i, panel in enumerate(panels):
        _Drawn(context, panel, i * share, share, height).draw()
    out = io.BytesIO()
    surface.write_to_png(out)
    return out.getvalue()


def linear_ticks(low: float, high: float) -> list[float]:
    """Tick values between ``low`` and ``high`` on a linear axis: the multiples of 1, 2 or 5
    times a power of ten that give at most 8 of them.

    >>> linear_ticks(1.26, 1.78), linear_ticks(0, 7)
    ([1.3, 1.4, 1.5, 1.6, 1.7], [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0])
    """
    span = high - low
    if not span > 0 or not math.isfinite(span):
        return [low] if math.isfinite(low) else []
    exponent = math.floor(math.log10(span / 8))
    for k in (1, 2, 5, 10):
        step = k * 10.0**exponent
        first, last = math.ceil(low / step - 1e-9), math.floor(high / step + 1e-9)
        if last - first + 1 <= 8:
            return [float(f"{i * step:.12g}") for i in range(first, last + 1)]
    return [low, high]


def log_ticks(low: float, high: float) -> list[float]:
    """Tick values between ``low`` and ``high`` (> 0): 1, 2 and 5 times the powers of ten,
    every whole multiple where the range is under a decade.

    >>> log_ticks(0.004, 1.2)
    [0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0]
    """
    multiples = (1, 2, 5) if high > 10 * low else tuple(range(1, 10))
    found = []
    for exponent in range(math.floor(math.log10(low)), math.ceil(math.log10(high)) + 1):
        for k in multiples:
            value = float(f"{k}e{exponent}")
            if low * (1 - 1e-9) <= value <= high * (1 + 1e-9):
                found.append(value)
    return found


class _Drawn:
    """One panel being drawn into a cairo context, in its strip of the image."""

    def __init__(self, context: Any, panel: Panel, left: float, width: float, height: float):
        self.context, self.panel = context, panel
        m_left, m_right, m_top, m_bottom = MARGINS
        self.box = (left + m_left, m_top, width - m_left - m_right, height - m_top - m_bottom)

    def draw(self) -> None:
        """The title, the box, the ticks and labels, the series and the legend."""
        x, y, w, h = self.box
        self.text(self.panel.title, x + w / 2, y - 6, FONT_SIZE, align=0.5)
        drawn = [s for s in self.panel.series if len(s.xs)]
        if not drawn:
            self.frame()
            self.text(self.panel.note, x + w / 2, y + h / 2, 8.0, align=0.5)
            return
        self.xs = self.scale([v for s in drawn for v in s.xs], self.panel.log_x)
        self.ys = self.scale([v for s in drawn for v in s.ys], self.panel.log_y)
        self.frame()
        self.ticks()
        for series in drawn:
            self.series(series)
        self.legend([s for s in drawn if s.label])

    def scale(self, values: list[float], log: bool) -> tuple[float, float, bool]:
        """The range an axis shows (a little wider than the data), and whether it is log."""
        low, high = min(values), max(values)
        if log:
            low, high = math.log10(low), math.log10(high)
        pad = (high - low) * 0.05 or 0.5
        return low - pad, high + pad, log

    def at(self, value: float, axis: tuple[float, float, bool], length: float) -> float:
        """Where ``value`` falls along an axis of ``length`` pixels, from its start."""
        low, high, log = axis
        v = math.log10(value) if log else value
        return (v - low) / (high - low) * length

    def point(self, x: float, y: float) -> tuple[float, float]:
        """Pixel coordinates of a data point."""
        return self.x_at(x), self.y_at(y)

    def x_at(self, x: float) -> float:
        """The pixel column of ``x``."""
        bx, _, bw, _ = self.box
        across = self.at(x, self.xs, bw)
        return bx + (bw - across if self.panel.invert_x else across)

    def y_at(self, y: float) -> float:
        """The pixel row of ``y``."""
        _, by, _, bh = self.box
        return by + bh - self.at(y, self.ys, bh)

    def frame(self) -> None:
        """The plotting box."""
        context = self.context
        context.set_source_rgb(0, 0, 0)
        context.set_line_width(0.8)
        context.rectangle(*self.box)
        context.stroke()

    def ticks(self) -> None:
        """Tick marks and their labels on both axes, and the axis labels."""
        bx, by, bw, bh = self.box
        self.context.set_source_rgb(0, 0, 0)
        self.context.set_line_width(0.8)
        xs, ys = self.tick_values(self.xs), self.tick_values(self.ys)
        for value in xs:
            px = self.x_at(value)
            self.line(px, by + bh, px, by + bh + 3)
            if not self.xs[2] or _labelled(value, xs):  # a linear axis labels every tick
                self.text(_label(value), px, by + bh + 12, SMALL_FONT_SIZE, align=0.5)
        for value in ys:
            py = self.y_at(value)
            self.context.set_source_rgb(0, 0, 0)
            self.line(bx - 3, py, bx, py)
            if not self.ys[2] or _labelled(value, ys):
                self.text(_label(value), bx - 5, py + 2.5, SMALL_FONT_SIZE, align=1.0)
        self.text(self.panel.xlabel, bx + bw / 2, by + bh + 26, FONT_SIZE, align=0.5)
        context = self.context
        context.save()
        context.translate(bx - 34, by + bh / 2)
        context.rotate(-math.pi / 2)
        self.text(self.panel.ylabel, 0, 0, FONT_SIZE, align=0.5)
        context.restore()

    def tick_values(self, axis: tuple[float, float, bool]) -> list[float]:
        """The ticks of an axis: log ticks, or :func:`linear_ticks`."""
        low, high, log = axis
        if log:
            return log_ticks(10**low, 10**high)
        return linear_ticks(low, high)

    def series(self, series: Series) -> None:
        """One series: its line (solid, dashed or dotted) and its points."""
        context = self.context
        context.set_source_rgb(*rgb(series.color))
        points = [self.point(x, y) for x, y in zip(series.xs, series.ys, strict=True)]
        if series.style != "points":
            context.set_line_width(1.4)
            context.set_dash(DASHES.get(series.style, []))
            context.move_to(*points[0])
            for p in points[1:]:
                context.line_to(*p)
            context.stroke()
            context.set_dash([])
        if series.style in ("points", "points-line"):
            for px, py in points:
                context.arc(px, py, 2.2, 0, 2 * math.pi)
                context.fill()

    def legend(self, labelled: list[Series]) -> None:
        """A line per labelled series, on white, in the top corner with fewer points."""
        if not labelled:
            return
        context = self.context
        context.set_font_size(6.5)
        width = 28 + max(context.text_extents(s.label)[4] for s in labelled)
        height = 4 + 10 * len(labelled)
        bx, by, bw, _ = self.box
        points = [
            self.point(x, y) for s in self.panel.series for x, y in zip(s.xs, s.ys, strict=True)
        ]

        def crowd(left: float) -> int:
            return sum(left <= px <= left + width and py <= by + height for px, py in points)

        left = min((bx + 2, bx + bw - width - 2), key=crowd)
        context.set_source_rgba(1, 1, 1, 0.85)
        context.rectangle(left, by + 2, width, height)
        context.fill()
        for i, series in enumerate(labelled):
            y = by + 11 + 10 * i
            context.set_source_rgb(*rgb(series.color))
            if series.style == "points":
                context.arc(left + 11, y - 2.5, 2.2, 0, 2 * math.pi)
                context.fill()
            else:
                context.set_line_width(1.4)
                context.set_dash(DASHES.get(series.style, []))
                self.line(left + 4, y - 2.5, left + 18, y - 2.5)
                context.set_dash([])
            self.text(series.label, left + 22, y, 6.5)

    def line(self, x0: float, y0: float, x1: float, y1: float) -> None:
        """A straight stroke in the current colour and width."""
        self.context.move_to(x0, y0)
        self.context.line_to(x1, y1)
        self.context.stroke()

    def text(self, text: str, x: float, y: float, size: float, align: float = 0.0) -> None:
        """``text`` with its baseline at ``y``; ``align`` 0 puts its start at ``x``, 0.5
        its middle, 1 its end."""
        if not text:
            return
        context = self.context
        context.set_source_rgb(0, 0, 0)
        context.set_font_size(size)
        advance = context.text_extents(text)[4]
        context.move_to(x - align * advance, y)
        context.show_text(text)


def _labelled(value: float, ticks: list[float]) -> bool:
    """Whether a tick has a label: all of a few, else those at 1, 2 and 5 times a power of
    ten (labels at every multiple would run into each other)."""
    return len(ticks) <= 6 or f"{value:e}"[0] in "125"


def _label(value: float) -> str:
    """A tick's label: ``0.005``, ``2``, ``1e+04``."""
    return f"{value:g}"
