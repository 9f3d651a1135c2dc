"""The benchmark suite runs (small cases, one run each): it must not rot between the times
someone measures with it. Nothing here is timed."""

import importlib.util
import json
import sys

import pytest

from .conftest import ROOT


def has_vpype():
    return importlib.util.find_spec("vpype") is not None


def load_bench():
    spec = importlib.util.spec_from_file_location("bench", ROOT / "benchmarks" / "bench.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["bench"] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_the_quick_benchmark_runs_every_stage_and_writes_json(tmp_path, capsys):
    bench = load_bench()
    out = tmp_path / "bench.json"
    assert bench.main(["--quick", "--repeat", "1", "--no-npm", "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    data = json.loads(out.read_text())
    stages = {(row["case"], row["stage"]) for row in data["rows"]}
    for name, n in bench.QUICK_CASES:
        for stage in ("expansion", "interpretation", "length", "svg", "png"):
            assert (f"{name} n={n}", stage) in stages
            assert f"{name} n={n}" in printed
    for row in data["rows"]:
        if row["stage"] in ("interpretation", "drawing"):
            assert row["extra"]["max_difference_over_size"] < 1e-9
        if row["stage"] == "png":
            assert row["extra"]["rms_against_cairosvg"] <= 2.0
    assert ("fractal-plant n=4", "drawing") in stages  # composed where it applies
    for name, n in bench.QUICK_PARAMETRIC_CASES:  # the pen against the plain loop
        assert (f"{name} n={n}", "parametric drawing") in stages
    for name, n in bench.QUICK_PLOT_CASES:  # a plotter's page, where vpype is installed
        assert (f"{name} n={n}", "plot, SVG for a pen plotter") in stages or not has_vpype()


def test_the_baselines_agree_with_lsyspipe_on_a_small_plant():
    bench = load_bench()
    word = bench.char_loop("X", {"X": "F+[[X]-X]-F[-FX]+X", "F": "FF"}, 3)
    actions = {"F": [("draw", 0.0)], "+": [("left", 0.0)], "-": [("right", 0.0)]}
    actions |= {"[": [("push", 0.0)], "]": [("pop", 0.0)]}
    segments, _ = bench.turtle_loop(word, actions, 25.0, 65.0, 1.0)
    assert len(segments) == word.count("F")
    assert abs(bench.length_loop(segments) - len(segments)) < 1e-9


def test_paired_timing_takes_the_runs_of_ours_and_the_baselines_in_turn():
    bench = load_bench()
    order = []
    ours, base = bench.paired(
        lambda: order.append("ours") or 1, 3, lambda: order.append("base") or 2, 2
    )
    assert order == ["ours", "base", "ours", "base", "ours"]
    assert (ours.runs, ours.result, base.runs, base.result) == (3, 1, 2, 2)
    alone, none = bench.paired(lambda: order.append("alone"), 2)
    assert none is None and alone.runs == 2 and order[-2:] == ["alone", "alone"]
