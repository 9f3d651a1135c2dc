"""The one place that chooses the drawer, and a drawing's plan: checked once, then trusted."""

import pytest

from lsyspipe.drawing import drawer
from lsyspipe.errors import ExpansionLimitError
from lsyspipe.limits import Limits
from lsyspipe.rewriting import budget, growth, rewrite
from lsyspipe.spec import load_spec

from ..conftest import SPECS


@pytest.mark.parametrize(
    ("name", "chosen"),
    [
        ("koch-curve", "compose"),
        ("stochastic-plant", "turtle"),
        ("hogeweg-hesper-a", "turtle"),
        ("monopodial-tree", "pen"),
    ],
)
def test_each_spec_has_its_drawer(name, chosen):
    assert drawer.choose(load_spec(SPECS / f"{name}.yaml")) == chosen


def test_a_word_too_long_to_hold_is_streamed_where_it_can_be():
    koch = load_spec(SPECS / "koch-curve.yaml")
    assert drawer.choose(koch, 4**12, stream_above=4**10) == "stream"
    assert drawer.choose(koch, 4**9, stream_above=4**10) == "compose"
    plant = load_spec(SPECS / "stochastic-plant.yaml")  # a stochastic word is not streamed
    assert drawer.choose(plant, 10**9, stream_above=10) == "turtle"


def test_a_plan_is_checked_once_and_the_drawing_trusts_it(monkeypatch):
    koch = load_spec(SPECS / "koch-curve.yaml")
    planned = drawer.plan(koch, 6)
    assert (planned.depth, planned.drawer) == (6, "compose")
    assert planned.symbols == growth.max_word_length(koch, 6)[0]

    def checked(*_, **__):
        raise AssertionError("a budget checked again")

    for name in ("check_budget", "check_depth", "check_memory", "check_requested"):
        monkeypatch.setattr(budget, name, checked)
    assert drawer.drawing(planned)[1].segment_count == 4**6
    plant = load_spec(SPECS / "fractal-plant.yaml")
    monkeypatch.undo()
    planned = drawer.plan(plant, 4)
    for name in ("check_budget", "check_depth", "check_memory", "check_requested"):
        monkeypatch.setattr(budget, name, checked)
    assert planned.drawer == "compose"
    stochastic = load_spec(SPECS / "stochastic-plant.yaml")
    monkeypatch.undo()
    planned = drawer.plan(stochastic, 3)
    monkeypatch.setattr(rewrite, "check_budget", checked)
    counts = [symbols for symbols, _ in drawer.drawings(planned)]
    assert counts == [len(rewrite.expand_checked(stochastic, n, Limits())) for n in range(4)]


def test_a_plan_over_the_limits_is_refused_with_the_deepest_that_fits():
    koch = load_spec(SPECS / "koch-curve.yaml")
    with pytest.raises(ExpansionLimitError) as caught:
        drawer.plan(koch, 9, limits=Limits(max_symbols=100_000))
    fits = caught.value.advice.fits
    assert growth.word_length(koch, fits) <= 100_000 < growth.word_length(koch, fits + 1)
    assert caught.value.budget == 100_000
    assert drawer.plan(koch, limits=Limits(), ahead=1).ahead == 1
