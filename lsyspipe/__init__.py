"""lsyspipe: a declarative, YAML-driven pipeline for L-system fractals.

The stages are modules (``spec``, ``rewrite``, ``growth``, ``turtle``, ``geometry``,
``render``); :mod:`lsyspipe.pipeline` strings them together and is what the CLI calls.
"""

from typing import Any

__version__ = "0.1.0"


def __getattr__(name: str) -> Any:
    """``lsyspipe.show``, imported when first asked for (so that ``lsyspipe --help`` imports
    nothing heavy)."""
    if name == "show":
        from .pipeline import show

        return show
    raise AttributeError(f"module 'lsyspipe' has no attribute {name!r}")
