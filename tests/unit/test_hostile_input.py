"""Hostile and careless input, by class of root cause: each is a located LsysError (or a
result), never another exception and never a hang. The fuzz suite (tests/fuzz/) finds new
cases; each root cause it found stands here as a regression test of its own."""

import os
import stat

import pytest

from lsyspipe import cli
from lsyspipe.errors import SpecError
from lsyspipe.numbers import parse_expression
from lsyspipe.spec import load_spec, loads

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

    def broken(paths):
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
