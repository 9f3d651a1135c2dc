"""The gallery's folder as a transaction: a build is locked, made in a scratch folder beside
the gallery, and swapped in whole when done (the previous gallery back where anything
stops it), the files it did not write kept, the scratch of a killed build removed."""

from __future__ import annotations

import contextlib
import fcntl
import os
import shutil
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path

from ..errors import LsysError, OutputError
from ..files import os_reason
from .layout import DIFF_FOLDER, FAMILIES, MANIFEST, SCRATCH, SPEC_FILES

__all__ = [
    "carry_foreign_files",
    "check_replaceable",
    "check_unique_names",
    "locked",
    "remove_leftovers",
    "scratch",
    "swap_into_place",
]


def check_replaceable(out: Path) -> None:
    """Refuse, before any work, a folder that is not a gallery or cannot be replaced."""
    if out.exists() and not out.is_dir():
        raise LsysError(f"{out} is a file, not a gallery folder")
    for folder in (out, out.parent):  # renaming a folder writes to both
        if folder.exists() and not os.access(folder, os.W_OK):
            raise OutputError(folder, "not writable, so the gallery cannot be put in place")
    if out.is_dir() and any(out.iterdir()) and not (out / MANIFEST).exists():
        raise LsysError(
            f"{out} is not empty and holds no {MANIFEST}: it is not a gallery, so it is left "
            "alone; name another folder with -o"
        )


def check_unique_names(files: Sequence[Path]) -> None:
    """Two files of one stem would be rendered into one folder: refuse before any work."""
    seen: dict[str, Path] = {}
    for file in files:
        if file.stem in seen:
            raise LsysError(
                f"{seen[file.stem]} and {file} are both named {file.stem!r}: a gallery holds "
                "one spec of a name; rename or leave out one of them"
            )
        seen[file.stem] = file


def scratch(out: Path, kind: str) -> Path:
    """A new scratch folder of ``kind`` beside the gallery ``out``."""
    try:
        return Path(tempfile.mkdtemp(prefix=f"{SCRATCH}{kind}-{out.name}-", dir=out.parent))
    except OSError as error:
        raise OutputError(out.parent, os_reason(error)) from None


def remove_leftovers(out: Path) -> None:
    """Scratch folders of earlier builds into ``out`` that were killed before they could
    clean up (the lock says no build is running)."""
    for kind in ("staging", "old"):
        for folder in out.parent.glob(f"{SCRATCH}{kind}-{out.name}-*"):
            shutil.rmtree(folder, ignore_errors=True)


@contextlib.contextmanager
def locked(out: Path) -> Iterator[None]:
    """Hold the lock of ``out`` for a build: a second build into it is refused at once.

    The lock is the folder that holds ``out`` (the one the swap writes to), so that no lock
    file is left behind; while one build runs, another into a gallery of that folder is
    refused too."""
    try:
        descriptor = os.open(out.parent, os.O_RDONLY | os.O_DIRECTORY)
    except OSError as error:
        raise OutputError(out.parent, os_reason(error)) from None
    try:
        fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(descriptor)
        raise LsysError(
            f"another build is writing a gallery in {out.parent}: wait for it to finish"
        ) from None
    try:
        yield
    finally:
        os.close(descriptor)  # releases the lock


def carry_foreign_files(out: Path, staging: Path) -> list[str]:
    """Copy into the new gallery every file of the old one that the gallery did not write
    (a picture ``render`` put there, a note), so that replacing the folder loses none of
    them; their paths, relative to ``out``."""
    if not out.is_dir():
        return []
    carried = []
    for path in sorted(out.rglob("*")):
        relative = path.relative_to(out)
        if path.is_dir() or _written_by_gallery(relative):
            continue
        target = staging / relative
        if target.exists():
            continue
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(path, target, follow_symlinks=False)
        except OSError as error:
            reason = f"cannot be kept in the new gallery: {os_reason(error)}"
            raise OutputError(path, reason) from None
        carried.append(str(relative))
    return carried


def _written_by_gallery(relative: Path) -> bool:
    """Whether a file at ``relative`` in a gallery is one the gallery (or its check) writes."""
    parts = relative.parts
    if parts[0] in (DIFF_FOLDER, FAMILIES) or parts[0].startswith(SCRATCH):
        return True
    if len(parts) == 1:
        return parts[0] in ("index.html", MANIFEST)
    return len(parts) == 2 and parts[1] in [f.format(name=parts[0]) for f in SPEC_FILES]


def swap_into_place(staging: Path, out: Path) -> None:
    """Put the finished gallery where the old one was; the old one goes only then."""
    try:
        os.chmod(staging, 0o755)
        if not out.exists():
            os.replace(staging, out)
            return
        old = scratch(out, "old")
        try:
            os.replace(out, old / out.name)
            os.replace(staging, out)
        except BaseException:  # an OSError, or Ctrl-C between the two: no gallery at out
            if not out.exists():
                os.replace(old / out.name, out)  # the previous gallery back where it was
            old.rmdir()
            raise
        shutil.rmtree(old)
    except OSError as error:
        raise OutputError(out, os_reason(error)) from None
