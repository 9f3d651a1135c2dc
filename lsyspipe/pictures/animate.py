"""Animations of the construction: the iterations one after another, or one iteration drawn
in the turtle's order.

Two modes. ``iterations`` shows iterations 0..n, one frame each, every frame the same size
and captioned (``n = 3 · 64 segments · L = 1.78``); where the step shrinks by the spec's
``scale`` every frame is fitted to the same bounds, so the figure stays in place and is
refined, as in the gallery's strip; otherwise each iteration fills the frame. ``drawing``
draws iteration n progressively, the segments in the order the turtle draws them (branches
as it reaches them), spread evenly over the frames; a leaf or polygon appears with the
segment that reaches its point.

Three formats: GIF and APNG through Pillow, on one shared palette, each frame storing only the
region that changed (Pillow crops to it), and an animated SVG (SMIL, no script) that browsers
play and that stays sharp at any size. The same spec gives the same bytes on every run.

The cost is known before any work: the frames and their pixels are refused over the limits'
``max_frames`` and ``max_pixels`` (:class:`lsyspipe.limits.Limits`); drawing the iteration
has its own budget.
"""

from __future__ import annotations

import base64
import functools
import io
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..drawing import drawer
from ..drawing.geometry import Bounds, Geometry
from ..errors import Advice, LsysError
from ..limits import DEFAULT, Limits
from ..spec.model import Spec, Style
from . import render

__all__ = [
    "DEFAULT_FPS",
    "DEFAULT_SECONDS",
    "DEFAULT_SIZE",
    "FORMATS",
    "HOLD_SECONDS",
    "MODES",
    "SUFFIXES",
    "Animation",
    "Frames",
    "Request",
    "animate",
    "frames",
    "growth_gif",
]

MODES = ("iterations", "drawing")
FORMATS = ("gif", "apng", "svg")
#: The file name's ending for each format (an APNG is a PNG that moves).
SUFFIXES = {"gif": ".gif", "apng": ".png", "svg": ".svg"}
#: Pixels on the longer side of a frame, unless asked otherwise.
DEFAULT_SIZE = 400
#: Frames a second: one iteration a second; a drawing at a film's pace.
DEFAULT_FPS = {"iterations": 1.0, "drawing": 15.0}
#: The longest a drawing takes to draw, unless asked otherwise.
DEFAULT_SECONDS = 6.0
#: How long the last frame stays before the animation begins again.
HOLD_SECONDS = 2.0


@dataclass(frozen=True)
class Animation:
    """What :func:`animate` made: the file's bytes, and its frames and seconds."""

    data: bytes
    frames: int
    seconds: float
    suffix: str

    def _repr_html_(self) -> str:
        """What a notebook shows: the animation, playing."""
        if self.suffix == ".svg":
            return self.data.decode("utf-8").split("?>", 1)[-1]  # inline, without its prolog
        kind = "gif" if self.suffix == ".gif" else "png"
        encoded = base64.b64encode(self.data).decode("ascii")
        return f'<img src="data:image/{kind};base64,{encoded}" alt="an animation">'


@dataclass(frozen=True)
class Request:
    """An animation as asked for: its ``mode`` (``iterations`` or ``drawing``), its
    format, its rate and length (the defaults of its mode where None; a length only for the
    drawing mode) and the pixels of a frame's longest side."""

    mode: str = "iterations"
    fmt: str = "gif"
    fps: float | None = None
    seconds: float | None = None
    size: int = DEFAULT_SIZE


@dataclass(frozen=True)
class Frames:
    """An animation's frames, known before any drawing: its format, how many frames, how
    long each lasts."""

    fmt: str
    count: int
    seconds: float


def frames(spec: Spec, n: int, request: Request, *, limits: Limits = DEFAULT) -> Frames:
    """The frames of the animation asked for, or the reason it is refused: an unknown mode
    or format, a rate or a length out of range, more frames or pixels than the limits."""
    mode, fmt, size = request.mode, request.fmt, request.size
    if mode not in MODES:
        raise LsysError(f"unknown mode {mode!r} (modes: {', '.join(MODES)})")
    if fmt not in FORMATS:
        raise LsysError(f"unknown format {fmt!r} (formats: {', '.join(FORMATS)})")
    rate = DEFAULT_FPS[mode] if request.fps is None else request.fps
    if not (math.isfinite(rate) and 0 < rate <= limits.max_fps):
        raise LsysError(
            f"{rate:g} frames a second: an animation shows more than 0, at most {limits.max_fps:g}",
            Advice(set="fps"),
        )
    if request.seconds is not None and mode != "drawing":
        raise LsysError(
            "a length in seconds is how long the drawing mode takes to draw; the iterations "
            "mode shows one iteration a frame",
            Advice(set="fps"),
        )
    length = DEFAULT_SECONDS if request.seconds is None else request.seconds
    if not (math.isfinite(length) and 0 < length <= limits.max_seconds):
        raise LsysError(
            f"{length:g} seconds: an animation takes more than 0, at most {limits.max_seconds:g}",
            Advice(set="seconds"),
        )
    count = n + 1 if mode == "iterations" else max(1, round(rate * length))
    if count > limits.max_frames:
        what = (
            f"n = {n} is {count:,} iterations"
            if mode == "iterations"
            else (f"{rate:g} frames a second for {length:g} s is {count:,} frames")
        )
        advice = Advice("n") if mode == "iterations" else None  # the rate and length said
        raise LsysError(f"{what}, over the budget of {limits.max_frames:,} frames", advice)
    pixels = count * size * (size + render.caption_height(size))  # a frame at the most
    if pixels > limits.max_pixels:
        others = "" if mode == "iterations" else "a lower frame rate or a shorter length"
        raise LsysError(
            f"{count:,} frames of {size} pixels is {pixels:,} pixels, over the budget of "
            f"{limits.max_pixels:,}",
            Advice("size", other=others),
        )
    return Frames(fmt, count, 1 / rate if mode == "iterations" else length / count)


def animate(planned: drawer.Plan, request: Request = Request()) -> Animation:
    """The plan's spec growing to its depth (``iterations``) or that iteration being drawn
    (``drawing``), as a GIF, an APNG or an animated SVG; refused before any drawing where
    :func:`frames` refuses it."""
    spec = planned.spec
    chosen = frames(spec, planned.depth, request, limits=planned.limits)
    style = spec.style.at(request.size)
    if request.mode == "iterations":
        drawings = [g for _, g in drawer.drawings(planned)]
        return _growth(spec, drawings, style, chosen)
    return _drawn(drawer.drawing(planned)[1], style, chosen)


def growth_gif(spec: Spec, drawings: Sequence[Geometry], size: int) -> bytes:
    """The ``iterations`` GIF of drawings already made (iterations 0, 1, ...): the gallery's."""
    chosen = frames(spec, len(drawings) - 1, Request(size=size))
    return _growth(spec, drawings, spec.style.at(size), chosen).data


def _growth(spec: Spec, drawings: Sequence[Geometry], style: Style, chosen: Frames) -> Animation:
    labels = [_label(n, g) for n, g in enumerate(drawings)]
    bounds = _union(drawings) if spec.scale.value != 1 else None
    times = [i * chosen.seconds for i in range(len(drawings))]
    period = len(drawings) * chosen.seconds + HOLD_SECONDS
    if chosen.fmt == "svg":
        svg = render.svg_growth(drawings, style, labels, times, period, bounds)
        return Animation(svg.encode("utf-8"), len(drawings), period, ".svg")
    frames, painted, before = [], None, None
    for geometry, label in zip(drawings, labels, strict=True):
        if geometry is not before:  # a word that stopped growing is one drawing, painted once
            painted, before = render.painted_panel(geometry, style, bounds), geometry
        frames.append(render.panel_pixels(geometry, style, label, bounds, painted))
    return _raster(frames, chosen)


def _label(n: int, geometry: Geometry) -> str:
    count = geometry.segment_count
    plural = "" if count == 1 else "s"
    return f"n = {n} · {count:,} segment{plural} · L = {geometry.length():.4g}"


def _union(drawings: Sequence[Geometry]) -> Bounds | None:
    """The bounds of every drawing together (None if none draws anything)."""
    boxes = [b for b in (g.bounds() for g in drawings) if b is not None]
    return functools.reduce(Bounds.union, boxes) if boxes else None


def _drawn(whole: Geometry, style: Style, chosen: Frames) -> Animation:
    parts = _parts(whole, chosen.count)
    times = [i * chosen.seconds for i in range(len(parts))]
    period = len(parts) * chosen.seconds + HOLD_SECONDS
    if chosen.fmt == "svg":
        svg = render.svg_drawn(whole, parts, style, times, period)
        return Animation(svg.encode("utf-8"), len(parts), period, ".svg")
    return _raster(list(render.painted(whole, parts, style)), chosen)


def _parts(whole: Geometry, frames: int) -> list[Geometry]:
    """``whole`` cut into at most ``frames`` pieces of about as many segments each, in the
    turtle's order; a leaf or a polygon goes with the segment that reaches its point (or
    with the last piece where no segment does)."""
    count = whole.segment_count
    pieces = max(1, min(frames, count))
    cuts = [count * i // pieces for i in range(pieces + 1)]
    leaf_at = _arrival(whole, whole.leaves)
    polygon_at = _arrival(whole, np.array([p.points[-1] for p in whole.polygons]).reshape(-1, 2))
    parts = []
    for low, high in itertools.pairwise(cuts):
        if count:
            leaves = whole.leaves[(leaf_at >= low) & (leaf_at < high)]
            chosen = [
                p for p, at in zip(whole.polygons, polygon_at, strict=True) if low <= at < high
            ]
        else:  # nothing but leaves or polygons: all at once
            leaves, chosen = whole.leaves, list(whole.polygons)
        parts.append(
            Geometry(
                whole.vertices,
                whole.draws[low:high],
                leaves,
                widths=None if whole.widths is None else whole.widths[low:high],
                colors=None if whole.colors is None else whole.colors[low:high],
                polygons=tuple(chosen),
            )
        )
    return parts


def _arrival(whole: Geometry, points: np.ndarray) -> np.ndarray:
    """For each point, the index of the first segment whose end is that point (the last
    segment where none is): when the turtle's drawing reaches it."""
    count = whole.segment_count
    if not len(points):
        return np.zeros(0, dtype=np.int64)
    if not count:
        return np.zeros(len(points), dtype=np.int64)
    ends = whole.ends
    keys = np.concatenate([ends, points])
    _, inverse = np.unique(keys, axis=0, return_inverse=True)
    inverse = inverse.ravel()
    first = np.full(inverse.max() + 1, count, dtype=np.int64)
    np.minimum.at(first, inverse[:count], np.arange(count))
    at = first[inverse[count:]]
    return np.where(at < count, at, count - 1)  # an unreached point: with the last piece


def _raster(frames: list[np.ndarray], chosen: Frames) -> Animation:
    """GIF or APNG bytes of frames (colours ``0xRRGGBB``), on one palette
    (:class:`_Palette`), the last frame held :data:`HOLD_SECONDS` longer."""
    from PIL import Image

    palette = _Palette(np.concatenate([frames[0], frames[-1]], axis=0))
    images = []
    for frame in frames:
        image = Image.fromarray(palette.indices(frame), "P")
        image.putpalette(palette.colours.ravel().tolist())
        images.append(image)
    # A GIF counts hundredths of a second: each frame ends at its time rounded to one, so
    # the whole lasts what was asked (no frame shorter than the 20 ms browsers keep to).
    durations = [chosen.seconds] * len(frames)
    durations[-1] += HOLD_SECONDS
    ends = [round(t * 100) * 10 for t in itertools.accumulate(durations)]
    milliseconds = [max(20, b - a) for a, b in itertools.pairwise([0, *ends])]
    out = io.BytesIO()
    options: dict[str, Any] = {"save_all": True, "append_images": images[1:], "loop": 0}
    if chosen.fmt == "gif":
        images[0].save(out, format="GIF", duration=milliseconds, optimize=False, **options)
    else:
        images[0].save(out, format="PNG", duration=milliseconds, default_image=False, **options)
    seconds = sum(milliseconds) / 1000
    return Animation(out.getvalue(), len(frames), seconds, SUFFIXES[chosen.fmt])


class _Palette:
    """The 256 colours most used in a sample of the frames (ties by value), each exact, so
    the background and the strokes stay their colours; any other colour (the shades of
    edges) takes the nearest. Pillow's own mapping to a palette rounds each colour to five
    bits first, which turns a white background off-white."""

    def __init__(self, sample: np.ndarray) -> None:
        colours, counts = np.unique(sample, return_counts=True)
        chosen = colours[np.lexsort((colours, -counts))[:256]]
        chosen = np.concatenate([chosen, np.repeat(chosen[-1:], 256 - len(chosen))])
        self.colours = np.stack([chosen >> 16, (chosen >> 8) & 255, chosen & 255], axis=1)
        self.colours = self.colours.astype(np.uint8)
        # The nearest colour c to a colour q minimises |c|^2 - 2 c.q (|q - c|^2 less |q|^2):
        # whole numbers under 2^53, so exact in floats, ties and all.
        self._palette = self.colours.astype(np.float64)
        self._squares = (self._palette**2).sum(axis=1)
        # Each colour's index plus one, once known; zeros cost nothing until touched.
        self._found = np.zeros(1 << 24, dtype=np.int16)

    def indices(self, frame: np.ndarray) -> np.ndarray:
        """The frame (colours ``0xRRGGBB``) as palette indices, ``(height, width)`` bytes."""
        known = self._found[frame]
        if not known.all():
            new = np.unique(frame[known == 0])
            channels = np.stack([new >> 16, (new >> 8) & 255, new & 255], axis=1)
            for low in range(0, len(new), 4096):  # in blocks of a few megabytes
                block = channels[low : low + 4096].astype(np.float64)
                distances = self._squares - 2 * (block @ self._palette.T)
                self._found[new[low : low + 4096]] = distances.argmin(axis=1) + 1
            known = self._found[frame]
        indices: np.ndarray = (known - 1).astype(np.uint8)
        return indices
