"""Sweeps: the file and its located mistakes, the variants, the rows (the same bytes on
every run, reused when unchanged, kept when interrupted), the cost refusal, and the same
rows from a real Dask cluster on 127.0.0.1 (a LocalCluster of processes, and a scheduler
and workers started by Dask's own commands), one of whose workers is killed mid-sweep."""

import os
import shutil
import signal
import subprocess
import sys
import time

import pytest

from lsyspipe import pipeline
from lsyspipe.errors import LsysError, SpecValidationError
from lsyspipe.rewriting import growth
from lsyspipe.sweep import model, run

from ..conftest import ROOT, SPECS
from ..live import HOST, free_port, wait_for

SWEEPS = ROOT / "sweeps"


def write_sweep(folder, text, name="s"):
    path = folder / f"{name}.yaml"
    path.write_text(text.replace("SPECS", str(SPECS)))
    return path


KOCH = """name: s
spec: SPECS/koch-curve.yaml
vary:
  iterations: {from: 0, to: 5, step: 1}
measure: [segments]
expect:
  segments: {value: "4^iterations"}
"""


def test_a_sweep_s_mistakes_are_located_as_a_spec_s_are(tmp_path):
    bad = write_sweep(
        tmp_path,
        "name: s\nspec: SPECS/koch-curve.yaml\nvary:\n  thet: [1, 2]\n  angle: {from: 1}\n"
        "expect:\n  segments: {value: '4^m'}\n",
    )
    with pytest.raises(SpecValidationError) as refused:
        model.load_sweep(bad)
    said = [str(p) for p in refused.value.problems]
    assert any(s.startswith(f"{bad}:5:10: vary -> angle:") for s in said), said
    bad.write_text(bad.read_text().replace("  angle: {from: 1}\n", ""))
    with pytest.raises(SpecValidationError) as refused:
        model.load_sweep(bad)
    said = [str(p) for p in refused.value.problems]
    assert any(f"{bad}:4:" in s and "'thet' is neither a constant of the spec" in s for s in said)
    assert any("unknown name 'm'" in s for s in said)


def test_a_grid_is_every_combination_the_first_name_slowest_and_samples_are_seeded(tmp_path):
    grid = model.load_sweep(
        write_sweep(
            tmp_path,
            "name: s\nspec: SPECS/cesaro-torn-square.yaml\nvary:\n"
            "  theta: {from: 60, to: 65, step: 2.5}\n  seed: [1, 2]\n",
        )
    )
    assert [v.values for v in grid.variants()] == [
        {"theta": t, "seed": s} for t in (60, 62.5, 65) for s in (1, 2)
    ]
    assert grid.spec_of(grid.variants()[1])["constants"] == {"theta": 60}
    sampled = (
        "name: s\nspec: SPECS/koch-curve.yaml\nvary:\n"
        "  angle: {from: 50, to: 70, samples: 5, seed: 3}\n"
    )
    first = [v.values["angle"] for v in model.load_sweep(write_sweep(tmp_path, sampled)).variants()]
    again = [v.values["angle"] for v in model.load_sweep(write_sweep(tmp_path, sampled)).variants()]
    assert first == again and len(set(first)) == 5 and all(50 <= a <= 70 for a in first)


def test_the_rows_are_the_same_bytes_on_every_run_and_reused_where_unchanged(tmp_path):
    path = write_sweep(tmp_path, KOCH)
    done = pipeline.sweep(path, tmp_path / "a", jobs=2)
    again = pipeline.sweep(path, tmp_path / "b", jobs=1)
    a = (tmp_path / "a" / "s" / "results.csv").read_bytes()
    assert a == (tmp_path / "b" / "s" / "results.csv").read_bytes()
    assert (done.reused, again.reused, done.failed) == (0, 0, [])
    assert a.decode().splitlines()[2] == "1,1,4,4,true,,true"
    rerun = pipeline.sweep(path, tmp_path / "a", jobs=2)
    assert rerun.reused == 6 and (tmp_path / "a" / "s" / "results.csv").read_bytes() == a
    write_sweep(tmp_path, KOCH.replace("to: 5", "to: 6"))  # one more variant
    assert pipeline.sweep(path, tmp_path / "a", jobs=2).reused == 6
    for made in ("index.html", "segments-by-iterations.png", "timings.json"):
        assert (tmp_path / "a" / "s" / made).is_file()
    # A thumbnail a variant, named by its digest: those of the variants swept, no others.
    thumbs = sorted(p.name for p in (tmp_path / "a" / "s" / "thumbs").iterdir())
    assert len(thumbs) == 7 and all(name.endswith(".png") for name in thumbs)


def test_a_failing_expectation_fails_the_sweep_naming_its_variants(tmp_path, capsys):
    from lsyspipe import cli

    path = write_sweep(
        tmp_path, KOCH.replace("4^iterations", "4^iterations + 0^((iterations - 3)^2)")
    )
    assert cli.main(["sweep", str(path), "-o", str(tmp_path / "out"), "--jobs", "1"]) == 1
    assert "failed: 1 variant (3)" in capsys.readouterr().err


def test_a_sweep_over_the_budget_is_refused_before_any_work_naming_the_variant(
    tmp_path, monkeypatch
):
    monkeypatch.setattr(run, "_locally", lambda jobs: pytest.fail("ran before refusing"))
    path = write_sweep(tmp_path, KOCH.replace("to: 5", "to: 30"))
    with pytest.raises(
        LsysError, match=r"variant iterations = 13: .*lower iterations to at most 12"
    ):
        pipeline.sweep(path, tmp_path / "out")
    write_sweep(tmp_path, KOCH.replace("to: 5", "to: 10"))
    koch = pipeline.load(SPECS / "koch-curve.yaml")
    total = sum(growth.word_length(koch, n) for n in range(11))
    with pytest.raises(
        LsysError, match=f"its 11 variants come to {total:,} symbols, over the budget"
    ):
        pipeline.sweep(path, tmp_path / "out", limits=pipeline.Limits(max_sweep_symbols=10**6))


@pytest.mark.slow
def test_ctrl_c_exits_130_keeping_the_finished_rows_which_a_rerun_reuses(tmp_path):
    path = write_sweep(
        tmp_path, KOCH.replace("to: 5", "to: 11").replace("[segments]", "[segments, box_dimension]")
    )
    out = tmp_path / "out"
    command = [sys.executable, "-m", "lsyspipe", "sweep", str(path), "-o", str(out), "--jobs", "1"]
    process = subprocess.Popen(command, stderr=subprocess.PIPE, text=True)
    assert process.stderr.readline().startswith("[1/12]")
    process.send_signal(signal.SIGINT)
    start = time.monotonic()
    assert process.wait(timeout=10) == 130 and time.monotonic() - start < 1.0  # 0.1 to 0.2 s
    kept = (out / "s" / "results.csv").read_text().splitlines()
    assert 2 <= len(kept) < 13  # the header and the rows finished
    rerun = pipeline.sweep(path, out, jobs=2)
    assert rerun.reused >= len(kept) - 1 and len(rerun.rows) == 12


@pytest.mark.parametrize("path", sorted(SWEEPS.glob("*.yaml")), ids=lambda p: p.stem)
@pytest.mark.slow
def test_a_bundled_sweep_holds_and_its_committed_page_is_what_it_makes(path, tmp_path):
    done = pipeline.sweep(path, tmp_path, jobs=2)
    assert done.failed == [] and done.rows
    committed = ROOT / "outputs" / "sweeps" / done.folder.name
    assert (committed / "results.csv").read_bytes() == (done.folder / "results.csv").read_bytes()
    from lsyspipe.sweep import report

    as_in_a_gallery = report.write_report(
        model.load_sweep(path), done.folder, done.rows, done.found, "../../index.html"
    )
    assert (committed / "index.html").read_bytes() == as_in_a_gallery.read_bytes()
    page = (ROOT / "outputs" / "index.html").read_text("utf-8")
    assert f'<a href="sweeps/{done.folder.name}/index.html">' in page


def test_a_gallery_links_each_sweep_s_page_and_a_failing_sweep_fails_it(tmp_path):
    from lsyspipe import gallery
    from lsyspipe.sweep import report

    specs = tmp_path / "specs"
    specs.mkdir()
    shutil.copy(SPECS / "koch-curve.yaml", specs)
    sweep = write_sweep(tmp_path, KOCH)

    def families(folder, previous):
        return report.into_gallery([sweep], folder, previous, jobs=1)

    out = tmp_path / "gallery"
    built = gallery.build([specs], out, jobs=1, families=families)
    assert built.replaced and [(f.name, f.variants, f.ok) for f in built.families] == [
        ("s", 6, True)
    ]
    page = (out / "index.html").read_text("utf-8")
    assert '<a href="sweeps/s/index.html">' in page and "6 variants, all as expected" in page
    assert '<a href="../../index.html">' in (out / "sweeps" / "s" / "index.html").read_text()
    assert not (out / "sweeps" / "s" / "timings.json").exists()  # the same on every run
    rows = (out / "sweeps" / "s" / "results.csv").read_bytes()
    sweep.write_text(sweep.read_text().replace('"4^iterations"', '"4^iterations + 1"'))
    failed = gallery.build([specs], out, jobs=1, families=families)
    assert not failed.replaced and [f.failed for f in failed.families] == [(0, 1, 2, 3, 4, 5)]
    assert (out / "sweeps" / "s" / "results.csv").read_bytes() == rows  # the gallery kept
    accepted = gallery.build([specs], out, jobs=1, families=families, accept_failures=True)
    assert accepted.replaced and "FAIL: 6 of 6 variants" in (out / "index.html").read_text()


def test_a_gallery_keeps_a_sweep_s_page_made_from_the_same_inputs(tmp_path, monkeypatch):
    from lsyspipe import gallery
    from lsyspipe.limits import DEFAULT, Limits
    from lsyspipe.sweep import report, run

    specs = tmp_path / "specs"
    specs.mkdir()
    shutil.copy(SPECS / "koch-curve.yaml", specs)
    sweep = write_sweep(tmp_path, KOCH)
    limits = [DEFAULT]

    def families(folder, previous):
        return report.into_gallery([sweep], folder, previous, jobs=1, limits=limits[0])

    def pages():
        return {p.relative_to(out): p.read_bytes() for p in (out / "sweeps").rglob("*.*")}

    out = tmp_path / "gallery"
    gallery.build([specs], out, jobs=1, families=families)
    page = pages()
    runs = []
    real_run = run.run
    monkeypatch.setattr(run, "run", lambda *a, **k: runs.append(1) or real_run(*a, **k))
    again = gallery.build([specs], out, jobs=1, families=families)
    assert runs == [] and [(f.name, f.variants, f.ok) for f in again.families] == [("s", 6, True)]
    assert pages() == page  # the page kept, byte for byte
    assert '<a href="sweeps/s/index.html">' in (out / "index.html").read_text("utf-8")
    limits[0] = Limits(max_sweep_symbols=DEFAULT.max_sweep_symbols - 1)  # other limits: run
    gallery.build([specs], out, jobs=1, families=families)
    sweep.write_text(sweep.read_text() + "title: Another title\n")  # another page: run
    retitled = gallery.build([specs], out, jobs=1, families=families)
    assert runs == [1, 1] and [f.title for f in retitled.families] == ["Another title"]
    assert "Another title" in (out / "sweeps" / "s" / "index.html").read_text("utf-8")


# --- Dask: a real scheduler and workers, on 127.0.0.1 -------------------------------------


def _killing_one_worker(after=1):
    """A progress callback that kills one of the cluster's worker processes (SIGKILL, as
    the kernel's out-of-memory killer would) once ``after`` variants have come back."""
    from distributed import get_client

    killed = []

    def progress(done, total, variant, ok):
        if done >= after and not killed:
            pids = get_client().run(os.getpid)  # the workers', by address
            pid = sorted(pids.values())[-1]
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    return progress, killed


PLANTS = """name: s
spec: SPECS/stochastic-plant.yaml
vary:
  seed: {from: 0, to: 23, step: 1}
measure: [height, segments]
"""


@pytest.mark.slow
def test_a_local_dask_cluster_gives_the_local_rows_also_when_a_worker_dies(tmp_path):
    pytest.importorskip("distributed")
    path = write_sweep(tmp_path, PLANTS)
    pipeline.sweep(path, tmp_path / "here", jobs=2)
    expected = (tmp_path / "here" / "s" / "results.csv").read_bytes()
    pipeline.sweep(path, tmp_path / "dask", jobs=2, dask="local")
    assert (tmp_path / "dask" / "s" / "results.csv").read_bytes() == expected
    progress, killed = _killing_one_worker()
    pipeline.sweep(path, tmp_path / "killed", jobs=2, dask="local", progress=progress)
    assert killed, "no worker was killed"
    assert (tmp_path / "killed" / "s" / "results.csv").read_bytes() == expected


@pytest.mark.slow
def test_a_scheduler_and_workers_started_by_dask_s_commands_give_the_local_rows(tmp_path):
    pytest.importorskip("distributed")
    dask = shutil.which("dask", path=os.path.dirname(sys.executable)) or shutil.which("dask")
    if dask is None:
        pytest.fail("the dask command is missing (pip install 'lsyspipe[dask]')")
    path = write_sweep(tmp_path, PLANTS)
    pipeline.sweep(path, tmp_path / "here", jobs=2)
    expected = (tmp_path / "here" / "s" / "results.csv").read_bytes()
    port = free_port()
    address = f"tcp://{HOST}:{port}"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    scheduler = subprocess.Popen(
        [dask, "scheduler", "--host", HOST, "--port", str(port), "--no-dashboard"], **quiet
    )
    workers = subprocess.Popen(
        [
            dask,
            "worker",
            address,
            "--nworkers",
            "2",
            "--nthreads",
            "1",
            "--host",
            HOST,
            "--no-dashboard",
        ],
        **quiet,
    )
    try:
        from distributed import Client

        with Client(address, timeout=30) as client:
            assert wait_for(lambda: len(client.scheduler_info()["workers"]) == 2, seconds=30)
        pipeline.sweep(path, tmp_path / "tcp", dask=address)
        assert (tmp_path / "tcp" / "s" / "results.csv").read_bytes() == expected
    finally:
        for process in (workers, scheduler):
            process.send_signal(signal.SIGINT)
        for process in (workers, scheduler):
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()
