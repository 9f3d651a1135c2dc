"""The action vocabulary is one table: the schema, the drawers and the defaults agree."""

import pytest

from lsyspipe.drawing import compose, drawer, pen
from lsyspipe.rewriting import rewrite
from lsyspipe.spec import actions, loads, schema

from ..conftest import assert_same_drawing


def test_the_schema_names_exactly_the_actions_of_the_vocabulary():
    action = schema()["$defs"]["action"]
    assert action["else"]["enum"] == [*actions.NAMED_ACTIONS, "none"]
    assert list(action["then"]["properties"]) == list(actions.VALUED_ACTIONS)


def test_every_default_and_style_action_is_in_the_vocabulary():
    kinds = {a.kind for program in actions.DEFAULT_ACTIONS.values() for a in program}
    assert kinds <= set(actions.PRIMITIVE_ACTIONS)
    assert set(actions.PRIMITIVE_ACTIONS) >= actions.STYLE_ACTIONS


def test_a_spec_needs_the_pen_exactly_when_it_uses_a_style_action_or_parameters():
    plain = loads("name: x\naxiom: F\nrules: {F: F+F}\n")
    styled = loads("name: x\naxiom: F\nrules: {F: F!F}\n")
    unused = loads("name: x\naxiom: F\nrules: {F: F+F}\nactions: {W: width}\n")
    parametric = loads("name: x\naxiom: F(1)\nrules: {}\n")
    assert [actions.needs_pen(s) for s in (plain, styled, unused, parametric)] == [
        False,
        True,
        False,
        True,
    ]


def _drawn_by_all_three(name):
    """A spec whose symbol X does ``name`` (with 30 where it takes a number), in a word that
    branches and turns, and its drawings by the turtle, the pen and composition at n = 2.
    Y closes what X opens (a pop after a push, a push before a pop)."""
    action = f"{{{name}: 30}}" if actions.KINDS[name].valued else name
    pair, partner = {"push": ("XY", "pop"), "pop": ("YX", "push")}.get(name, ("XY", "none"))
    spec = loads(
        "name: x\naxiom: F\nangle: 60\n"
        f"rules: {{F: 'F[+F{pair}]F-{pair}F'}}\n"
        f"actions: {{X: [{action}, draw], Y: {partner}}}\n"
    )
    word = rewrite.expand(spec, 2)
    return (
        drawer.interpret(spec, word, 2),
        pen.run(spec, actions.actions_for(spec), word, spec.step_at(2), spec.heading.value),
        compose.compose(spec, 2),
    )


@pytest.mark.parametrize(
    "name", [name for name, kind in actions.KINDS.items() if kind.does != "pen"]
)
def test_every_drawer_does_what_the_table_says_for_every_kind_it_draws(name):
    by_turtle, by_pen, composed = _drawn_by_all_three(name)
    assert_same_drawing(by_turtle, by_pen, tolerance=1e-9)
    if composed is not None:  # composition applies where every turn is on a grid
        assert_same_drawing(composed, by_turtle, tolerance=1e-9)


def test_a_turn_of_the_table_turns_by_its_angles_degrees_and_number():
    angle = loads("name: x\naxiom: F\nangle: 1e300\nrules: {}\n").angle
    assert actions.turn(actions.Action("left"), angle) == (280.0, 280)
    assert actions.turn(actions.Action("reverse"), angle) == (180.0, 180)
    turn_by = actions.Action("turn", loads("name: x\naxiom: F\nangle: -450\nrules: {}\n").angle)
    assert actions.turn(turn_by, angle) == (270.0, 270)  # the same heading as -90
