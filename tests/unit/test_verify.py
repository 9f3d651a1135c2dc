from lsyspipe.measurement.verify import verify
from lsyspipe.spec import load_spec, loads

from ..conftest import SPECS


def changed(name: str, old: str, new: str):
    path = SPECS / f"{name}.yaml"
    text = path.read_text()
    assert old in text
    return loads(text.replace(old, new), stem=name)


def failures(spec) -> set[str]:
    return {c.check for c in verify(spec) if not c.ok}


def test_bundled_koch_passes_every_check():
    checks = verify(load_spec(SPECS / "koch-curve.yaml"))
    assert {c.check for c in checks} == {
        "length_ratio",
        "segments",
        "similarity_dimension",
        "box_dimension",
        "closed",
    }
    assert all(c.ok for c in checks)


def test_a_changed_rule_fails_naming_the_checks():
    spec = changed("koch-curve", "F: F+F--F+F", "F: F+F--F+F+F")
    assert failures(spec) == {"length_ratio", "segments", "similarity_dimension", "box_dimension"}


def test_a_changed_angle_opens_the_snowflake():
    spec = changed("koch-snowflake", "angle: 60", "angle: 61")
    assert failures(spec) == {"closed", "area_ratio"}


def test_a_wrong_stated_value_fails():
    spec = changed("minkowski-sausage", "length_ratio: 2", "length_ratio: 2.01")
    assert failures(spec) == {"length_ratio"}


def test_a_dimension_that_does_not_apply_fails_with_the_reason():
    spec = changed(
        "heighway-dragon", "  closed: false", "  closed: false\n  similarity_dimension: 2"
    )
    [check] = [c for c in verify(spec) if c.check == "similarity_dimension"]
    assert not check.ok and check.measured.startswith("does not apply: node rewriting")
