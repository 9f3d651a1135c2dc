"""What a regression check's workers import besides :mod:`lsyspipe.gallery.preload`, once,
in the server they are forked from: jinja2 and the page's templates, compiled, since each
worker renders what the page shows of its specs to compare it (compiling them is about a
tenth of a second a worker). A build's workers never render the page, and skip this."""

from .page import compiled_templates

compiled_templates()
