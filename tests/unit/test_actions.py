"""The action vocabulary is one table: the schema, the drawers and the defaults agree."""

from lsyspipe import actions
from lsyspipe.spec import loads, schema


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
