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


@pytest.mark.parametrize(
    ("name", "n", "chosen"),
    [
        ("koch-curve", 6, "compose"),
        ("stochastic-plant", 3, "turtle"),
        ("monopodial-tree", 8, "pen"),
    ],
)
def test_a_plan_is_checked_once_and_the_drawing_trusts_it(monkeypatch, name, n, chosen):
    spec = load_spec(SPECS / f"{name}.yaml")
    planned = drawer.plan(spec, n)
    assert (planned.depth, planned.drawer) == (n, chosen)
    if spec.predictable:
        assert planned.symbols == growth.max_word_length(spec, n)[0]

    def checked(*_, **__):
        raise AssertionError("a budget checked again")

    for module, check in [(budget, c) for c in ("check_depth", "check_memory", "check_requested")]:
        monkeypatch.setattr(module, check, checked)
    monkeypatch.setattr(budget, "check_budget", checked)
    monkeypatch.setattr(rewrite, "check_budget", checked)
    drawn = list(drawer.drawings(planned))
    assert len(drawn) == n + 1 and drawn[-1][1] is not None
    assert drawer.drawing(planned)[1].segment_count == drawn[-1][1].segment_count


def test_a_plan_over_the_limits_is_refused_with_the_deepest_that_fits():
    koch = load_spec(SPECS / "koch-curve.yaml")
    with pytest.raises(ExpansionLimitError) as caught:
        drawer.plan(koch, 9, limits=Limits(max_symbols=100_000))
    fits = caught.value.advice.fits
    assert growth.word_length(koch, fits) <= 100_000 < growth.word_length(koch, fits + 1)
    assert caught.value.budget == 100_000
    assert drawer.plan(koch, limits=Limits(), ahead=1).ahead == 1


def test_a_stochastic_word_is_drawn_only_within_the_memory_it_turned_out_to_need():
    plant = load_spec(SPECS / "stochastic-plant.yaml")
    made = len(rewrite.expand(plant, 9))
    least = growth.max_word_length(plant, 9, bound="lower")[0]
    limits = Limits(max_memory=(least + made) // 2 * budget.BYTES_PER_SYMBOL)
    planned = drawer.plan(plant, 9, limits=limits)  # its shortest words fit the memory
    with pytest.raises(ExpansionLimitError, match=r"as its choices made it\) would take"):
        drawer.drawing(planned)
