"""lsyspipe: a declarative, YAML-driven pipeline for L-system fractals.

Its Python API is :mod:`lsyspipe.pipeline` (the CLI is a thin face of it), whose functions
are here too, with the types they take and give. Every function that takes a spec takes a
:class:`Spec`, the path of a spec file, YAML text, or a mapping of its fields::

    import lsyspipe
    spec = lsyspipe.load("specs/koch-curve.yaml")
    lsyspipe.draw("name: k\naxiom: F\nrules: {F: F+F--F+F}\nangle: 60", 3)
    lsyspipe.pipeline.render(spec, n=4)         # renders/koch-curve/koch-curve-n4.svg, .png

They are imported when first asked for, so that ``lsyspipe --help`` imports nothing heavy.
"""

import sys
from typing import Any

__version__ = "0.1.0"

#: The public API: each name, and the module it comes from.
_PUBLIC = {
    **{
        name: "lsyspipe.pipeline"
        for name in (
            "animation",
            "build_gallery",
            "check_gallery",
            "counts",
            "draw",
            "expand",
            "import_fractint",
            "load",
            "loads",
            "measure_spec",
            "show",
            "strip",
            "validate",
            "verify_paths",
            "SpecLike",
        )
    },
    "Spec": "lsyspipe.spec.model",
    "Style": "lsyspipe.spec.model",
    "Geometry": "lsyspipe.drawing.geometry",
    "LsysError": "lsyspipe.errors",
    "Limits": "lsyspipe.limits",
    "Advice": "lsyspipe.errors",
}

__all__ = ["__version__", *sorted(_PUBLIC)]


def _in_a_notebook() -> None:
    """In a Jupyter kernel, specs and geometries display as their drawings (see
    :func:`lsyspipe.notebook.displays`); elsewhere nothing is imported."""
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    if shell is not None and hasattr(shell, "display_formatter"):
        from .notebook import displays

        displays(shell)


_in_a_notebook()


def __getattr__(name: str) -> Any:
    """A name of the public API, imported when first asked for."""
    if name in _PUBLIC:
        import importlib

        return getattr(importlib.import_module(_PUBLIC[name]), name)
    raise AttributeError(f"module 'lsyspipe' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
