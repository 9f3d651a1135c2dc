"""What every entry of a gallery imports, imported by the server its workers are forked
from (:func:`lsyspipe.gallery.workers.run_isolated`'s ``preload``), so that each worker
starts with them rather than importing them again: numpy, cairocffi (which parses cairo's
C declarations as it is imported) and cairosvg, and the stages an entry runs. Importing
it draws nothing and opens no font: only the modules are loaded.

Where libcairo is missing nothing more is loaded here; each entry then says so itself.
"""

import contextlib

from ..errors import RenderError
from ..pictures import libcairo

with contextlib.suppress(RenderError):
    libcairo.cairocffi()
    import cairosvg  # noqa: F401  # what a strip and a note are drawn with

from ..drawing import drawer  # noqa: F401
from ..measurement import measure, predict, verify  # noqa: F401
from ..pictures import animate, chart, render  # noqa: F401
from . import entry  # noqa: F401
