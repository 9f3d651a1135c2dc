"""What a gallery entry is made from, as digests: the spec file's bytes, lsyspipe's own code
and schema, and the versions of the toolchain that draws the pixels.

A spec whose digest is the one its entry was made with gives the same files again, so the
gallery keeps them instead of making them anew (the way DVC skips a stage whose inputs are
unchanged), and ``gallery --check`` does not render it. Any change to lsyspipe itself or to
the toolchain changes every digest.

>>> len(spec_digest(b"name: x", "code", {"numpy": "2.0"}))
64
"""

from __future__ import annotations

import functools
import hashlib
import json
import platform
from collections.abc import Mapping
from importlib import metadata, resources

from ..pictures import libcairo

__all__ = ["DISTRIBUTIONS", "code_digest", "plotter_version", "spec_digest", "toolchain"]

#: The Python distributions whose versions can change what a gallery entry holds.
DISTRIBUTIONS = (
    "numpy",
    "pillow",
    "cairocffi",
    "cairosvg",
    "jinja2",
    "pyyaml",
    "jsonschema",
)
# Not vpype: it makes only the cards' plotting figures, and an entry records the version
# that made them (see :func:`plotter_version` and ``cache.reuse``), so that a build without
# vpype keeps them rather than making the entry again without them.


@functools.cache
def code_digest() -> str:
    """A digest of lsyspipe's own files: its modules, the page's template and the schema."""
    digest = hashlib.sha256()
    package = resources.files("lsyspipe")
    modules = [p.name for p in package.iterdir() if p.name.endswith(".py")]
    for folder in package.iterdir():  # the subpackages' modules (gallery/...)
        if folder.is_dir() and folder.joinpath("__init__.py").is_file():
            modules += [
                f"{folder.name}/{p.name}" for p in folder.iterdir() if p.name.endswith(".py")
            ]
    names = sorted(
        modules
        + ["lsystem.schema.json"]
        + [f"templates/{p.name}" for p in package.joinpath("templates").iterdir()]
    )
    for name in names:
        data = package.joinpath(name).read_bytes()
        digest.update(f"{name} {len(data)}\n".encode())
        digest.update(data)
    return digest.hexdigest()


@functools.cache
def toolchain() -> dict[str, str]:
    """The versions that can change pixels or numbers: Python, the distributions of
    :data:`DISTRIBUTIONS`, and libcairo (which draws the pictures, the plots and their
    text)."""
    versions = {"python": platform.python_version()}
    for name in DISTRIBUTIONS:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "absent"
    versions["libcairo"] = _cairo_version()
    return versions


@functools.cache
def plotter_version() -> str | None:
    """The version of vpype, which makes the cards' plotting figures; None where it is not
    installed."""
    try:
        return metadata.version("vpype")
    except metadata.PackageNotFoundError:
        return None


def _cairo_version() -> str:
    """libcairo's version, asked of the library itself: with ctypes, where it loads under
    its usual names (importing cairocffi for it would take a third of a second)."""
    import ctypes

    for name in libcairo.names():
        try:
            library = ctypes.CDLL(name)
        except OSError:
            continue
        library.cairo_version_string.restype = ctypes.c_char_p
        return str(library.cairo_version_string().decode("ascii"))
    # where ctypes does not find it, cairocffi's own search
    return str(libcairo.cairocffi().cairo_version_string())


def spec_digest(spec: bytes, code: str, tools: Mapping[str, str]) -> str:
    """The digest of one entry's inputs: the spec file's bytes, lsyspipe's ``code`` digest
    and the ``tools``' versions."""
    digest = hashlib.sha256()
    digest.update(json.dumps({"code": code, "toolchain": dict(tools)}, sort_keys=True).encode())
    digest.update(b"\0")
    digest.update(spec)
    return digest.hexdigest()
