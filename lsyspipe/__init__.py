"""lsyspipe: a declarative, YAML-driven pipeline for L-system fractals.

The stages are modules (``spec``, ``rewrite``, ``growth``, ``turtle``, ``geometry``,
``render``); :mod:`lsyspipe.pipeline` strings them together and is what the CLI calls.
"""

import sys
from typing import Any

__version__ = "0.1.0"


def _in_a_notebook() -> None:
    """In a Jupyter kernel, specs and geometries display as their drawings (see
    :func:`lsyspipe.pipeline.displays`); elsewhere nothing is imported."""
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    if shell is not None and hasattr(shell, "display_formatter"):
        from .pipeline import displays

        displays(shell)


_in_a_notebook()


def __getattr__(name: str) -> Any:
    """``lsyspipe.show``, imported when first asked for (so that ``lsyspipe --help`` imports
    nothing heavy)."""
    if name == "show":
        from .pipeline import show

        return show
    raise AttributeError(f"module 'lsyspipe' has no attribute {name!r}")
