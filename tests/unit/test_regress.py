import json
import shutil
from pathlib import Path
from unittest.mock import ANY

import pytest

from lsyspipe import gallery, regress
from lsyspipe.errors import LsysError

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
    snowflake = specs / "koch-snowflake.yaml"
    snowflake.write_text(snowflake.read_text().replace("angle: 60", "angle: 58"))
    report = regress.check([specs], out, jobs=2)
    assert [(c.name, c.kind) for c in report.changes] == [("koch-snowflake", "changed")]
    assert "geometry fingerprint differs" in report.changes[0].detail
    diff = out / regress.DIFF_FOLDER / "koch-snowflake.png"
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
    with pytest.raises(LsysError, match="run 'lsyspipe gallery' first"):
        regress.check([SPECS], tmp_path / "nothing")


def test_the_check_makes_only_what_it_compares(baseline, monkeypatch):
    """The pictures it compares and the fingerprint: no SVG, plot, animation or page."""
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
    for name in names:
        assert json.loads(metrics[name]) == {"name": name, "fingerprint": ANY}
    assert all((out / n / f"{n}-growth.gif").is_file() for n in names)  # the baseline's
