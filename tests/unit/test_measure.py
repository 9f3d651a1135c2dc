import json
import math

import numpy as np
import pytest

from lsyspipe import pipeline
from lsyspipe.drawing import drawer
from lsyspipe.drawing.drawer import interpret
from lsyspipe.drawing.geometry import Geometry
from lsyspipe.measurement import dimensions, measure, predict
from lsyspipe.spec import load_spec, loads

from ..conftest import SPECS

SNOWFLAKE = loads("name: s\naxiom: F--F--F\nrules: {F: F+F--F+F}\nangle: 60\nscale: 1/3")
DRAGON = loads("name: d\naxiom: FX\nrules: {X: X+YF+, Y: -FX-Y}\nscale: 1/sqrt(2)")


def polyline(points) -> Geometry:
    p = np.asarray(points, dtype=float)
    return Geometry.from_segments(np.stack([p[:-1], p[1:]], axis=1))


def test_area_of_the_unit_square_and_closure():
    square = polyline([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]])
    assert measure.is_closed(square)
    assert measure.area(square) == 1.0


def test_an_open_curve_has_no_area():
    open_curve = polyline([[0, 0], [1, 0], [1, 1]])
    assert not measure.is_closed(open_curve)
    assert measure.area(open_curve) is None


def test_box_dimension_of_a_straight_line_is_one():
    line = polyline(np.stack([np.linspace(0, 1, 1025), np.zeros(1025)], axis=1))
    fit = measure.box_dimension(line)
    assert fit.value == pytest.approx(1.0, abs=0.02) and fit.r_squared > 0.999


def test_box_dimension_of_a_filled_square_is_two():
    rows = []
    for i, y in enumerate(np.linspace(0, 1, 257)):  # a serpentine through 257 rows
        xs = np.linspace(0, 1, 257)
        rows.append(np.stack([xs if i % 2 == 0 else xs[::-1], np.full(257, y)], axis=1))
    fit = measure.box_dimension(polyline(np.concatenate(rows)))
    assert fit.value == pytest.approx(2.0, abs=0.05)


def test_divider_dimension_of_a_straight_line_is_one():
    line = polyline(np.stack([np.linspace(0, 1, 1025), np.zeros(1025)], axis=1))
    assert measure.divider_dimension(line).value == pytest.approx(1.0, abs=1e-6)


def test_divider_does_not_apply_to_branching_drawings():
    tree = Geometry.from_segments(np.array([[[0, 0], [0, 1]], [[0, 0], [1, 0]]], float))
    assert measure.divider_dimension(tree) is None


def test_similarity_dimension_applies_to_edge_rewriting_only():
    assert predict.similarity_dimension(SNOWFLAKE).value == pytest.approx(math.log(4) / math.log(3))
    dragon = predict.similarity_dimension(DRAGON)
    assert dragon.value is None and "node rewriting: X, Y" in dragon.reason
    mixed = loads("name: m\naxiom: F\nrules: {F: F-G+F, G: GG}\nscale: 1/2")
    assert "different numbers (F: 3, G: 2)" in predict.similarity_dimension(mixed).reason
    flat = loads("name: f\naxiom: F\nrules: {F: FF}")
    assert "does not shrink" in predict.similarity_dimension(flat).reason


def test_predicted_length_ratio_is_exact_or_a_closed_form():
    assert predict.predicted_length_ratio(SNOWFLAKE, 3) == (pytest.approx(4 / 3), "4/3")
    value, form = predict.predicted_length_ratio(DRAGON, 4)
    assert form == "2 * (1/sqrt(2))" and value == pytest.approx(math.sqrt(2))


def test_measure_rows_of_the_snowflake():
    rows = measure.measure(SNOWFLAKE, 3)
    assert [r.segments for r in rows] == [3, 12, 48, 192]
    assert [r.symbols for r in rows] == [7, 28, 112, 448]
    assert all(r.closed for r in rows)
    assert rows[0].area == pytest.approx(math.sqrt(3) / 4)
    assert rows[1].area_ratio == pytest.approx(4 / 3)  # three triangles of 1/9 added
    assert set(rows[0].as_json()) >= {
        "n",
        "symbols",
        "segments",
        "length",
        "length_ratio",
        "predicted_length_ratio",
        "closed",
        "area",
    }


def test_measuring_an_empty_drawing_says_so_with_nothing_invented():
    algae = loads("name: a\naxiom: A\nrules: {A: AB, B: A}")
    rows = measure.measure(algae, 3, dimension=True)
    assert [r.symbols for r in rows] == [1, 2, 3, 5]
    assert all(r.segments == 0 and r.length_ratio is None and r.box_dimension is None for r in rows)


def test_a_streamed_drawing_that_jumps_is_closed_but_encloses_no_area():
    # Out along two steps, then back by a move and a step: it ends where it began.
    spec = loads("name: j\naxiom: FF|fF\nrules: {}")
    whole = measure.Measured.of(5, interpret(spec, b"FF|fF", 0))
    streamed = measure.follow(drawer.plan(spec, 0, stream_above=0), 0, chunk=1)
    assert whole.closed and streamed.closed
    assert whole.area is None and streamed.area is None
    assert streamed.segments == 3 and streamed.length == 3.0


def _divider_of(name):
    spec = load_spec(SPECS / f"{name}.yaml")
    return measure.divider_dimension(pipeline.draw(spec, spec.iterations))


def test_the_divider_does_not_apply_to_a_curve_that_touches_itself():
    fit = _divider_of("heighway-dragon")
    assert not fit.applies and "touches itself" in fit.caveat and fit.shown() == "n/a"


def test_the_divider_of_a_space_filling_curve_is_a_poor_fit_not_a_dimension():
    fit = _divider_of("hilbert-curve")  # it fills the plane; the divider says about 1.6
    assert fit.r_squared < measure.MIN_DIVIDER_R_SQUARED
    assert not fit.applies and fit.caveat.startswith("poor fit: r² = ")


def test_a_divider_fit_that_applies_measures_the_similarity_dimension():
    fit = _divider_of("gosper-island")
    assert fit.applies and fit.shown() == f"{fit.value:.4f}"
    assert fit.value == pytest.approx(math.log(3) / math.log(7) * 2, abs=0.01)


def test_measure_says_which_dimensions_do_not_apply_in_the_table_the_notes_and_json(capsys):
    from lsyspipe import cli

    spec = str(SPECS / "hilbert-curve.yaml")
    assert cli.main(["measure", spec, "--dimension"]) == 0
    out, err = capsys.readouterr()
    assert out.splitlines()[-1].rstrip().endswith("n/a")
    assert "note: n/a at n = 6: divider dimension: poor fit: r² = " in err
    assert cli.main(["measure", spec, "--dimension", "--json"]) == 0
    last = json.loads(capsys.readouterr().out)[-1]
    assert last["divider_dimension_fit"]["applies"] is False
    assert last["divider_dimension_fit"]["caveat"].startswith("poor fit")


#: A path whose steps span twelve orders of magnitude: a step of 1, then steps of 1e-6 and
#: 1e-12 (what a fuzzed parametric spec drew, and measured for 30 to 40 seconds).
SPANNING = polyline(
    [[0, 0], [1, 0], [1, 1e-6], [1 - 1e-6, 1e-6], [1 - 1e-6, 2e-6]]
    + [[1 - 1e-6 - k * 1e-12, 2e-6] for k in range(1, 4)]
)


def test_the_box_count_of_a_drawing_of_many_scales_is_bounded_before_counting(monkeypatch):
    counted = []
    crossed = dimensions._Boxes.boxes

    def spied(boxes, eps, offset):
        counted.append(len(boxes.points) // boxes.stride)  # pieces, for a grid
        return crossed(boxes, eps, offset)

    monkeypatch.setattr(dimensions._Boxes, "boxes", spied)
    fit = measure.box_dimension(SPANNING)
    assert fit is not None and fit.value == pytest.approx(1, abs=0.01)
    assert 0 < sum(counted) <= dimensions.MAX_BOX_WORK
    assert fit.smallest >= dimensions.FINEST_BOX * 1  # the drawing's size is 1


def test_the_divider_walks_of_a_drawing_of_many_scales_take_at_most_their_budget(monkeypatch):
    walked = []
    walk = dimensions._divider_walk

    def spied(path, ruler):
        steps = walk(path, ruler)
        walked.append(steps)
        return steps

    monkeypatch.setattr(dimensions, "_divider_walk", spied)
    measure.divider_lengths(SPANNING)
    assert 0 < sum(walked) <= dimensions.MAX_DIVIDER_STEPS
