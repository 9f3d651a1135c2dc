"""libcairo, which draws every picture: where it is, and cairocffi (its binding) imported.

``ctypes.util.find_library`` runs ``ldconfig`` to find a library and, for a name it does
not know, ``gcc`` and ``ld`` as well. cairocffi asks it for three names at its import, two
of which are Windows names that never exist elsewhere, so its import ran a dozen processes:
27 ms of the 150 ms it takes, in every worker of a gallery and every command that draws.
Where libcairo loads under its usual name, that name is the answer, and nothing is run.
"""

from __future__ import annotations

import ctypes
import functools
import sys
from collections.abc import Iterator
from types import ModuleType

from ..errors import RenderError

__all__ = ["MISSING", "USUAL_NAMES", "cairocffi", "names"]

#: What to do where libcairo cannot be loaded: it is a system library, not a Python package.
MISSING = (
    "libcairo, the system library that draws lsyspipe's pictures, is not installed (or "
    "cannot be loaded): install it with 'apt-get install libcairo2' (Debian, Ubuntu), "
    "'dnf install cairo' (Fedora), 'brew install cairo' (macOS) or 'conda install cairo'"
)

#: libcairo's file names on Linux and macOS, which ``ctypes`` loads from the usual places.
USUAL_NAMES = ("libcairo.so.2", "libcairo.2.dylib")
#: The names cairocffi asks ``find_library`` for.
_ASKED = ("cairo-2", "cairo", "libcairo-2")


def names() -> Iterator[str]:
    """libcairo's usual file names, then what ``find_library`` finds (asked only where
    those fail)."""
    yield from USUAL_NAMES
    import ctypes.util  # imports subprocess: only where it will be used

    found = ctypes.util.find_library("cairo")
    if found:
        yield found


@functools.cache
def usual_name() -> str | None:
    """The usual name under which libcairo loads here, if one does."""
    for name in USUAL_NAMES:
        try:
            ctypes.CDLL(name)
        except OSError:
            continue
        return name
    return None


def cairocffi() -> ModuleType:
    """The cairocffi module, imported (once) with ``find_library`` answering its three
    questions with :func:`usual_name` where there is one; it loads the same library."""
    if "cairocffi" in sys.modules:
        return sys.modules["cairocffi"]
    import ctypes.util

    usual, asked = usual_name(), ctypes.util.find_library

    def find_library(name: str) -> str | None:
        return usual if usual and name in _ASKED else asked(name)

    ctypes.util.find_library = find_library
    try:
        import cairocffi
    except OSError:  # cairocffi's own: 'no library called "cairo-2" was found ...'
        raise RenderError(MISSING) from None
    finally:
        ctypes.util.find_library = asked
    cairocffi.find_library = asked  # what it asks later (other libraries) goes to ctypes
    module: ModuleType = cairocffi
    return module
