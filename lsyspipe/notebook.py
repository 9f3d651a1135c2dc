"""Jupyter's display of lsyspipe's objects: a spec shows as its drawing at its iterations,
a geometry as itself in the default style. ``import lsyspipe`` in a notebook teaches the
kernel this (:func:`displays`); the data model knows nothing of drawing."""

from __future__ import annotations

from . import pipeline
from .drawing.geometry import Geometry
from .results import Drawing
from .spec.model import Spec, Style

__all__ = ["displays"]


def displays(shell: object) -> None:
    """Teach an IPython shell (a Jupyter kernel) to display a :class:`~lsyspipe.spec.model.Spec`
    as its drawing at its iterations and a :class:`~lsyspipe.drawing.geometry.Geometry` in the
    default style, as SVG (PNG past :data:`lsyspipe.results.MAX_SVG_SEGMENTS` segments).
    ``import lsyspipe`` in a notebook does this; the data model knows nothing of drawing."""

    last: list[tuple[object, Drawing]] = []  # the object shown last: drawn once, not per format

    def drawn(shown: Spec | Geometry) -> Drawing:
        if not last or last[0][0] is not shown:
            if isinstance(shown, Spec):
                last[:] = [(shown, pipeline.show(shown))]
            else:
                last[:] = [
                    (shown, Drawing(Spec(name="geometry", axiom="", style=Style()), 0, shown))
                ]
        return last[0][1]

    formatters = shell.display_formatter.formatters  # type: ignore[attr-defined]
    for kind in (Spec, Geometry):
        formatters["image/svg+xml"].for_type(kind, lambda x: drawn(x)._repr_svg_())
        formatters["image/png"].for_type(kind, lambda x: drawn(x)._repr_png_())
