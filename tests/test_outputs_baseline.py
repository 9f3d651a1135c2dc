"""The committed gallery in outputs/ is the regression baseline: it must match a fresh
rendering of specs/. When a change is intended, 'lsyspipe gallery --update' accepts it."""

from pathlib import Path

from lsyspipe import regress

ROOT = Path(__file__).resolve().parent.parent


def test_committed_gallery_matches_a_fresh_rendering():
    report = regress.check([ROOT / "specs"], ROOT / "outputs")
    assert [f"{c.kind}: {c.name}: {c.detail}" for c in report.changes] == []
