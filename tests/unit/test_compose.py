import pytest

from lsyspipe import pipeline
from lsyspipe.drawing import compose, drawer
from lsyspipe.spec import loads

from ..conftest import SPECS
from ..conftest import assert_same_drawing as same_drawing


@pytest.mark.parametrize("path", sorted(SPECS.glob("*.yaml")), ids=lambda p: p.stem)
def test_composing_draws_what_interpreting_the_word_draws(path):
    spec = pipeline.load(path)
    if not compose.applies(spec):
        assert compose.compose(spec, 1) is None
        return
    for n in range(min(spec.iterations, 5) + 1):
        word = pipeline.expand(spec, n)
        same_drawing(compose.compose(spec, n), drawer.interpret(spec, word, n))


def test_the_bundled_plants_and_curves_are_composed():
    composed = {p.stem for p in SPECS.glob("*.yaml") if compose.applies(pipeline.load(p))}
    assert {"fractal-plant", "binary-tree", "heighway-dragon", "koch-snowflake"} <= composed


@pytest.mark.parametrize(
    "text",
    [
        "name: s\naxiom: F\nrules:\n  F:\n    - {successor: F+F}\n    - {successor: F-F}\n",
        "name: c\naxiom: AB\nrules: {A<B: BB}\n",
        'name: p\naxiom: F(1)\nrules: {"F(x)": F(x/2)}\n',
        "name: w\naxiom: F\nrules: {F: F!F}\n",  # a width: drawn by the pen
        "name: a\naxiom: F\nrules: {F: F+F}\nangle: 1/sqrt(2)\n",  # no unit of turns
    ],
    ids=["stochastic", "context", "parametric", "pen", "irrational-angle"],
)
def test_composition_does_not_apply_where_parts_would_not_fit(text):
    assert not compose.applies(loads(text))


def test_symbols_that_push_and_pop_on_their_own_are_composed():
    # The binary tree's [ and ] also turn; each rule's successor is still balanced.
    spec = loads(
        "name: t\naxiom: '0'\nrules: {'1': '11', '0': '1[0]0'}\nangle: 45\nheading: 90\n"
        "actions:\n  '0': [draw, leaf]\n  '[': [push, left]\n  ']': [pop, right]\n"
    )
    assert compose.applies(spec)
    for n in range(7):
        same_drawing(compose.compose(spec, n), drawer.interpret(spec, pipeline.expand(spec, n), n))


def test_a_joined_drawing_stays_one_path():
    spec = pipeline.load(SPECS / "koch-snowflake.yaml")
    geometry = compose.compose(spec, 6)
    assert geometry.path() is not None
    assert geometry.vertices.shape[0] == geometry.segment_count + 1  # every vertex shared
