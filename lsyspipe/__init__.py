"""lsyspipe: a declarative, YAML-driven pipeline for L-system fractals.

The stages are modules (``spec``, ``rewrite``, ``growth``, ``turtle``, ``geometry``,
``render``); :mod:`lsyspipe.pipeline` strings them together and is what the CLI calls.
"""

__version__ = "0.1.0"
