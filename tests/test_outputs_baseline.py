"""The committed gallery in outputs/ is the regression baseline: it must match a fresh
rendering of specs/. When a change is intended, 'lsyspipe gallery --update' accepts it."""

import json

import pytest

from lsyspipe import gallery
from lsyspipe.gallery import digests, regress

from .conftest import ROOT


@pytest.mark.slow
def test_committed_gallery_matches_a_fresh_rendering():
    # Every spec afresh (--full): a check of what lsyspipe draws, whatever the manifest says.
    report = regress.check([ROOT / "specs"], ROOT / "outputs", full=True)
    assert [f"{c.kind}: {c.name}: {c.detail}" for c in report.changes] == []
    assert report.compared == len(list((ROOT / "specs").glob("*.yaml")))


def test_the_committed_gallery_records_the_code_it_was_made_with():
    # Else `lsyspipe gallery` on a fresh clone re-renders everything and rewrites the
    # manifest: after a change to lsyspipe, run `lsyspipe gallery` and commit outputs/.
    manifest = json.loads((ROOT / "outputs" / gallery.MANIFEST).read_text("utf-8"))
    assert manifest["code"] == digests.code_digest(), "outputs/ is stale: run lsyspipe gallery"
    specs = sorted(p.stem for p in (ROOT / "specs").glob("*.yaml"))
    assert sorted(manifest["made_from"]) == specs
