"""What every entry of a gallery imports, imported by the server its workers are forked
from (:func:`lsyspipe.gallery.workers.run_isolated`'s ``preload``), so that each worker
starts with them rather than importing them again: numpy, cairocffi (which parses cairo's
C declarations as it is imported) with the C types the pictures use, cairosvg, and the
stages an entry runs. Importing it draws nothing and opens no font: only the modules are
loaded and the types parsed.

Where libcairo is missing nothing more is loaded here; each entry then says so itself.
"""

import contextlib

from ..drawing import drawer  # noqa: F401
from ..errors import RenderError
from ..measurement import measure, predict, verify  # noqa: F401
from ..pictures import animate, chart, libcairo, render  # noqa: F401
from . import entry  # noqa: F401

#: The C types an entry's pictures use (a path of ours, cairocffi's for writing a PNG and
#: measuring text): cffi parses each with pycparser when it is first used, about 60 ms a
#: worker, so they are parsed here, once. Parsing one makes no cairo object.
CAIRO_TYPES = (
    "cairo_path_t *",
    "cairo_path_data_t *",
    "cairo_write_func_t",
    "char[]",
    "cairo_text_extents_t *",
)

with contextlib.suppress(RenderError):
    for declaration in CAIRO_TYPES:
        libcairo.cairocffi().ffi.typeof(declaration)
    import cairosvg  # noqa: F401  # what a strip and a note are drawn with
