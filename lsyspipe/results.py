"""What the Python API's drawing functions give: a :class:`Drawing` (and a
:class:`Rendered` one, with the files written) and a :class:`Strip`, each of which a Jupyter
notebook displays as its picture."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from .spec.model import Spec

if TYPE_CHECKING:  # numpy is imported where a drawing is made, never by `lsyspipe validate`
    from .drawing.geometry import Geometry

__all__ = ["MAX_SVG_SEGMENTS", "Drawing", "Rendered", "Strip"]

#: Past this many segments a notebook is shown a PNG, not an SVG (which grows heavy).
MAX_SVG_SEGMENTS = 50_000


@dataclass(frozen=True)
class Drawing:
    """A spec drawn at iteration ``n``, as a notebook (Jupyter) displays it: an SVG, or a
    PNG instead for a drawing of more than :data:`MAX_SVG_SEGMENTS` segments."""

    spec: Spec
    n: int
    geometry: Geometry

    def _repr_svg_(self) -> str | None:
        from .pictures.render import svg_document

        if self.geometry.segment_count > MAX_SVG_SEGMENTS:
            return None  # the notebook asks for the PNG instead
        title = f"{self.spec.display_title}, n = {self.n}"
        note = self.spec.empty_note
        return svg_document(self.geometry, self.spec.style, title=title, empty_note=note)

    def _repr_png_(self) -> bytes | None:
        from .pictures.render import png_drawing

        if self.geometry.segment_count <= MAX_SVG_SEGMENTS:
            return None  # shown as the SVG: one picture, not two
        note = self.spec.empty_note
        return png_drawing(self.geometry, self.spec.style, note)


@dataclass(frozen=True)
class Strip:
    """The construction step by step: iterations 0..n side by side, each captioned, as the
    gallery's strip draws them; a notebook displays it."""

    svg: str

    def _repr_svg_(self) -> str:
        return self.svg


@dataclass(frozen=True)
class Rendered(Drawing):
    """What :func:`render` drew and wrote; it displays in a notebook as its drawing does."""

    paths: tuple[Path, ...] = ()

    @property
    def note(self) -> str:
        """A word for the user where the picture alone would puzzle, else empty."""
        if self.geometry.is_empty:
            return f"{self.spec.name} draws nothing at n={self.n}: its word has no drawing symbols"
        return ""
