"""``lsyspipe gallery``: build the gallery, or check it, and say what was found."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from .. import folders
from .options import (
    Commands,
    Progress,
    add_memory,
    command,
    count,
    limits_of,
    natural,
    out_option,
    paths_argument,
)


def gallery_command(commands: Commands) -> None:
    """Declare ``lsyspipe gallery``."""
    gallery = command(
        commands,
        "gallery",
        help="render every spec into a gallery (the regression baseline)",
        examples="""
            lsyspipe gallery                        # specs/ into outputs/
            lsyspipe gallery --check                # compare a fresh rendering with outputs/
            lsyspipe gallery my-specs/ -o my-gallery/
        """,
        description="Render, measure and verify every spec into DIR (default outputs/): per "
        "spec an SVG and PNG, a strip of the first iterations, a plot and metrics.json, and "
        "an index.html. Only the specs whose inputs changed (the spec file, lsyspipe's code, "
        "the toolchain's versions; recorded in DIR/gallery.json) are rendered; the others "
        "keep their files. DIR is replaced as a whole when the new gallery is complete. With "
        "--check, render those that changed afresh into a temporary folder and compare them "
        "with DIR instead.",
    )
    paths_argument(gallery, "SPECS")
    out_option(gallery, folders.GALLERY, "the gallery folder")
    gallery.add_argument(
        "--jobs",
        type=natural,
        default=None,
        metavar="N",
        help="worker processes (default: the number of CPUs)",
    )
    add_memory(gallery)
    gallery.add_argument(
        "--full",
        action="store_true",
        help="render every spec afresh, even those whose inputs (the spec file, lsyspipe, the "
        "toolchain) are those their entry was made from; with --check, compare every spec",
    )
    mode = gallery.add_mutually_exclusive_group()
    mode.add_argument(
        "--check",
        action="store_true",
        help="compare a fresh rendering with DIR (pictures, fingerprints and what the page "
        "shows); write DIR/_diff/ and exit 1 on any change or failing check",
    )
    mode.add_argument(
        "--update",
        action="store_true",
        help="accept what --check found: build DIR anew from the specs (what a plain "
        "'lsyspipe gallery' does)",
    )
    gallery.add_argument(
        "--accept-failures",
        action="store_true",
        help="put the new gallery in place even where specs failed (did not render, or fail "
        "a check of their expect block), marked failed on the page; without it such a build "
        "writes no gallery and keeps the previous one",
    )
    gallery.set_defaults(run=_gallery)


def _gallery(arguments: argparse.Namespace) -> int:
    from .. import pipeline

    if arguments.check and arguments.accept_failures:
        arguments.parser.error("--accept-failures goes with a build, not with --check")
    if arguments.check:
        progress = Progress(sys.stderr, made="made")
        report = pipeline.check_gallery(
            arguments.paths,
            arguments.out,
            arguments.jobs,
            progress,
            limits=limits_of(arguments),
            full=arguments.full,
        )
        progress.close()
        return _checked(report, arguments.out)
    progress = Progress(sys.stderr)
    result = pipeline.build_gallery(
        arguments.paths,
        arguments.out,
        arguments.jobs,
        progress,
        accept_failures=arguments.accept_failures,
        limits=limits_of(arguments),
        full=arguments.full,
        sweep_progress=lambda family, done, total: _swept(progress, family, done, total),
    )
    progress.close()
    return _built(result)


def _swept(progress: Progress, family: Any, done: int, total: int) -> None:
    """A line for each sweep of the gallery made (after the specs' bar, which it ends)."""
    progress.close()
    status = "ok" if family.ok else f"FAIL: {len(family.failed)} of {family.variants} variants"
    print(f"[sweep {done}/{total}] {family.name} {status}", file=sys.stderr)


def _checked(report: Any, out: str) -> int:
    """Print what a check found; its exit status."""
    for change in report.changes:
        print(f"{change.kind}: {change.name}: {change.detail}")
    if report.ok:
        print(
            f"ok: {count(report.compared + report.unchanged, 'spec')} match {out} "
            f"({report.compared} compared afresh, {report.unchanged} unchanged: made from the "
            "same inputs)"
        )
        return 0
    pictures = report.pictures
    shown = f"the report in {report.diff_dir / 'report.html'}"
    if pictures:
        shown += f", before | after | difference of {', '.join(pictures)} beside it"
    failed = [c.name for c in report.changes if c.kind == "failed"]
    advice = "fix the failing specs" if failed else "accept with 'lsyspipe gallery --update'"
    verb = "differs from {} or fails" if len(report.changes) == 1 else "differ from {} or fail"
    said = f"{count(len(report.changes), 'spec')} {verb.format(out)}"
    print(f"{said}: {shown}; {advice}")
    return 1


def _built(result: Any) -> int:
    """Print what a build made; its exit status."""
    for entry in result.failed:
        print(f"failed: {entry.name}: {entry.problem}")
    failing = [family for family in result.families if not family.ok]
    for family in failing:
        variants = ", ".join(str(v) for v in family.failed)
        print(f"failed: sweep {family.name}: variants {variants} fail its expectations")
    if result.kept:
        shown = ", ".join(result.kept[:3])
        if len(result.kept) > 3:
            shown += f" and {len(result.kept) - 3:,} more"
        print(f"kept {count(len(result.kept), 'file')} that lsyspipe did not write: {shown}")
    failed = len(result.failed)
    if not result.replaced:
        kept = (
            f"the gallery in {result.out_dir} is kept as it was"
            if result.out_dir.exists()
            else f"no gallery was written to {result.out_dir}"
        )
        said = f"{failed} of {count(len(result.entries), 'spec')}"
        if failing:
            said += f" and {len(failing)} of {count(len(result.families), 'sweep')}"
        print(
            f"{said} failed: {kept}; fix them, or put the gallery in place with its failures "
            "marked with --accept-failures"
        )
        return 1
    done = f"{len(result.rendered)} rendered"
    if failed:
        done += f" ({failed} failed, accepted)"
    done += f", {len(result.unchanged)} unchanged"
    if result.removed:
        done += f", {len(result.removed)} removed ({', '.join(result.removed)})"
    if result.families:
        done += f"; {count(len(result.families), 'sweep')} in {result.out_dir / 'sweeps'}"
    print(
        f"{len(result.entries) - failed} of {count(len(result.entries), 'spec')} "
        f"ok in {result.out_dir / 'index.html'} ({done})"
    )
    return 0
