"""The digest cache: what each entry was made from, and the entries of a previous gallery
that can be kept because their inputs are unchanged."""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Sequence
from pathlib import Path

from ..errors import LsysError
from ..files import read_input
from ..spec import MAX_FILE_BYTES
from . import digests
from .entry import Entry
from .layout import MANIFEST, MAX_KEPT_FILE, SPEC_FILES, UNCOMPARED

__all__ = ["input_digests", "previous_digests", "reuse"]


def input_digests(files: Sequence[Path]) -> dict[str, str]:
    """Each spec's digest of what its entry is made from, by the spec's name (its stem)."""
    code, tools = digests.code_digest(), digests.toolchain()
    found = {}
    for file in files:
        try:
            data = read_input(file, MAX_FILE_BYTES, "spec file")
        except LsysError:
            continue  # rendered, and its error said, like any spec that does not load
        found[file.stem] = digests.spec_digest(data, code, tools)
    return found


def previous_digests(out: Path) -> dict[str, str]:
    """The digests a gallery's manifest records (nothing where there is no gallery, or its
    manifest is not one this version wrote)."""
    try:
        manifest = json.loads(read_input(out / MANIFEST, MAX_KEPT_FILE, "manifest"))
    except (LsysError, ValueError, UnicodeDecodeError):
        return {}
    made_from = manifest.get("made_from") if isinstance(manifest, dict) else None
    if not isinstance(made_from, dict):
        return {}
    return {k: v for k, v in made_from.items() if isinstance(k, str) and isinstance(v, str)}


def reuse(
    files: Sequence[Path],
    made_from: dict[str, str],
    previous: dict[str, str],
    out: Path,
    staging: Path,
    extras: bool,
) -> dict[str, Entry]:
    """The entries of the previous gallery whose inputs are unchanged, their files copied
    (linked where the file system allows) into ``staging``."""
    reused = {}
    for file in files:
        name = file.stem
        if name not in made_from or previous.get(name) != made_from[name]:
            continue
        wanted = [f.format(name=name) for f in SPEC_FILES if extras or f not in UNCOMPARED]
        folder = out / name
        try:
            metrics = json.loads(read_input(folder / "metrics.json", MAX_KEPT_FILE, "metrics"))
            if not all((folder / f).is_file() for f in wanted) or not isinstance(metrics, dict):
                continue
            if extras and not _plotting_current(metrics):
                continue
            (staging / name).mkdir(parents=True)
            for f in wanted:
                _link_or_copy(folder / f, staging / name / f)
        except (OSError, LsysError, ValueError, UnicodeDecodeError):
            shutil.rmtree(staging / name, ignore_errors=True)
            continue  # made afresh, as if it had changed
        reused[name] = Entry(name, str(file), metrics)
    return reused


def _plotting_current(metrics: dict[str, object]) -> bool:
    """Whether an entry's plotting figures are those this build would make: made by the
    vpype installed; or, where vpype is not installed, whatever the entry has (its figures,
    made by another build, are kept: a build without vpype could only drop them)."""
    installed = digests.plotter_version()
    if installed is None:
        return True
    plotting = metrics.get("plotting")
    return isinstance(plotting, dict) and plotting.get("vpype") == installed


def _link_or_copy(source: Path, target: Path) -> None:
    """``target`` the same file as ``source``: a hard link, or a copy."""
    try:
        os.link(source, target)
    except OSError:
        shutil.copy2(source, target)
