"""The committed gallery in outputs/ is the regression baseline: it must match a fresh
rendering of specs/. When a change is intended, 'lsyspipe gallery --update' accepts it."""

from lsyspipe import regress

from .conftest import ROOT


def test_committed_gallery_matches_a_fresh_rendering():
    report = regress.check([ROOT / "specs"], ROOT / "outputs")
    assert [f"{c.kind}: {c.name}: {c.detail}" for c in report.changes] == []
