import errno
import json
import multiprocessing
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from lsyspipe import gallery
from lsyspipe.errors import LsysError
from lsyspipe.gallery import digests, regress
from lsyspipe.limits import Limits

from ..conftest import ROOT, SPECS

FEW = ("koch-curve", "algae", "binary-tree")


@pytest.fixture
def few_specs(tmp_path):
    folder = tmp_path / "specs"
    folder.mkdir()
    for name in ("koch-curve", "algae", "binary-tree"):
        shutil.copy(SPECS / f"{name}.yaml", folder)
    return folder


def test_gallery_writes_every_file_per_spec_and_an_index(few_specs, tmp_path):
    out = tmp_path / "out"
    seen = []
    result = gallery.build([few_specs], out, jobs=2, progress=lambda e, d, t: seen.append(d))
    assert not result.failed and sorted(seen) == [1, 2, 3]
    for name in ("koch-curve", "algae", "binary-tree"):
        files = {p.name for p in (out / name).iterdir()}
        assert files == {
            f"{name}.svg",
            f"{name}.png",
            f"{name}-strip.png",
            f"{name}-plot.png",
            f"{name}-growth.gif",
            "metrics.json",
        }
    manifest = json.loads((out / gallery.MANIFEST).read_text())
    assert sorted(manifest["specs"]) == ["algae", "binary-tree", "koch-curve"]
    metrics = json.loads((out / "koch-curve" / "metrics.json").read_text())
    assert metrics["segments"] == 4**5 and all(c["ok"] for c in metrics["checks"])
    page = (out / "index.html").read_text()
    assert page.count('class="card"') == 3 and page.count("<tr data-spec=") == 3


def test_user_text_is_escaped_in_the_page(few_specs, tmp_path):
    koch = few_specs / "koch-curve.yaml"
    koch.write_text(
        koch.read_text().replace("title: Koch curve", 'title: "<script>alert(1)</script>"')
    )
    gallery.build([few_specs], tmp_path / "out", jobs=1)
    page = (tmp_path / "out" / "index.html").read_text()
    assert "<script>alert" not in page and "&lt;script&gt;alert(1)&lt;/script&gt;" in page
    assert page.count("<script>") == 1  # the page's own, the filter's
    svg = (tmp_path / "out" / "koch-curve" / "koch-curve.svg").read_text()
    assert "<script>" not in svg


def test_one_failing_spec_is_reported_and_the_rest_render(few_specs, tmp_path):
    (few_specs / "broken.yaml").write_text("name: broken\naxiom: F\nrules: {F: 7}\n")
    (few_specs / "unbalanced.yaml").write_text("name: unbalanced\naxiom: F]\nrules: {}\n")
    result = gallery.build([few_specs], tmp_path / "out", jobs=2, accept_failures=True)
    assert sorted(e.name for e in result.failed) == ["broken", "unbalanced"]
    assert "rules -> F: 7 is not of type 'string'" in result.failed[0].error
    assert (tmp_path / "out" / "koch-curve" / "koch-curve.png").exists()
    assert "Failed" in (tmp_path / "out" / "index.html").read_text()


def test_a_folder_that_is_not_a_gallery_is_left_alone(few_specs, tmp_path):
    precious = tmp_path / "documents"
    precious.mkdir()
    (precious / "thesis.tex").write_text("years of work")
    with pytest.raises(LsysError, match="not a gallery"):
        gallery.build([few_specs], precious, jobs=1)
    assert (precious / "thesis.tex").read_text() == "years of work"


def test_an_interrupted_gallery_leaves_the_previous_one_intact(
    built_gallery, tmp_path, monkeypatch
):
    few_specs, out = built_gallery(FEW)
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}

    def interrupted(*_, **__):
        raise KeyboardInterrupt

    monkeypatch.setattr(gallery.make, "_write_index", interrupted)
    (few_specs / "algae.yaml").unlink()
    with pytest.raises(KeyboardInterrupt):
        gallery.build([few_specs], out, jobs=1)
    after = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert after == before
    left = [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]
    assert left == []  # no scratch folder, no lock file


@pytest.mark.parametrize(
    "stop", ["Ctrl-C once the old gallery is moved aside", "the new one cannot be moved in"]
)
def test_a_swap_stopped_halfway_puts_the_previous_gallery_back(
    built_gallery, tmp_path, monkeypatch, stop
):
    # Between the two renames there is no gallery at `out`: whatever stops the build there,
    # the previous one must come back, not be left in a scratch folder the next build removes.
    few_specs, out = built_gallery(FEW)
    before = _tree(out)
    replace = os.replace

    def stopped(source, target):
        if Path(source) == out and stop.startswith("Ctrl-C"):
            replace(source, target)
            raise KeyboardInterrupt
        if Path(source).name.startswith(".lsyspipe-staging") and stop.startswith("the new"):
            raise OSError(errno.EXDEV, os.strerror(errno.EXDEV))
        replace(source, target)

    monkeypatch.setattr(os, "replace", stopped)
    with pytest.raises(KeyboardInterrupt if stop.startswith("Ctrl-C") else LsysError):
        gallery.build([few_specs], out, jobs=1)  # nothing to render: straight to the swap
    monkeypatch.undo()
    assert _tree(out) == before
    left = [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]
    assert left == []


def test_a_build_interrupted_between_results_stops_its_workers_before_removing_its_staging(
    few_specs, tmp_path
):
    # Ctrl-C lands in the caller while it reports a finished spec and the other worker is
    # still drawing: that worker must be gone before the staging folder is removed, or what
    # it writes afterwards is left behind.
    def interrupted(entry, done, total):
        raise KeyboardInterrupt

    before = multiprocessing.active_children()  # none, unless a test before this one leaked
    with pytest.raises(KeyboardInterrupt):
        gallery.build([few_specs], tmp_path / "out", jobs=2, progress=interrupted)
    assert [p for p in multiprocessing.active_children() if p not in before] == []
    left = [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]
    assert left == []


def test_a_build_with_failures_keeps_the_previous_gallery_unless_asked(built_gallery):
    few_specs, out = built_gallery(FEW)
    before = (out / "gallery.json").read_bytes()
    (few_specs / "broken.yaml").write_text("name: broken\naxiom: F\nrules: {F: 7}\n")
    result = gallery.build([few_specs], out, jobs=2)
    assert not result.replaced and (out / "gallery.json").read_bytes() == before
    result = gallery.build([few_specs], out, jobs=2, accept_failures=True)
    assert result.replaced and "broken" in json.loads((out / "gallery.json").read_text())["failed"]


def test_a_spec_failing_its_checks_fails_the_build_and_writes_no_gallery(few_specs, tmp_path):
    # The gallery is a verdict: a spec that renders but fails its expect block is a failure.
    snowflake = few_specs / "koch-snowflake.yaml"
    snowflake.write_text((SPECS / snowflake.name).read_text().replace("angle: 60", "angle: 61"))
    out = tmp_path / "out"
    result = gallery.build([few_specs], out, jobs=2)
    [failed] = result.failed
    assert failed.name == "koch-snowflake" and failed.rendered and not failed.ok
    assert failed.status == "FAIL: checks closed, area_ratio"
    assert failed.problem.startswith("closed fails (expected true, measured false")
    assert not result.replaced and not out.exists()  # none existed: none is written
    result = gallery.build([few_specs], out, jobs=2, accept_failures=True)
    manifest = json.loads((out / gallery.MANIFEST).read_text())
    assert list(manifest["failed"]) == ["koch-snowflake"]
    assert "koch-snowflake" not in manifest["made_from"]
    page = (out / "index.html").read_text()
    assert 'class="card failed" id="spec-koch-snowflake"' in page
    assert "FAIL: checks closed, area_ratio" in page
    assert page.count('class="card failed"') == 1


def test_a_spec_without_checks_says_so_on_the_page(few_specs, tmp_path):
    (few_specs / "bare.yaml").write_text("name: bare\naxiom: F\nrules: {F: F+F}\n")
    gallery.build([few_specs], tmp_path / "out", jobs=2)
    page = (tmp_path / "out" / "index.html").read_text()
    assert '<td class="na">no checks</td>' in page and "0/0" not in page
    assert "No checks: its spec has no <code>expect</code> block." in page


def test_a_spec_over_its_time_budget_fails_alone(few_specs, tmp_path):
    limits = Limits(worker_seconds=0.001)
    result = gallery.build([few_specs], tmp_path / "out", jobs=2, limits=limits)
    assert all("time budget" in e.error for e in result.failed)


def test_two_specs_of_one_name_are_refused_before_any_work(few_specs, tmp_path):
    shutil.copy(few_specs / "algae.yaml", few_specs / "algae.yml")
    with pytest.raises(LsysError, match="are both named 'algae'"):
        gallery.build([few_specs], tmp_path / "out", jobs=1)


def test_scratch_folders_of_a_killed_build_are_removed_by_the_next(few_specs, tmp_path):
    left = tmp_path / ".lsyspipe-staging-out-abc123"
    (left / "koch-curve").mkdir(parents=True)
    gallery.build([few_specs], tmp_path / "out", jobs=1)
    assert not left.exists()


def test_a_second_build_into_the_same_folder_is_refused_while_one_runs(few_specs, tmp_path):
    out = tmp_path / "out"
    with gallery.folder.locked(out), pytest.raises(LsysError, match="another build is writing"):
        gallery.build([few_specs], out, jobs=1)


def test_a_rebuild_keeps_the_files_it_did_not_write_and_says_which(built_gallery):
    specs, out = built_gallery(("algae",))
    assert gallery.build([specs], out, jobs=1).kept == ()
    (out / "algae" / "algae-n3.svg").write_text("<svg/>")  # a render put there by hand
    (out / "NOTES.md").write_text("mine")
    (out / gallery.DIFF_FOLDER).mkdir()
    (out / gallery.DIFF_FOLDER / "algae.png").write_bytes(b"stale")  # the check's: dropped
    result = gallery.build([specs], out, jobs=1)
    assert result.kept == ("NOTES.md", "algae/algae-n3.svg")
    assert (out / "NOTES.md").read_text() == "mine"
    assert (out / "algae" / "algae-n3.svg").read_text() == "<svg/>"
    assert not (out / gallery.DIFF_FOLDER).exists()


def _tree(folder):
    """Every file under ``folder`` by its relative path, with its bytes."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def test_an_incremental_build_renders_only_what_changed_and_equals_a_full_one(
    built_gallery, tmp_path
):
    few_specs, out = built_gallery(FEW)
    koch = few_specs / "koch-curve.yaml"
    koch.write_text(koch.read_text().replace('stroke: "#1d3557"', 'stroke: "#9b2226"'))
    again = gallery.build([few_specs], out, jobs=2)
    assert again.rendered == ("koch-curve",)
    assert again.unchanged == ("algae", "binary-tree")
    full = gallery.build([few_specs], tmp_path / "full", jobs=2, full=True)
    assert len(full.rendered) == 3
    assert _tree(out) == _tree(tmp_path / "full")


def test_a_change_to_lsyspipe_or_its_toolchain_renders_every_spec(built_gallery, monkeypatch):
    few_specs, out = built_gallery(FEW)
    assert len(gallery.build([few_specs], out, jobs=2).unchanged) == 3
    monkeypatch.setattr(digests, "code_digest", lambda: "another version of lsyspipe")
    assert len(gallery.build([few_specs], out, jobs=2).rendered) == 3
    monkeypatch.setattr(digests, "toolchain", lambda: {"numpy": "another numpy"})
    assert len(gallery.build([few_specs], out, jobs=2).rendered) == 3


def test_a_deleted_spec_leaves_the_gallery_and_its_manifest(built_gallery):
    few_specs, out = built_gallery(FEW)
    (few_specs / "algae.yaml").unlink()
    result = gallery.build([few_specs], out, jobs=2)
    assert result.removed == ("algae",) and not result.rendered
    manifest = json.loads((out / gallery.MANIFEST).read_text())
    assert (
        sorted(manifest["specs"]) == sorted(manifest["made_from"]) == ["binary-tree", "koch-curve"]
    )
    assert not (out / "algae").exists()


def test_check_renders_only_the_specs_whose_inputs_changed_and_full_compares_all(built_gallery):
    few_specs, out = built_gallery(FEW)
    report = regress.check([few_specs], out, jobs=2)
    assert (report.ok, report.compared, report.unchanged) == (True, 0, 3)
    koch = few_specs / "koch-curve.yaml"
    koch.write_text(koch.read_text().replace("iterations: 5", "iterations: 4"))
    report = regress.check([few_specs], out, jobs=2)
    assert (report.compared, report.unchanged) == (1, 2)
    assert [(c.name, c.kind) for c in report.changes] == [("koch-curve", "changed")]
    report = regress.check([few_specs], out, jobs=2, full=True)
    assert (report.compared, report.unchanged) == (3, 0)


@pytest.mark.slow
@pytest.mark.parametrize("sent", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_to_the_process_group_stops_a_build_within_a_second_leaving_the_gallery(
    tmp_path, sent
):
    # What Ctrl-C on a terminal does (SIGINT to the whole group), or a CI runner cancelling
    # the job (SIGTERM); SIGINT is ignored where the build starts, as for a background job.
    out = tmp_path / "out"
    specs = tmp_path / "specs"
    shutil.copytree(SPECS, specs)
    shutil.copytree(ROOT / "outputs", out)  # the committed gallery, made by this code
    before = _tree(out)
    command = [sys.executable, "-m", "lsyspipe", "gallery", str(specs), "-o", str(out), "--full"]
    process = subprocess.Popen(
        command,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN),
    )
    assert process.stderr.readline().startswith(b"[1/")  # the build is under way
    os.killpg(process.pid, sent)
    sent_at = time.monotonic()
    assert process.wait(timeout=10) == 128 + sent
    assert time.monotonic() - sent_at < 1.0
    assert process.stderr.read().decode().splitlines()[-1] == "interrupted"
    assert _tree(out) == before
    assert not [
        p.name
        for p in tmp_path.iterdir()
        if p.name.startswith(".lsyspipe-") and not p.name.endswith(".lock")
    ]


def test_a_damaged_manifest_or_metrics_file_means_render_again_never_a_crash(built_gallery):
    specs, out = built_gallery(FEW)
    (out / "algae" / "metrics.json").write_text("{not json")
    result = gallery.build([specs], out, jobs=2)
    assert result.rendered == ("algae",)
    (out / gallery.MANIFEST).write_bytes(b"\xff\xfe")
    assert len(gallery.build([specs], out, jobs=2).rendered) == 3


def test_a_gallery_worker_draws_from_the_text_its_caller_loaded_without_jsonschema(tmp_path):
    """The caller loads each spec (jsonschema and all); its worker builds it from the text
    without asking the schema again, so the workers never import jsonschema."""
    script = (
        "import sys\n"
        "from lsyspipe import gallery\n"
        f"path = {str(SPECS / 'koch-curve.yaml')!r}\n"
        f"folder = {str(tmp_path)!r}\n"
        "entry = gallery.entry.render_one(path, open(path).read(), folder, gallery.entry.Task())\n"
        "assert entry.ok, entry.error\n"
        "assert 'jsonschema' not in sys.modules\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_a_system_that_draws_nothing_shows_its_words_not_empty_pictures(few_specs, tmp_path):
    gallery.build([few_specs], tmp_path / "out", jobs=2)
    page = (tmp_path / "out" / "index.html").read_text()
    card = page[page.index('id="spec-algae"') :].split("</article>")[0]
    assert "<img" not in card and "It draws nothing: its words are the fractal." in card
    assert "<td>0</td><td>1</td><td><code>A</code></td>" in card
    assert "<td>7</td><td>34</td><td><code>ABAABABAABAABABAABABAABAABABAABAAB</code>" in card
    metrics = json.loads((tmp_path / "out" / "koch-curve" / "metrics.json").read_text())
    assert metrics["words"] is None  # a drawing shows its pictures


def test_the_page_shows_weights_and_empty_successors_and_can_be_searched(tmp_path):
    specs = tmp_path / "specs"
    specs.mkdir()
    (specs / "choices.yaml").write_text(
        "name: choices\naxiom: FX\nrules:\n  F:\n    - {successor: F+F, weight: 3}\n"
        "    - {successor: F-F, weight: 1}\n  X: ''\n"
    )
    gallery.build([specs], tmp_path / "out", jobs=1)
    page = (tmp_path / "out" / "index.html").read_text()
    assert "<code>F → F+F (0.75) | F-F (0.25)</code>" in page
    assert "<code>X → ε</code>" in page
    assert '<input id="filter" type="search"' in page
    assert '<a href="#spec-choices" data-spec="choices">choices</a>' in page


def test_the_plots_are_readable_and_draw_no_fit_where_a_measure_does_not_apply(
    few_specs, tmp_path, monkeypatch
):
    from types import SimpleNamespace

    from PIL import Image

    from lsyspipe.pictures import chart
    from lsyspipe.spec import load_spec

    shutil.copy(SPECS / "koch-snowflake.yaml", few_specs)
    gallery.build([few_specs], tmp_path / "out", jobs=2)
    with Image.open(tmp_path / "out" / "koch-snowflake" / "koch-snowflake-plot.png") as plot:
        assert plot.width >= 900
    assert chart.FONT_SIZE >= 11 and chart.SMALL_FONT_SIZE >= 11
    drawn = {}
    monkeypatch.setattr(chart, "png", lambda *panels, **_: drawn.setdefault("panels", panels))
    for name in ("koch-snowflake", "binary-tree"):
        metrics = json.loads((tmp_path / "out" / name / "metrics.json").read_text())
        rows = [SimpleNamespace(**row) for row in metrics["rows"]]
        drawn.clear()
        gallery.entry.plot(load_spec(few_specs / f"{name}.yaml"), rows, metrics)
        if name == "binary-tree":  # no connected path: no divider panel at all
            assert [p.title for p in drawn["panels"]] == ["length over the iterations"]
            continue
        lengths, divider = drawn["panels"]  # the snowflake's divider fit is poor
        assert divider.title == "divider: D does not apply" and len(divider.series) == 1
        assert divider.invert_x == lengths.invert_x  # finer to the right in both
