import json

import pytest

from lsyspipe import pipeline
from lsyspipe.errors import SpecSyntaxError, SpecValidationError
from lsyspipe.spec import MAX_FILE_BYTES, load_spec, loads, schema

from ..conftest import BAD, ROOT, SPECS

KOCH = """\
name: koch
axiom: F
rules:
  F: F+F--F+F
angle: 60
scale: 1/3
"""


def bad_specs():
    return sorted(BAD.glob("*.yaml"))


def test_there_are_enough_bad_specs():
    assert len(bad_specs()) >= 15
    assert all(p.with_suffix(".expected").exists() for p in bad_specs())


@pytest.mark.parametrize("path", bad_specs(), ids=lambda p: p.stem)
def test_bad_spec_gives_its_exact_message(path, monkeypatch):
    # Through validate: the loader's checks and those of a spec's own iterations.
    monkeypatch.chdir(BAD)
    result = pipeline.validate([path.name])
    assert result.failed_files == (path.name,)
    shown = "".join(f"{problem}\n" for problem in result.problems)
    assert shown == path.with_suffix(".expected").read_text("utf-8")


def test_schema_in_package_is_the_schema_in_schemas_folder():
    on_disk = json.loads((ROOT / "schemas" / "lsystem.schema.json").read_text("utf-8"))
    assert schema() == on_disk


def test_a_valid_spec_builds_typed_objects():
    spec = loads(KOCH, stem="koch")
    assert spec.axiom == "F"
    assert spec.rules["F"].successors == ("F+F--F+F",)
    assert spec.angle.value == 60
    assert spec.scale.exact == pytest.approx(1 / 3)
    assert spec.step_at(2) == pytest.approx(1 / 9)
    assert spec.iterations == 4 and spec.seed == 0


def test_white_space_separates_and_is_never_a_symbol():
    spec = loads("name: w\naxiom: F + F\nrules: {F: 'F - F'}")
    assert spec.axiom == "F+F"
    assert spec.rules["F"].successors == ("F-F",)


def test_stochastic_rule_keeps_successors_and_weights():
    spec = loads(
        "name: s\naxiom: F\nrules:\n  F:\n    - {successor: F+F, weight: 2}\n"
        "    - {successor: F-F}\n"
    )
    assert spec.rules["F"].successors == ("F+F", "F-F")
    assert spec.rules["F"].weights == (2.0, 1.0)
    assert spec.stochastic


def test_every_problem_of_a_file_is_reported_at_once():
    text = "name: x\naxiom: F\nrules: {F: 1}\nangle: nope\nrender: {size: 1}\n"
    with pytest.raises(SpecValidationError) as caught:
        loads(text, file="x.yaml")
    fields = [p.field for p in caught.value.problems]
    assert fields == [("rules", "F"), ("angle",), ("render", "size")]


def test_an_oversized_file_is_refused_before_it_is_read(tmp_path):
    big = tmp_path / "big.yaml"
    big.write_text("name: big\naxiom: F\nrules: {}\n" + "#" * (2 * MAX_FILE_BYTES))
    with pytest.raises(SpecSyntaxError, match="over the limit of 1,048,576 bytes"):
        load_spec(big)


def test_a_file_that_is_not_utf8_is_refused(tmp_path):
    path = tmp_path / "latin.yaml"
    path.write_bytes(b"name: latin\ntitle: caf\xe9\n")
    with pytest.raises(SpecSyntaxError, match="not UTF-8"):
        load_spec(path)


def test_a_missing_file_is_a_spec_error(tmp_path):
    with pytest.raises(SpecSyntaxError, match="cannot read"):
        load_spec(tmp_path / "nothing.yaml")


def test_alias_bomb_is_refused_before_it_is_walked():
    bomb = 'a: &a ["x","x","x","x","x","x","x","x","x"]\n' + "".join(
        f"{chr(98 + i)}: &{chr(98 + i)} [{','.join(['*' + chr(97 + i)] * 9)}]\n" for i in range(8)
    )
    assert len(bomb) < 600
    with pytest.raises(SpecSyntaxError, match="anchors"):
        loads(bomb)


def test_date_like_title_stays_text():
    spec = loads("name: d\ntitle: 2024-01-01\naxiom: F\nrules: {}")
    assert spec.title == "2024-01-01"


@pytest.mark.parametrize("path", sorted(SPECS.glob("*.yaml")), ids=lambda p: p.stem)
def test_a_text_loaded_before_builds_the_same_spec_without_the_schema(path):
    """What a gallery's worker does with the text its caller loaded."""
    from lsyspipe.spec import load_spec_text

    spec, text = load_spec_text(path)
    assert loads(text, file=str(path), stem=path.stem, schema_checked=True) == spec
