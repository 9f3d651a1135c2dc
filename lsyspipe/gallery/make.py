"""A gallery built: the specs found, those unchanged kept, the others rendered in isolated
workers, the manifest and the page written, and the folder swapped in."""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

# Only what a build needs to know what to make: the drawing stages are imported where a
# spec is rendered (in the workers), so a build or a check with nothing to render is light.
from .. import __version__, folders
from ..errors import LsysError, OutputError
from ..files import os_reason, write_atomic
from ..limits import DEFAULT, Limits
from ..spec import find_spec_files, load_spec_text
from . import digests, workers
from .cache import input_digests, previous_digests, reuse
from .entry import Entry, Task, render_one
from .folder import (
    carry_foreign_files,
    check_replaceable,
    check_unique_names,
    locked,
    remove_leftovers,
    scratch,
    swap_into_place,
)
from .layout import FAMILIES, MANIFEST
from .page import Family, index_html

__all__ = ["Families", "GalleryResult", "Progress", "build", "spec_files"]

Progress = Callable[["Entry", int, int], None]

#: What makes the sweeps' pages of a gallery: given the folder being built and the previous
#: gallery (whose rows it may reuse; None for a full build), it writes ``sweeps/NAME/`` in
#: the first and says what the page links.
Families = Callable[[Path, Path | None], Sequence[Family]]


@dataclass(frozen=True)
class GalleryResult:
    """What a build made: every spec's entry, and whether the gallery was put in place."""

    out_dir: Path
    entries: tuple[Entry, ...]
    replaced: bool = True  # False: a spec failed, and no gallery was put in place
    kept: tuple[str, ...] = ()  # files in the folder that the gallery did not write, kept
    unchanged: tuple[str, ...] = ()  # specs whose inputs were unchanged: their files kept
    removed: tuple[str, ...] = ()  # specs of the previous gallery that are gone
    families: tuple[Family, ...] = ()  # the sweeps whose pages it holds

    @property
    def rendered(self) -> tuple[str, ...]:
        """The specs rendered afresh (failures included)."""
        unchanged = set(self.unchanged)
        return tuple(e.name for e in self.entries if e.name not in unchanged)

    @property
    def failed(self) -> tuple[Entry, ...]:
        """The entries of the specs that failed: not rendered, or failing their checks."""
        return tuple(e for e in self.entries if not e.ok)


def build(
    paths: Iterable[str | Path] = (folders.SPECS,),
    out_dir: str | Path = folders.GALLERY,
    jobs: int | None = None,
    progress: Progress | None = None,
    accept_failures: bool = False,
    *,
    limits: Limits = DEFAULT,
    full: bool = False,
    extras: bool = True,
    compare: Callable[[Path], Any] | None = None,
    families: Families | None = None,
) -> GalleryResult:
    """Render every spec found in ``paths`` into a fresh gallery at ``out_dir``.

    A spec whose inputs (:mod:`lsyspipe.gallery.digests`) are those its entry in the previous
    gallery was made from keeps its files; the others are rendered, all of them with
    ``full``. ``out_dir`` is replaced as a whole, so it must be missing, empty, or a gallery
    already. A build in which a spec failed (did not render, or fails a check of its
    ``expect`` block) puts no gallery in place, keeping the previous one, unless
    ``accept_failures`` (the result says which). Each spec has the limits'
    ``worker_seconds`` to render; without ``extras``, the SVG, the pictures of
    :data:`UNCOMPARED` and the page are not made (what ``gallery --check`` builds).
    ``compare(folder)``, where given, is run in the worker on a spec's fresh files; what it
    returns is the entry's ``compared``. ``families``, where given (with ``extras``), makes
    the sweeps' pages the page links; a sweep with a variant that fails its expectations
    fails the build as a spec would.
    """
    out = Path(out_dir)
    files = _files_to_build(paths, out)
    if families and any(f.stem == FAMILIES for f in files):
        raise LsysError(f"a spec named {FAMILIES!r} would share the folder of the sweeps' pages")
    with locked(out):
        remove_leftovers(out)
        made_from = input_digests(files)
        previous = {} if full else previous_digests(out)
        staging = scratch(out, "staging")
        try:
            reused = reuse(files, made_from, previous, out, staging, extras)
            fresh = [f for f in files if f.stem not in reused]
            rendered = _render_all(fresh, staging, jobs, progress, Task(limits, extras, compare))
            entries = [entry for _, entry in _paired(files, rendered, reused)]
            _announce(progress, reused, len(fresh), len(files))
            linked = tuple(families(staging, None if full else out)) if families and extras else ()
            _write_index(staging, entries, made_from, page=extras, families=linked)
            failing = any(not e.ok for e in entries) or any(not f.ok for f in linked)
            kept = failing and not accept_failures
            foreign = _conclude(staging, out, kept)
        except BaseException:
            shutil.rmtree(staging, ignore_errors=True)
            raise
    return GalleryResult(
        out,
        tuple(entries),
        replaced=not kept,
        kept=tuple(foreign),
        unchanged=tuple(sorted(reused)),
        removed=tuple(sorted(set(previous) - {f.stem for f in files})),
        families=linked,
    )


def _announce(progress: Progress | None, reused: dict[str, Entry], fresh: int, total: int) -> None:
    """Tell ``progress`` of the entries kept unchanged, after the ``fresh`` ones made."""
    if progress:
        for done, name in enumerate(sorted(reused), start=fresh + 1):
            progress(reused[name], done, total)


def _conclude(staging: Path, out: Path, kept: bool) -> list[str]:
    """The gallery built in ``staging`` swapped in for ``out`` with the files of the old one
    that the gallery did not write (their paths), or, where the old one is ``kept``, the
    new one removed."""
    if kept:
        shutil.rmtree(staging)
        return []
    foreign = carry_foreign_files(out, staging)
    swap_into_place(staging, out)
    return foreign


def _files_to_build(paths: Iterable[str | Path], out: Path) -> list[Path]:
    """The spec files of ``paths``, refused before any work where ``out`` cannot be a
    gallery, two specs share a name, or there are none."""
    check_replaceable(out)
    files = spec_files(paths)
    check_unique_names(files)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputError(out.parent, os_reason(error)) from None
    return files


def spec_files(paths: Iterable[str | Path]) -> list[Path]:
    """The spec files named or found in the folders ``paths`` names, refused where there
    are none: what a build or a check of a gallery is made of."""
    files = find_spec_files(paths)
    if not files:
        raise LsysError(f"no spec files (*.yaml) in {', '.join(map(str, paths))}")
    return files


def _paired(
    files: Sequence[Path], rendered: Sequence[Entry], reused: dict[str, Entry]
) -> list[tuple[Path, Entry]]:
    """Each file with its entry, in the files' order."""
    fresh = iter(rendered)
    return [(f, reused[f.stem] if f.stem in reused else next(fresh)) for f in files]


def _render_all(
    files: Sequence[Path],
    staging: Path,
    jobs: int | None,
    progress: Progress | None,
    task: Task,
) -> list[Entry]:
    """Render ``files`` into ``staging`` in at most ``jobs`` isolated workers (default one
    a processor), in the files' order, each made as ``task`` says. Each spec is loaded
    here, as a worker is ready for it: one that does not load is its error without a
    worker, and the workers, sent the text that loaded, never import the schema's library
    (loading the first while they start costs nothing)."""
    if not files:
        return []
    entries: dict[int, Entry] = {}
    done = 0

    def finished(index: int, entry: Entry) -> None:
        nonlocal done
        entries[index], done = entry, done + 1
        if progress:
            progress(entry, done, len(files))

    sent: list[int] = []  # the files' indices, in the order their tasks were taken

    def loaded() -> Iterator[tuple[Any, ...]]:
        for index, file in enumerate(files):
            try:
                _, text = load_spec_text(file)
            except LsysError as error:
                finished(index, Entry(file.stem, str(file), error=str(error)))
                continue
            sent.append(index)
            yield (str(file), text, str(staging), task)

    jobs = min(jobs or os.cpu_count() or 1, len(files))
    preload: tuple[str, ...] = (f"{__package__}.preload",)  # what every worker imports
    if task.extras:  # and the cards' plotting figures (the server skips what is missing)
        preload += ("vpype_cli", "lsyspipe.exchange.plotter")
    if task.compare is not None:  # a check's workers render what the page shows
        preload += (f"{__package__}.preload_page",)
    # Not held in a name: an exception here must close the generator (its workers stopped)
    # as it leaves, before the caller removes what they were writing into.
    for taken, outcome in workers.run_isolated(
        render_one, loaded(), jobs, limits=task.limits, preload=preload
    ):
        index = sent[taken]
        file = files[index]
        if isinstance(outcome, workers.Failure):
            finished(index, Entry(file.stem, str(file), error=f"{file}: {outcome.reason}"))
        else:
            finished(index, outcome)
    return [entries[i] for i in range(len(files))]


def _write_index(
    folder: Path,
    entries: Sequence[Entry],
    made_from: dict[str, str],
    page: bool = True,
    families: Sequence[Family] = (),
) -> None:
    """The manifest (fingerprints, failures, what each entry was made from) and, with
    ``page``, the page."""
    manifest = {
        "lsyspipe": __version__,
        "specs": {e.name: e.metrics["fingerprint"] for e in entries if e.metrics},
        "failed": {e.name: e.problem for e in entries if not e.ok},
        "made_from": {e.name: made_from[e.name] for e in entries if e.ok and e.name in made_from},
        "code": digests.code_digest(),
        "toolchain": digests.toolchain(),
    }
    if families:  # what each sweep's page was made from, and what the gallery's page says
        manifest[FAMILIES] = {
            f.name: {"made_from": f.made_from, "variants": f.variants, "failed": list(f.failed)}
            for f in families
        }
    write_atomic(folder / MANIFEST, json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    if page:
        write_atomic(folder / "index.html", index_html(entries, families))
