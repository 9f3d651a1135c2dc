"""Every limit a piece of work is held to, with its default: one frozen :class:`Limits`.

Every function that can be bounded takes ``limits: Limits`` as a keyword-only argument and
nothing else about limits; the CLI builds one from its flags (``--max-symbols``,
``--max-memory``). This module imports nothing, so that ``lsyspipe --help`` shows the
defaults without loading a stage.

>>> Limits().max_symbols
200000000
>>> Limits(max_memory=8 << 30).max_memory // 2**30
8
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["DEFAULT", "Limits"]


@dataclass(frozen=True)
class Limits:
    """What a piece of work may take; refusals name the field to raise.

    - ``max_symbols``: the longest word any stage makes;
    - ``max_memory``: what a drawing may take, in bytes (a laptop's share);
    - ``worker_seconds``, ``worker_memory``: what one spec of a gallery may take in its
      worker process (its time, and its address space);
    - ``max_frames``, ``max_pixels``: an animation's frames, and its pixels over all frames;
    - ``max_fps``, ``max_seconds``: the fastest an animation's frames change (browsers slow
      a GIF whose frames last under 20 ms) and the longest a drawing takes to draw;
    - ``max_plot_points``, ``max_two_opt_strokes``: the points of a plot's strokes, and
      the strokes ordered by the 2-opt pass (whose passes grow with their square);
    - ``max_sweep_symbols``: the symbols of all a sweep's variants' words together.
    """

    max_symbols: int = 200_000_000
    max_memory: int = 2 << 30
    worker_seconds: float = 300.0
    worker_memory: int = 4 << 30
    max_frames: int = 1_000
    max_pixels: int = 100_000_000
    max_fps: float = 50.0
    max_seconds: float = 120.0
    max_plot_points: int = 5_000_000
    max_two_opt_strokes: int = 20_000
    max_sweep_symbols: int = 2_000_000_000


#: The limits of every command and function unless told otherwise.
DEFAULT = Limits()
