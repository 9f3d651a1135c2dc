"""The files a gallery holds, by name: one home for them (the build, the check, the
folder's transaction and the digest cache all ask here)."""

from __future__ import annotations

__all__ = [
    "COMPARED",
    "DIFF_FOLDER",
    "FAMILIES",
    "MANIFEST",
    "MAX_KEPT_FILE",
    "SCRATCH",
    "SPEC_FILES",
    "UNCOMPARED",
]

MANIFEST = "gallery.json"


#: A previous gallery's manifest or metrics are read only up to this size.
MAX_KEPT_FILE = 64 << 20


#: The folder of a gallery where ``gallery --check`` puts its pictures of what changed.
DIFF_FOLDER = "_diff"


#: The files the gallery writes into a spec's folder NAME.
SPEC_FILES = (
    "{name}.svg",
    "{name}.png",
    "{name}-strip.png",
    "{name}-plot.png",
    "{name}-growth.gif",
    "metrics.json",
)


#: Of those, the pictures made from what ``gallery --check`` compares, which it never makes.
UNCOMPARED = ("{name}-plot.png", "{name}-growth.gif")


#: Of those, the pictures ``gallery --check`` compares (with the geometry's fingerprint):
#: all that a check's build makes.
COMPARED = ("{name}.png", "{name}-strip.png")


#: The gallery's folder of the bundled sweeps' pages (``sweeps/NAME/index.html``), every
#: file in it written by the build.
FAMILIES = "sweeps"


#: Scratch folders beside the gallery start with this (and .gitignore names it).
SCRATCH = ".lsyspipe-"
