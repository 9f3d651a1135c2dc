"""The gallery: every spec rendered, measured and verified, with an ``index.html``.

Per spec, in ``DIR/NAME/``: the drawing at its default depth (``NAME.svg``, ``NAME.png``), the
construction step by step (``NAME-strip.png``), a log-log plot of length growth and of the
divider measurement (``NAME-plot.png``), an animation of its growth and ``metrics.json`` with
everything the page shows of it. ``DIR/gallery.json`` lists what the gallery holds;
:mod:`lsyspipe.gallery.regress` compares two.

Its jobs, a module each, in the order they are used:

- :mod:`~lsyspipe.gallery.layout`: the files a gallery holds, by name;
- :mod:`~lsyspipe.gallery.entry`: one spec's entry (files and metrics), made in a worker;
- :mod:`~lsyspipe.gallery.page`: the page, and what it shows of one spec;
- :mod:`~lsyspipe.gallery.cache`: what each entry was made from, and which can be kept;
- :mod:`~lsyspipe.gallery.folder`: the folder as a transaction (lock, scratch, swap);
- :mod:`~lsyspipe.gallery.make`: a build, from the specs to the folder swapped in.

The gallery is built in a temporary folder beside ``DIR`` and put in place only when done,
so an interrupted or failed run leaves the previous gallery as it was. Each spec is one task
of :mod:`lsyspipe.gallery.workers`: one that fails (an error, a crash, its time or memory spent) is
reported and the others still render.
"""

from .cache import input_digests, previous_digests
from .entry import Entry, strip_depths
from .layout import COMPARED, DIFF_FOLDER, MANIFEST, SPEC_FILES, UNCOMPARED
from .make import GalleryResult, Progress, build, spec_files
from .page import Family, index_html, page_differences, spec_html

__all__ = [
    "COMPARED",
    "DIFF_FOLDER",
    "MANIFEST",
    "SPEC_FILES",
    "UNCOMPARED",
    "Entry",
    "Family",
    "GalleryResult",
    "Progress",
    "build",
    "index_html",
    "input_digests",
    "page_differences",
    "previous_digests",
    "spec_files",
    "spec_html",
    "strip_depths",
]
