"""What a sweep's variant needs made before its first one, made where a cluster's workers
are forked from (:data:`lsyspipe.sweep.cluster.READY`), so that each worker starts ready:
the stages a variant runs, the spec schema's validator (built once a process, on first
use), and numpy's masked arrays (which its ``median`` imports on first use). Importing it
draws nothing and opens no font."""

import numpy.ma  # noqa: F401

from ..gallery import preload  # noqa: F401  # numpy, cairocffi, cairosvg, the stages
from ..spec import validation
from . import run  # noqa: F401

validation.spec_validator()
