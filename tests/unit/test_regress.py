import json
import shutil
from pathlib import Path

import pytest

from lsyspipe import gallery
from lsyspipe.errors import LsysError
from lsyspipe.gallery import page, regress

from ..conftest import SPECS


@pytest.fixture
def baseline(built_gallery):
    return built_gallery(("koch-snowflake", "heighway-dragon", "fractal-plant"))


def snapshot(folder: Path) -> dict:
    return {p.relative_to(folder): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def test_a_fresh_rendering_matches_its_own_baseline(baseline):
    specs, out = baseline
    before = snapshot(out)
    report = regress.check([specs], out, jobs=2, full=True)
    assert report.ok and report.compared == 3
    assert snapshot(out) == before  # --check touches nothing in the baseline


def test_a_changed_angle_fails_naming_that_spec_only_with_a_diff_image(baseline):
    specs, out = baseline
    dragon = specs / "heighway-dragon.yaml"
    dragon.write_text(dragon.read_text().replace("angle: 90", "angle: 88"))
    report = regress.check([specs], out, jobs=2)
    assert [(c.name, c.kind) for c in report.changes] == [("heighway-dragon", "changed")]
    assert "geometry fingerprint differs" in report.changes[0].detail
    assert report.pictures == ("heighway-dragon",)
    diff = out / regress.DIFF_FOLDER / "heighway-dragon.png"
    assert diff.exists() and (out / regress.DIFF_FOLDER / "report.html").exists()
    gallery.build([specs], out, jobs=2)  # what --update does
    assert regress.check([specs], out, jobs=2).ok


def test_missing_and_new_specs_are_reported(baseline, tmp_path):
    specs, out = baseline
    (specs / "fractal-plant.yaml").unlink()
    shutil.copy(SPECS / "koch-curve.yaml", specs)
    report = regress.check([specs], out, jobs=2)
    assert {(c.name, c.kind) for c in report.changes} == {
        ("fractal-plant", "missing"),
        ("koch-curve", "new"),
    }


def test_a_removed_baseline_image_is_a_change(baseline):
    specs, out = baseline
    (out / "heighway-dragon" / "heighway-dragon-strip.png").unlink()
    [change] = regress.check([specs], out, jobs=2).changes
    assert change.name == "heighway-dragon" and "missing from the baseline" in change.detail


def test_image_comparison_tolerates_small_differences_only():
    import io

    import numpy as np
    from PIL import Image

    def png(array):
        buffer = io.BytesIO()
        Image.fromarray(array.astype(np.uint8)).save(buffer, format="PNG")
        return buffer.getvalue()

    white = np.full((50, 50, 3), 255)
    faint = white.copy()
    faint[10, 10:40] = 250  # antialiasing-sized noise
    line = white.copy()
    line[20:23, :] = 0  # a line that moved here
    assert regress.compare_images(png(white), png(faint)) < regress.RMS_TOLERANCE
    assert regress.compare_images(png(white), png(line)) > regress.RMS_TOLERANCE
    assert regress.compare_images(png(white), png(white[:40])) is None


def test_checking_without_a_baseline_says_what_to_do(tmp_path):
    with pytest.raises(LsysError, match="there is no gallery to compare with"):
        regress.check([SPECS], tmp_path / "nothing")
    (tmp_path / "empty").mkdir()
    with pytest.raises(LsysError, match="holds no gallery"):
        regress.check([SPECS], tmp_path / "empty")


def test_the_check_makes_only_what_it_compares(baseline, monkeypatch):
    """The pictures it compares and the metrics the page shows: no SVG, plot, animation
    or page."""
    specs, out = baseline
    made = []
    build = gallery.build

    def spied(*args, **kwargs):
        result = build(*args, **kwargs)
        staging = Path(args[1])
        made.extend(str(p.relative_to(staging)) for p in staging.rglob("*") if p.is_file())
        metrics.update({p.parent.name: p.read_text() for p in staging.rglob("metrics.json")})
        return result

    metrics = {}
    monkeypatch.setattr(gallery, "build", spied)
    report = regress.check([specs], out, jobs=2, full=True)
    assert report.ok and report.compared == 3
    names = ("koch-snowflake", "heighway-dragon", "fractal-plant")
    compared = {f"{n}/{p.format(name=n)}" for n in names for p in gallery.COMPARED}
    assert set(made) == compared | {f"{n}/metrics.json" for n in names} | {gallery.MANIFEST}
    for name in names:  # what the page shows, less what only a full build makes
        kept = json.loads((out / name / "metrics.json").read_text())
        kept = {k: v for k, v in kept.items() if k not in page.UNCOMPARED_FIELDS}
        assert json.loads(metrics[name]) == kept
    assert all((out / n / f"{n}-growth.gif").is_file() for n in names)  # the baseline's


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ("title: Heighway dragon", "title: The dragon", "title"),
        ("description: >-\n", "description: >-\n  Edited.\n", "description"),
        ("X: X+YF+", "X: X + YF+", None),  # the same rules, written otherwise: the same page
        ("length_ratio: sqrt(2)", "length_ratio: 2^(1/2)", "checks, expected"),
    ],
)
def test_what_the_page_shows_is_compared(baseline, old, new, field):
    specs, out = baseline
    dragon = specs / "heighway-dragon.yaml"
    text = dragon.read_text()
    assert old in text
    dragon.write_text(text.replace(old, new, 1))
    report = regress.check([specs], out, jobs=2)
    if field is None:
        assert report.ok and report.compared == 1
        return
    [change] = report.changes
    assert (change.name, change.kind) == ("heighway-dragon", "changed")
    assert change.detail == f"the page shows another {field}"


def test_a_spec_failing_its_checks_fails_the_check(baseline):
    specs, out = baseline
    snowflake = specs / "koch-snowflake.yaml"
    snowflake.write_text(snowflake.read_text().replace("angle: 60", "angle: 61"))
    [change] = regress.check([specs], out, jobs=2).changes
    assert (change.name, change.kind) == ("koch-snowflake", "failed")
    assert change.detail.startswith("closed fails (expected true, measured false")
