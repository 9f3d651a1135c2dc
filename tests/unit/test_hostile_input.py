"""Hostile and careless input, by class of root cause: each is a located LsysError (or a
result), never another exception and never a hang. The fuzz suite (tests/fuzz/) finds new
cases; each root cause it found stands here as a regression test of its own."""

import json
import os
import stat

import numpy as np
import pytest

from lsyspipe import cli
from lsyspipe.drawing import drawer
from lsyspipe.errors import SpecError
from lsyspipe.spec import load_spec, loads
from lsyspipe.spec.numbers import parse_expression

from ..conftest import assert_same_drawing

HEAD = "name: x\naxiom: F\nrules: {}\n"


def refused(text):
    """The problems of a spec text that must be refused, each located in the file."""
    with pytest.raises(SpecError) as caught:
        loads(text, file="x.yaml")
    problems = caught.value.problems
    assert problems and all(p.line >= 1 and p.column >= 1 for p in problems)
    return "\n".join(str(p) for p in problems)


@pytest.mark.parametrize(
    ("field", "message"),
    [
        ("angle: 1e309", "too large to be a number"),
        ("angle: " + "9" * 400, "too large to be a number"),
        ("angle: " + "1" * 5000, "is not a valid !!int"),
        ("angle: '" + "-" * 499 + "1'", "nested more than 64 levels"),
        ("angle: '(10^99999)^99999'", "too large to compute exactly"),
        ("angle: '10^10^10'", "too large to compute exactly"),
        ("angle: '1e999999999'", "too large or too small"),
        ("angle: '1e-999999999'", "too large or too small"),
        ("angle: 'exp(1000)'", "cannot be evaluated"),
        ("step: .inf", "not a finite number"),
        ("render: {stroke_width: .nan}", "not a finite number"),
    ],
)
def test_numbers_too_large_deep_or_not_finite_are_located_errors(field, message):
    assert message in refused(HEAD + field + "\n")


def test_exact_numbers_never_exceed_the_printable_size():
    # Python refuses to print an int of over 4,300 digits; no exact value gets near that.
    value = parse_expression("2^3999").evaluate()
    assert len(str(value)) < 4300


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("name: x\naxiom: !!bool 5\nrules: {}\n", "'5' is not a valid !!bool"),
        ("name: x\naxiom: !!int abc\nrules: {}\n", "'abc' is not a valid !!int"),
        ("name: x\naxiom: F\nrules: {}\ntitle: !!float >-\n", "'' is not a valid !!float"),
        (HEAD + "expect: {segments: {abc: 3}}\n", "expect -> segments"),
        (
            "name: x\naxiom: F\nrules: {F: [{successor: F, weight: " + "9" * 400 + "},"
            " {successor: FF}]}\n",
            "not a finite number",
        ),
    ],
)
def test_raw_types_after_a_failed_check_are_located_errors(text, message):
    assert message in refused(text)


@pytest.mark.parametrize(
    ("text", "where"),
    [
        ("name: x\naxiom: F\x0b\nrules: {}\n", "x.yaml:2:9:"),
        ("name: x\ntitle: a\x00b\naxiom: F\nrules: {}\n", "x.yaml:2:9:"),
        ("name: x\ntitle: \x1b[31mred\naxiom: F\nrules: {}\n", "x.yaml:2:8:"),
    ],
)
def test_control_characters_are_located_yaml_errors(text, where):
    assert refused(text).startswith(where + " YAML: the character U+")


def test_deeply_nested_yaml_is_refused_before_python_recursion_gives_out():
    assert "nested deeper than" in refused(HEAD + "title: " + "[" * 400 + "]" * 400 + "\n")


@pytest.mark.parametrize(
    "text",
    [
        'name: x\naxiom: F\nrules: {}\nrender: {stroke: "#abc\\n"}\n',
        'name: "x\\n"\naxiom: F\nrules: {}\n',
    ],
)
def test_a_final_newline_does_not_pass_a_pattern(text):
    refused(text)


def test_a_fifo_is_refused_by_its_type_without_waiting_for_a_writer(tmp_path):
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    with pytest.raises(SpecError, match="not a regular spec file \\(a FIFO\\)"):
        load_spec(fifo)


@pytest.mark.parametrize(("target", "kind"), [("/dev/zero", "a device"), ("/tmp", "a folder")])
def test_a_link_to_a_device_or_a_folder_is_refused_before_any_read(tmp_path, target, kind):
    link = tmp_path / "x.yaml"
    link.symlink_to(target)
    with pytest.raises(SpecError, match=kind):
        load_spec(link)


def test_a_message_about_a_file_that_is_not_a_spec_quotes_only_an_excerpt(tmp_path, capsys):
    path = tmp_path / "x.yaml"
    secret = "root:x:0:0:" + "s3cret-" * 200
    path.write_text(secret + "\n")
    code = cli.main(["validate", str(path)])
    out, err = capsys.readouterr()
    assert code == 1
    assert "s3cret-" * 20 not in out + err and len(out + err) < 1000


def test_an_unexpected_exception_is_one_line_with_exit_3(capsys, monkeypatch):
    from lsyspipe import pipeline

    def broken(paths, **_):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(pipeline, "validate", broken)
    monkeypatch.delenv("LSYSPIPE_DEBUG", raising=False)
    code = cli.main(["validate"])
    _, err = capsys.readouterr()
    assert code == 3
    assert err.startswith("internal error: ZeroDivisionError: a bug (lsyspipe ")
    assert err.count("\n") == 1 and "LSYSPIPE_DEBUG=1" in err


def test_lsyspipe_debug_shows_the_traceback_of_a_bug(capsys, monkeypatch):
    from lsyspipe import pipeline

    monkeypatch.setattr(pipeline, "validate", lambda paths: 1 / 0)
    monkeypatch.setenv("LSYSPIPE_DEBUG", "1")
    assert cli.main(["validate"]) == 3
    assert "Traceback" in capsys.readouterr().err


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_unreadable_file_is_a_located_error(tmp_path):
    path = tmp_path / "x.yaml"
    path.write_text(HEAD)
    path.chmod(0)
    with pytest.raises(SpecError, match="permission denied"):
        load_spec(path)
    path.chmod(stat.S_IRUSR | stat.S_IWUSR)


# --- budgets: work that is bounded before it starts -----------------------------------------


def spec_of(text):
    return loads(text, file="x.yaml")


def test_a_word_that_never_changes_stops_iterating_for_any_n(tmp_path):
    from lsyspipe import pipeline

    spec = spec_of("name: x\naxiom: F+F\nrules: {F: F}\n")
    assert pipeline.expand(spec, 10**9) == b"F+F"
    assert pipeline.counts(spec, 10**9) == {"+": 1, "F": 2}
    assert pipeline.render(spec, 10**9, tmp_path, ["svg"]).geometry.segment_count == 2


def test_measure_past_the_iteration_limit_stops_at_the_fixed_point_and_says_so():
    from lsyspipe.measurement import measure

    spec = spec_of("name: x\naxiom: A\nrules: {A: F, F: F}\n")
    rows = measure.measure(spec, 10**9)
    assert [row.segments for row in rows] == [0, 1, 1]
    assert "stops changing at n=1" in measure.fixed_point_note(spec, 10**9)


def test_a_word_that_changes_is_refused_past_the_iteration_limit():
    from lsyspipe import pipeline
    from lsyspipe.errors import ExpansionLimitError

    spec = spec_of("name: x\naxiom: F\nrules: {F: FG}\n")
    with pytest.raises(ExpansionLimitError, match="over the limit of 10,000 iterations"):
        pipeline.expand(spec, 10**8)


def test_rules_the_axiom_never_reaches_are_never_expanded():
    from lsyspipe import pipeline
    from lsyspipe.rewriting import growth

    spec = spec_of("name: x\naxiom: F\nrules: {F: F, B: BB}\niterations: 40\n")
    assert pipeline.expand(spec, 40) == b"F"  # B's word would be 2^40 symbols
    # Nor counted: the matrix power's entry for B would have 3^(10^9) in it.
    tripling = spec_of("name: x\naxiom: F+\nrules: {F: F, B: BBB}\n")
    assert growth.symbol_counts(tripling, 10**9) == {"+": 1, "B": 0, "F": 1}
    assert pipeline.draw(tripling, 10**9).segment_count == 1


def test_exact_counts_too_long_to_print_are_refused_not_crashed():
    from lsyspipe import pipeline
    from lsyspipe.errors import ExpansionLimitError

    spec = spec_of("name: x\naxiom: F\nrules: {F: F+F--F+F}\n")
    assert len(str(pipeline.counts(spec, 6000)["F"])) > 3000  # exact, for large n
    with pytest.raises(ExpansionLimitError, match="too many to count exactly"):
        pipeline.counts(spec, 10000)


def test_a_drawing_over_the_memory_budget_is_refused_before_it_is_drawn(monkeypatch):
    from lsyspipe import pipeline
    from lsyspipe.drawing import compose
    from lsyspipe.errors import ExpansionLimitError
    from lsyspipe.rewriting import rewrite

    def never(*_):
        raise AssertionError("drawn despite the budget")

    for module, name in ((compose, "compose"), (rewrite, "expand"), (rewrite, "expand_checked")):
        monkeypatch.setattr(module, name, never)
    koch = load_spec("specs/koch-curve.yaml")
    with pytest.raises(ExpansionLimitError, match=r"over the memory budget of 2\.0 GiB"):
        pipeline.render(koch, 13)


@pytest.mark.parametrize(
    ("text", "n"),
    [
        ("name: x\naxiom: F\nstep: 1e300\nrules: {F: F+F}\nscale: 1e10\n", 5),
        ("name: x\naxiom: F\nrules: {F: F}\nscale: 1e30\n", 30),
        ("name: x\naxiom: " + "F(1e99)" * 20 + "\nrules: {}\n", 0),
    ],
)
def test_coordinates_beyond_the_range_never_reach_the_drawing(text, n):
    from lsyspipe import pipeline
    from lsyspipe.errors import InterpretError

    with pytest.raises(InterpretError, match="beyond 1e\\+100"):
        pipeline.draw(spec_of(text), n)


def test_module_arguments_that_overflow_are_refused_where_they_are_made():
    from lsyspipe import pipeline
    from lsyspipe.errors import ExpressionError

    spec = spec_of("name: x\naxiom: A(1)\nrules: {A(x): F(x) A(x*1e200)}\n")
    with pytest.raises(ExpressionError, match="'x\\*1e200' gives inf, not a finite number"):
        pipeline.draw(spec, 4)


def test_measurements_of_degenerate_drawings_are_bounded(monkeypatch):
    from lsyspipe.drawing.geometry import Geometry
    from lsyspipe.measurement import dimensions, measure

    # The bounds at a hundredth of their size, so that the test takes a tenth of a second.
    monkeypatch.setattr(dimensions, "MAX_DIVIDER_STEPS", dimensions.MAX_DIVIDER_STEPS // 100)
    monkeypatch.setattr(dimensions, "MAX_SAMPLES", dimensions.MAX_SAMPLES // 100)
    # One long segment after many tiny ones: a ruler twice the median segment would walk
    # 10^12 steps, and boxes as small would need as many samples.
    x = np.concatenate([np.arange(1001) * 1e-9, [1000.0]])
    vertices = np.stack([x, np.zeros_like(x)], axis=1)
    geometry = Geometry(vertices, np.arange(1, len(x)), np.zeros((0, 2)))
    assert measure.divider_lengths(geometry) is not None
    assert measure.box_dimension(geometry) is not None


def test_json_of_measurements_has_no_nan_or_infinity():
    from lsyspipe.measurement import measure

    row = measure.Row(0, 1, 1, float("inf"), float("nan"), None, None, False)
    assert json.dumps(row.as_json(), allow_nan=False)


# --- the importer ---------------------------------------------------------------------------


def imported(tmp_path, text):
    from lsyspipe.exchange import fractint

    source = tmp_path / "x.l"
    source.write_bytes(text)
    return fractint.import_file(source, tmp_path / "out")


def test_a_control_character_in_a_fractint_comment_is_escaped_in_the_spec(tmp_path):
    [result] = imported(
        tmp_path, b"Koch {; a \x0b\x7f\xc2\x85 comment\nangle 6\naxiom F\nF=F+F--F+F\n}\n"
    )
    assert result.path is not None
    assert "\x7f" in load_spec(result.path).description


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        (b"angle " + b"9" * 5000 + b"\naxiom F\n", "over 12 digits"),
        (b"angle 6\naxiom F@" + b"9" * 400 + b"F\n", "over 12 digits"),
        (b"angle 6\naxiom FC" + b"9" * 400 + b"F\n", "over 12 digits"),
    ],
)
def test_huge_numbers_in_a_fractint_entry_refuse_that_entry_with_its_line(tmp_path, entry, message):
    good, bad = imported(tmp_path, b"Good {\nangle 6\naxiom F\n}\nBad {\n" + entry + b"}\n")
    assert good.path is not None
    assert bad.path is None and bad.line == 5 and message in bad.error


def test_a_huge_fractint_file_is_refused_by_its_size(tmp_path):
    from lsyspipe.errors import InputError

    with pytest.raises(InputError, match="over the limit"):
        imported(tmp_path, b"E {\nangle 6\naxiom F\n}\n" * 300_000)


# --- outputs and baselines ------------------------------------------------------------------


def test_writing_under_a_file_is_a_one_line_error_naming_it(tmp_path, capsys):
    blocker = tmp_path / "taken"
    blocker.write_text("a file")
    code = cli.main(["render", "specs/koch-curve.yaml", "-o", str(blocker / "deeper")])
    err = capsys.readouterr().err
    assert code == 1
    assert err == f"error: {blocker}: cannot write: a file stands where a folder is needed\n"


def test_writing_where_a_folder_stands_is_a_one_line_error(tmp_path, capsys):
    (tmp_path / "koch-curve" / "koch-curve-n2.svg").mkdir(parents=True)
    code = cli.main(["render", "specs/koch-curve.yaml", "-n", "2", "-o", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 1 and err.startswith("error: ") and "is a folder" in err


@pytest.mark.parametrize("manifest", ["{not json", "[1, 2]", '{"specs": [1]}'])
def test_a_corrupt_baseline_manifest_names_the_file_and_the_remedy(tmp_path, manifest):
    from lsyspipe.errors import LsysError
    from lsyspipe.gallery import regress

    (tmp_path / "gallery.json").write_text(manifest)
    with pytest.raises(LsysError, match=r"gallery\.json: .*rebuild it with 'lsyspipe gallery"):
        regress.check(["specs/koch-curve.yaml"], tmp_path)


def test_context_matching_skips_many_finished_branches_at_once():
    # Each A's left context is B, past every finished branch before it: scanned one branch
    # at a time, 100,000 siblings would take 5 * 10^9 steps.
    from lsyspipe import pipeline

    siblings = 100_000
    spec = spec_of(f"name: x\naxiom: B{'[A]' * siblings}\nrules: {{'B<A': C}}\n")
    assert pipeline.expand(spec, 1).count(b"C") == siblings


@pytest.mark.parametrize("angle", ["1e300", "-1e300", "'10^300'", "1000"])
def test_a_turn_of_many_full_turns_draws_as_its_remainder_composed_or_interpreted(angle):
    from fractions import Fraction

    from lsyspipe import pipeline
    from lsyspipe.drawing import compose
    from lsyspipe.rewriting import rewrite

    spec = spec_of(f"name: x\naxiom: F+F+F\nrules: {{F: F-F}}\nangle: {angle}\n")
    rest = float(spec.angle.exact % 360) if spec.angle.exact else spec.angle.value % 360
    reduced = spec_of(f"name: x\naxiom: F+F+F\nrules: {{F: F-F}}\nangle: '{Fraction(rest)}'\n")
    composed = compose.compose(spec, 3)
    interpreted = drawer.interpret(spec, rewrite.expand(spec, 3), 3)
    expected = pipeline.draw(reduced, 3)
    assert composed is not None
    for drawing in (composed, interpreted):
        assert_same_drawing(drawing, expected, tolerance=1e-9)


def test_counts_at_a_depth_past_the_iteration_limit_are_refused_at_once():
    from lsyspipe import pipeline
    from lsyspipe.errors import ExpansionLimitError

    koch = load_spec("specs/koch-curve.yaml")
    with pytest.raises(ExpansionLimitError, match="over the limit of 10,000 iterations"):
        pipeline.counts(koch, 100_000_000)


@pytest.mark.parametrize(
    ("rules", "message"),
    [
        ("{A(x): +(x)F A(x*1e300)}", "gives inf"),  # a parameter that overflows
        ("{B: +(1e308)+(1e308)F}", "range of floating-point numbers"),  # a heading that does
    ],
)
def test_the_pen_refuses_numbers_that_leave_the_floats(rules, message):
    from lsyspipe import pipeline
    from lsyspipe.errors import LsysError

    spec = spec_of(f"name: x\naxiom: A(1) B\nrules: {rules}\n")
    with pytest.raises(LsysError, match=message):
        pipeline.draw(spec, 3)


def test_a_colour_index_too_large_for_an_array_is_refused():
    from lsyspipe import pipeline
    from lsyspipe.errors import InterpretError

    spec = spec_of('name: x\naxiom: "\'(1e12)F"\nrules: {}\n')
    with pytest.raises(InterpretError, match="a colour index beyond 2,147,483,647"):
        pipeline.draw(spec, 0)


def test_an_unclosed_fractint_entry_is_refused_briefly_and_the_file_read_once(tmp_path):
    text = b"A {\nangle 6\naxiom F\n" + b"".join(b"B%d {\n" % i for i in range(500)) + b"}\n"
    [result] = imported(tmp_path, text)
    assert result.path is None and result.error.endswith("and 497 more")


def test_a_baseline_picture_that_does_not_decode_names_the_file(tmp_path):
    from lsyspipe import gallery
    from lsyspipe.errors import LsysError
    from lsyspipe.gallery import regress

    gallery.build(["specs/koch-curve.yaml"], tmp_path, jobs=1)
    (tmp_path / "koch-curve" / "koch-curve.png").write_bytes(b"\x89PNG but not really")
    with pytest.raises(LsysError, match=r"koch-curve\.png: not a picture that decodes"):
        regress.check(["specs/koch-curve.yaml"], tmp_path, jobs=1, full=True)


def test_rules_with_context_are_refused_past_the_iteration_limit_too():
    # Found by the fuzz's deep stage: a 2L-system whose word stays short iterated 10^9 times.
    from lsyspipe import pipeline
    from lsyspipe.errors import ExpansionLimitError

    plant = load_spec("specs/hogeweg-hesper-b.yaml")
    for stage in (pipeline.counts, pipeline.draw):
        with pytest.raises(ExpansionLimitError, match="over the limit of 10,000 iterations"):
            stage(plant, 10**9)
