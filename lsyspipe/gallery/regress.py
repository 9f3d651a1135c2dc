"""Regression check: render a fresh gallery and compare it with the committed one.

A spec has changed when its geometry fingerprint differs (exactly: the drawing itself moved),
or when its picture or construction strip differs by more than :data:`RMS_TOLERANCE`, the
root-mean-square difference of all pixel channels on the 0-255 scale. The pixel tolerance
absorbs the antialiasing of different libcairo versions, which moves edge pixels by a few
levels; a changed drawing moves its lines and differs by far more. Plots are not compared
(their text depends on the machine's fonts).

Each changed spec gets ``BASELINE/_diff/NAME.png`` (before | after | difference) and the
folder a ``report.html``; nothing else in the baseline is touched.
"""

from __future__ import annotations

import functools
import io
import json
import shutil
import tempfile
from collections.abc import Iterable
from dataclasses import dataclass
from html import escape
from pathlib import Path
from typing import TYPE_CHECKING

from .. import folders, gallery
from ..errors import LsysError
from ..files import not_found, read_input, write_atomic
from ..limits import DEFAULT, Limits

if TYPE_CHECKING:
    import numpy as np

__all__ = ["DIFF_FOLDER", "RMS_TOLERANCE", "Change", "CheckReport", "check", "compare_images"]

RMS_TOLERANCE = 2.0
DIFF_FOLDER = gallery.DIFF_FOLDER


@dataclass(frozen=True)
class Change:
    """How one spec differs from the baseline, or why it failed."""

    name: str
    kind: str  # "changed", "missing" (in the baseline, not made afresh), "new", "failed"
    # (did not render, or fails a check of its expect block)
    detail: str


@dataclass(frozen=True)
class CheckReport:
    """What a check found: the specs compared afresh, those whose inputs were unchanged
    (not rendered), and every change."""

    baseline: Path
    compared: int
    changes: tuple[Change, ...]
    unchanged: int = 0

    @property
    def ok(self) -> bool:
        """Whether nothing changed."""
        return not self.changes

    @property
    def diff_dir(self) -> Path:
        """Where the report and the pictures of the changes (before | after | difference)
        are."""
        return self.baseline / DIFF_FOLDER

    @property
    def pictures(self) -> tuple[str, ...]:
        """The changed specs that have a picture before | after | difference."""
        return tuple(c.name for c in self.changes if (self.diff_dir / f"{c.name}.png").exists())


def check(
    paths: Iterable[str | Path] = (folders.SPECS,),
    baseline: str | Path = folders.GALLERY,
    jobs: int | None = None,
    progress: gallery.Progress | None = None,
    *,
    limits: Limits = DEFAULT,
    full: bool = False,
) -> CheckReport:
    """Compare a fresh rendering with ``baseline``: the specs whose inputs differ from those
    the baseline's entries were made from (every spec with ``full``) are rendered into a
    temporary folder, without the pictures it does not compare, and compared; the others
    are unchanged."""
    base = Path(baseline)
    files = gallery.spec_files(paths)
    if not base.exists():
        raise LsysError(f"{base}: {not_found(base)}: there is no gallery to compare with")
    if not (base / gallery.MANIFEST).exists():
        raise LsysError(f"{base} holds no gallery ({gallery.MANIFEST} is missing)")
    before = _baseline_manifest(base / gallery.MANIFEST)
    same = _unchanged(files, base, before, full)
    diff_dir = base / DIFF_FOLDER
    shutil.rmtree(diff_dir, ignore_errors=True)
    with tempfile.TemporaryDirectory(prefix="lsyspipe-check-") as scratch:
        fresh_dir = Path(scratch) / "gallery"
        changed = [f for f in files if f.stem not in same]
        entries: tuple[gallery.Entry, ...] = ()
        if changed:
            entries = gallery.build(
                changed,
                fresh_dir,
                jobs,
                progress,
                limits=limits,
                full=True,
                extras=False,
                compare=functools.partial(_compare_pictures, base),  # in the workers
            ).entries
        changes = [Change(e.name, "failed", _failure(e)) for e in entries if not e.ok]
        failed = {c.name for c in changes}
        after = {e.name: e.metrics["fingerprint"] for e in entries if e.ok and e.metrics}
        after.update({name: before[name] for name in same})
        for name in sorted(set(before) - set(after) - failed):
            changes.append(Change(name, "missing", "in the baseline but not rendered afresh"))
        for name in sorted(set(after) - set(before)):
            changes.append(Change(name, "new", "not in the baseline yet"))
        pictures = {e.name: e.compared for e in entries if e.metrics}
        for name in sorted(set(before) & set(after) - same):
            reasons = _differences(before[name] != after[name], pictures[name])
            if reasons:
                changes.append(Change(name, "changed", "; ".join(reasons)))
    if changes:
        write_atomic(diff_dir / "report.html", _report(changes, diff_dir))
    compared = len(set(before) & set(after) - same)
    return CheckReport(base, compared, tuple(changes), unchanged=len(same))


def _failure(entry: gallery.Entry) -> str:
    """Why a fresh entry failed, in one line."""
    if entry.rendered:
        return entry.problem
    return entry.error.splitlines()[0] if entry.error else "did not render"


def _unchanged(files: list[Path], base: Path, before: dict[str, str], full: bool) -> set[str]:
    """The specs made from the inputs the baseline's entries were made from (none with
    ``full``) whose pictures the baseline has: nothing of them can differ."""
    if full:
        return set()
    made_from = gallery.input_digests(files)
    previous = gallery.previous_digests(base)
    return {
        f.stem
        for f in files
        if f.stem in before
        and f.stem in made_from
        and previous.get(f.stem) == made_from[f.stem]
        and all((base / f.stem / p.format(name=f.stem)).is_file() for p in gallery.COMPARED)
    }


@dataclass(frozen=True)
class _Pictures:
    """How a fresh entry differs from the baseline's: the RMS of each picture (None where
    the sizes differ; missing where the baseline has none), the fields whose change alters
    what the page shows of it, or why the baseline's files could not be read."""

    rms: dict[str, float | None]
    missing: tuple[str, ...] = ()
    damaged: str = ""
    page: tuple[str, ...] = ()


def _compare_pictures(base: Path, folder: Path) -> _Pictures:
    """In the fresh entry's worker, which has the libraries loaded already: its pictures
    and what the page shows of it, in ``folder``, against those of ``base``; a picture of
    the difference in the baseline's :data:`DIFF_FOLDER` where the main one differs beyond
    the tolerance."""
    name = folder.name
    rms: dict[str, float | None] = {}
    missing = []
    for pattern in gallery.COMPARED:
        file = pattern.format(name=name)
        old, new = base / name / file, folder / file
        if not old.exists():
            missing.append(file)
            continue
        try:
            rms[file] = _compare_with_baseline(old, new.read_bytes())
        except LsysError as error:
            return _Pictures({}, damaged=str(error))
        if file == f"{name}.png" and not _within_tolerance(rms[file]):
            picture = diff_image(old.read_bytes(), new.read_bytes())
            write_atomic(base / DIFF_FOLDER / f"{name}.png", picture)
    try:
        page = _page_differences(base / name / "metrics.json", folder / "metrics.json")
    except LsysError as error:
        return _Pictures({}, damaged=str(error))
    return _Pictures(rms, tuple(missing), page=tuple(page))


def _page_differences(before: Path, after: Path) -> list[str]:
    """:func:`gallery.page_differences` of the baseline's metrics at ``before`` and the
    fresh ones at ``after``, refused (naming the file) where the baseline's are not metrics
    that this version's page can show."""
    fresh = json.loads(after.read_text("utf-8"))
    try:
        kept = json.loads(read_input(before, MAX_BASELINE_FILE, "metrics"))
        return gallery.page_differences(kept, fresh)
    except LsysError:
        raise
    except Exception:  # not JSON, or metrics with fields this page does not know
        raise _corrupt(before, "not metrics that this version's page shows") from None


def _within_tolerance(rms: float | None) -> bool:
    return rms is not None and rms <= RMS_TOLERANCE


def _differences(moved: bool, pictures: _Pictures) -> list[str]:
    """How a fresh entry differs from the baseline's: its geometry ``moved``, its
    ``pictures`` beyond the tolerance."""
    if pictures.damaged:
        raise LsysError(pictures.damaged)
    reasons = ["geometry fingerprint differs"] if moved else []
    reasons += [f"{file} is missing from the baseline" for file in pictures.missing]
    for file, rms in pictures.rms.items():
        if rms is None:
            reasons.append(f"{file} is another size than the baseline's")
        elif not _within_tolerance(rms):
            reasons.append(f"{file} differs by RMS {rms:.2f} (the tolerance is {RMS_TOLERANCE})")
    if pictures.page:
        reasons.append("the page shows another " + ", ".join(pictures.page))
    return reasons


#: A baseline's manifest and pictures are at most this large.
MAX_BASELINE_FILE = 64 << 20


def _corrupt(path: Path, what: str) -> LsysError:
    return LsysError(
        f"{path}: {what}: the baseline is damaged; rebuild it with 'lsyspipe gallery --update'"
    )


def _baseline_manifest(path: Path) -> dict[str, str]:
    """The fingerprints a baseline's manifest lists, refused (naming the file) unless it is
    a gallery manifest."""
    try:
        data = json.loads(read_input(path, MAX_BASELINE_FILE, "manifest"))
    except (ValueError, UnicodeDecodeError):
        raise _corrupt(path, "not JSON") from None
    specs = data.get("specs") if isinstance(data, dict) else None
    if not isinstance(specs, dict) or not all(
        isinstance(k, str) and isinstance(v, str) for k, v in specs.items()
    ):
        raise _corrupt(path, "not a gallery manifest (no 'specs' of names and fingerprints)")
    return specs


def _compare_with_baseline(path: Path, fresh: bytes) -> float | None:
    """:func:`compare_images` of the baseline picture at ``path`` and ``fresh``, refused
    (naming the file) where the baseline's does not decode."""
    data = read_input(path, MAX_BASELINE_FILE, "picture")
    try:
        return compare_images(data, fresh)
    except Exception:  # Pillow raises many types for a damaged file
        raise _corrupt(path, "not a picture that decodes") from None


def _pixels(data: bytes) -> np.ndarray:
    """A PNG's pixels, RGB, as signed integers (their differences fit)."""
    import numpy as np  # for a comparison only: a check with nothing to compare needs none
    from PIL import Image

    with Image.open(io.BytesIO(data)) as image:
        return np.asarray(image.convert("RGB"), dtype=np.int16)


def compare_images(before: bytes, after: bytes) -> float | None:
    """The RMS of the channel differences (0-255), or None if the sizes differ."""
    import numpy as np  # for a comparison only: a check with nothing to compare needs none

    a, b = _pixels(before), _pixels(after)
    if a.shape != b.shape:
        return None
    return float(np.sqrt(np.mean((a - b).astype(np.float64) ** 2)))


def diff_image(before: bytes, after: bytes) -> bytes:
    """Before | after | difference (changed pixels in red on white), side by side."""
    import numpy as np  # for a comparison only: a check with nothing to compare needs none
    from PIL import Image

    a, b = _pixels(before), _pixels(after)
    height = max(a.shape[0], b.shape[0])
    width = max(a.shape[1], b.shape[1])

    def pad(p: np.ndarray) -> np.ndarray:
        out = np.full((height, width, 3), 255, dtype=np.int16)
        out[: p.shape[0], : p.shape[1]] = p
        return out

    a, b = pad(a), pad(b)
    changed = np.abs(a - b).max(axis=2) > 16
    difference = np.full_like(a, 255)
    difference[changed] = (193, 18, 31)
    gap = np.full((height, 8, 3), 200, dtype=np.int16)
    joined = np.concatenate([a, gap, b, gap, difference], axis=1).astype(np.uint8)
    buffer = io.BytesIO()
    Image.fromarray(joined).save(buffer, format="PNG")
    return buffer.getvalue()


_REPORT_STYLE = (
    "body{font-family:system-ui,sans-serif;margin:2rem;color:#1d3557;background:#fafafa}"
    "section{background:white;border:1px solid #ddd;border-radius:8px;padding:1rem;"
    "margin:1rem 0}h2{margin-top:0}.kind{font-size:.8rem;padding:.1rem .4rem;"
    "border-radius:4px;background:#e9ecef}.failed .kind,.changed .kind{background:#c1121f;"
    "color:white}img{max-width:100%;display:block;margin-top:.5rem}"
)


def _report(changes: list[Change], diff_dir: Path) -> str:
    """The check's page: each change, with its picture before | after | difference."""
    items = []
    for change in changes:
        image = diff_dir / f"{change.name}.png"
        picture = (
            f'<img src="{escape(change.name)}.png" alt="before, after, difference">'
            if image.exists()
            else ""
        )
        items.append(
            f'<section class="{escape(change.kind)}"><h2>{escape(change.name)} '
            f'<span class="kind">{escape(change.kind)}</span></h2>'
            f"<p>{escape(change.detail)}</p>{picture}</section>"
        )
    return (
        '<!doctype html><html lang="en"><head><meta charset="utf-8">'
        f"<title>lsyspipe gallery check</title><style>{_REPORT_STYLE}</style></head>"
        f"<body><h1>lsyspipe gallery check: {len(changes)} of the specs differ or fail</h1>"
        "<p>Each picture: before | after | difference (changed pixels in red).</p>"
        + "".join(items)
        + "</body></html>\n"
    )
