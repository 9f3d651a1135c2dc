import io
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from lsyspipe import cli
from lsyspipe.spec import MAX_FILE_BYTES

from ..conftest import BAD, ROOT, SPECS


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_validate_the_bundled_specs(capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    code, out, _ = run(capsys, "validate")
    assert code == 0
    assert out.splitlines()[-1].startswith(f"ok: {len(list(SPECS.glob('*.yaml')))} specs")


def test_validate_prints_one_line_per_error_and_exits_1(capsys, monkeypatch):
    monkeypatch.chdir(BAD)
    code, out, _ = run(capsys, "validate", "many-mistakes.yaml", "missing-axiom.yaml")
    lines = out.splitlines()
    expected = (BAD / "many-mistakes.expected").read_text().splitlines()
    expected += (BAD / "missing-axiom.expected").read_text().splitlines()
    assert code == 1
    assert lines[:-1] == expected
    assert lines[-1] == f"{len(expected)} errors in 2 of 2 specs"


def test_expand_prints_the_word(capsys):
    code, out, _ = run(capsys, "expand", str(SPECS / "algae.yaml"), "-n", "4")
    assert (code, out) == (0, "ABAABABA\n")


def test_expand_counts_is_json_and_exact_at_depth_1000(capsys):
    code, out, _ = run(capsys, "expand", str(SPECS / "koch-curve.yaml"), "-n", "1000", "--counts")
    assert code == 0
    assert json.loads(out)["F"] == 4**1000


def test_render_writes_svg_and_png_and_prints_paths(capsys, tmp_path):
    code, out, _ = run(
        capsys, "render", str(SPECS / "koch-curve.yaml"), "-n", "2", "-o", str(tmp_path)
    )
    expected = [tmp_path / "koch-curve" / f"koch-curve-n2.{ext}" for ext in ("svg", "png")]
    assert code == 0
    assert out.splitlines() == [str(p) for p in expected]
    assert all(p.stat().st_size > 0 for p in expected)


def test_render_of_a_word_only_system_says_it_draws_nothing(capsys, tmp_path):
    code, _, err = run(
        capsys, "render", str(SPECS / "algae.yaml"), "-o", str(tmp_path), "--format", "svg"
    )
    assert code == 0 and "draws nothing" in err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["expand", "KOCH", "-n", "30"], "over the budget of 200,000,000"),
        (["render", "KOCH", "--max-symbols", "10"], "over the budget of 10"),
        (["expand", "BAD/alias-bomb.yaml"], "anchors"),
        (["expand", "BAD/python-tag.yaml"], "!!python/object/apply:os.system"),
        (["render", "nowhere.yaml"], "cannot read"),
        (["validate", "no-such-folder"], "no such file or folder"),
    ],
)
def test_bad_input_is_one_message_without_traceback_and_exit_1(capsys, argv, message):
    argv = [
        a.replace("KOCH", str(SPECS / "koch-curve.yaml")).replace("BAD", str(BAD)) for a in argv
    ]
    code, _, err = run(capsys, *argv)
    assert code == 1
    assert message in err and "Traceback" not in err
    assert err.startswith("error: ")


def test_oversized_file_is_refused(capsys, tmp_path):
    big = tmp_path / "big.yaml"
    big.write_text("name: big\n" + "#" * (2 * MAX_FILE_BYTES))
    code, _, err = run(capsys, "expand", str(big))
    assert code == 1 and "over the limit" in err


@pytest.mark.parametrize(
    "argv",
    [
        [],
        ["render"],
        ["expand", "x", "-n", "-1"],
        ["render", "x", "--format", "gif"],
        ["render", "x", "--size", "10"],
        ["animate", "x", "--size", "100000"],
        ["animate", "x", "--fps", "1000"],
        ["animate", "x", "--mode", "drawing", "--seconds", "1000"],
        ["animate", str(SPECS / "koch-curve.yaml"), "--seconds", "3"],  # the iterations mode
        ["gallery", "--check", "--accept-failures"],
        ["frobnicate"],
    ],
)
def test_bad_usage_exits_2(argv):
    with pytest.raises(SystemExit) as caught:
        cli.main(argv)
    assert caught.value.code == 2


def test_the_cli_takes_its_defaults_and_builds_its_limits_from_the_one_home_of_limits(capsys):
    from lsyspipe.limits import DEFAULT

    help_text = cli._parser()._subparsers._group_actions[0].choices["render"].format_help()
    assert f"(default: {DEFAULT.max_symbols:,})" in help_text
    code, _, err = run(capsys, "expand", str(SPECS / "koch-curve.yaml"), "--max-symbols", "10")
    assert code == 1 and "over the budget of 10;" in err


@pytest.mark.skipif(shutil.which("lsyspipe") is None, reason="console script not installed")
def test_console_script_and_module_entry_point():
    for command in (["lsyspipe", "--help"], [sys.executable, "-m", "lsyspipe", "--help"]):
        result = subprocess.run(command, capture_output=True, text=True, check=False)
        assert result.returncode == 0 and "validate" in result.stdout


def test_measure_json_shows_four_thirds_at_every_depth(capsys):
    code, out, _ = run(capsys, "measure", str(SPECS / "koch-curve.yaml"), "--max-n", "6", "--json")
    rows = json.loads(out)
    assert code == 0 and [r["n"] for r in rows] == list(range(7))
    assert all(r["predicted_length_ratio_exact"] == "4/3" for r in rows)
    assert all(abs(r["length_ratio"] - 4 / 3) < 1e-12 for r in rows)
    assert {
        "n",
        "symbols",
        "segments",
        "length",
        "length_ratio",
        "predicted_length_ratio",
        "closed",
    } <= set(rows[0])


def test_measure_table_has_area_for_closed_curves(capsys):
    code, out, _ = run(capsys, "measure", str(SPECS / "koch-snowflake.yaml"), "--max-n", "2")
    header, *rows = out.splitlines()
    assert code == 0 and "area/area(0)" in header and len(rows) == 3
    assert rows[1].split()[-1] == "1.333333"


def test_measure_with_dimensions(capsys):
    code, out, _ = run(
        capsys, "measure", str(SPECS / "koch-curve.yaml"), "--max-n", "7", "--dimension", "--json"
    )
    last = json.loads(out)[-1]
    assert code == 0 and abs(last["box_dimension"] - 1.2619) < 0.03
    assert last["box_dimension_fit"]["r_squared"] > 0.99
    assert abs(last["divider_dimension"] - 1.2619) < 0.05


def test_verify_passes_on_the_bundled_specs(capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    code, out, _ = run(capsys, "verify")
    assert code == 0
    assert out.splitlines()[-1].endswith(" passed, 0 failed")


def test_verify_fails_naming_the_check(capsys, tmp_path):
    spec = tmp_path / "koch-snowflake.yaml"
    spec.write_text((SPECS / "koch-snowflake.yaml").read_text().replace("angle: 60", "angle: 59"))
    code, out, _ = run(capsys, "verify", str(spec))
    failed = [line.split()[:2] for line in out.splitlines() if line.endswith("FAIL")]
    assert code == 1
    assert failed == [["koch-snowflake", "closed"], ["koch-snowflake", "area_ratio"]]


def test_gallery_check_and_update_through_the_cli(capsys, tmp_path):
    specs = tmp_path / "specs"
    specs.mkdir()
    for name in ("koch-curve", "levy-c-curve"):
        shutil.copy(SPECS / f"{name}.yaml", specs)
    out = str(tmp_path / "outputs")
    code, stdout, err = run(capsys, "gallery", str(specs), "-o", out, "--jobs", "2")
    index = str(Path(out) / "index.html")
    assert code == 0 and stdout.endswith(f"2 of 2 specs ok in {index} (2 rendered, 0 unchanged)\n")
    assert "[2/2]" in err  # plain progress lines when not on a terminal
    assert run(capsys, "gallery", str(specs), "-o", out, "--check")[0] == 0
    levy = specs / "levy-c-curve.yaml"
    levy.write_text(levy.read_text().replace("angle: 45", "angle: 44"))
    code, stdout, _ = run(capsys, "gallery", str(specs), "-o", out, "--check")
    assert code == 1
    assert [line.split(":")[:2] for line in stdout.splitlines()[:-1]] == [
        ["changed", " levy-c-curve"]
    ]
    assert run(capsys, "gallery", str(specs), "-o", out, "--update")[0] == 0
    assert run(capsys, "gallery", str(specs), "-o", out, "--check")[0] == 0


@pytest.mark.slow
def test_a_spec_failing_its_checks_fails_every_gallery_command_until_restored(capsys, tmp_path):
    specs = tmp_path / "specs"
    specs.mkdir()
    for name in ("koch-snowflake", "levy-c-curve"):
        shutil.copy(SPECS / f"{name}.yaml", specs)
    out = str(tmp_path / "outputs")
    assert run(capsys, "gallery", str(specs), "-o", out)[0] == 0
    snowflake = specs / "koch-snowflake.yaml"
    good = snowflake.read_text()
    snowflake.write_text(good.replace("angle: 60", "angle: 61"))
    before = (Path(out) / "gallery.json").read_bytes()
    for flags in (["--full"], ["--check"], ["--update"]):
        code, stdout, err = run(capsys, "gallery", str(specs), "-o", out, *flags)
        assert code == 1, flags
        assert "koch-snowflake FAIL: checks closed, area_ratio" in err or "--check" in flags
        assert "failed: koch-snowflake: closed fails (expected true" in stdout
        assert "area_ratio fails" in stdout
    assert (Path(out) / "gallery.json").read_bytes() == before  # kept as it was
    code, stdout, _ = run(capsys, "gallery", str(specs), "-o", out, "--accept-failures")
    assert code == 0 and "(1 failed, accepted)" in stdout
    assert run(capsys, "gallery", str(specs), "-o", out, "--check")[0] == 1  # still failing
    snowflake.write_text(good)
    for flags in (["--full"], ["--check"], ["--update"]):
        assert run(capsys, "gallery", str(specs), "-o", out, *flags)[0] == 0, flags


def test_measure_follows_long_words_in_pieces_and_matches_the_growth_matrix(capsys, monkeypatch):
    from lsyspipe.measurement import measure

    monkeypatch.setattr(measure, "STREAM_ABOVE", 1000)  # words over 1,000 symbols
    code, out, err = run(
        capsys, "measure", str(SPECS / "fractal-plant.yaml"), "--max-n", "5", "--json"
    )
    rows = json.loads(out)
    assert code == 0 and [r["streamed"] for r in rows] == [False] * 4 + [True] * 2
    for row in rows:
        assert row["segments"] == row["predicted_segments"]
        assert row["length"] == pytest.approx(row["predicted_length"], rel=1e-12)
    code, out, err = run(capsys, "measure", str(SPECS / "fractal-plant.yaml"), "--max-n", "5")
    marked = [line.split()[0] for line in out.splitlines()[1:]]
    assert marked == ["0", "1", "2", "3", "4*", "5*"] and "followed in pieces" in err


def test_measure_says_no_prediction_applies_to_context_and_parameters(capsys):
    for name, kind in (("hogeweg-hesper-c", "context-sensitive"), ("row-of-trees", "parametric")):
        code, out, err = run(capsys, "measure", str(SPECS / f"{name}.yaml"), "--max-n", "3")
        assert code == 0
        rows = [line.split() for line in out.splitlines()[1:]]
        assert [row[3] for row in rows] == ["-"] * 4  # no predicted segments
        assert f"no prediction applies: {kind} rules" in err


def test_expand_writes_a_parametric_word_with_its_values(capsys):
    code, out, _ = run(capsys, "expand", str(SPECS / "row-of-trees.yaml"), "-n", "1")
    assert code == 0
    h = (0.3 * 0.7) ** 0.5
    assert out == f"F(0.3)+F({h:.12g})--F({h:.12g})+F(0.7)\n"


def test_a_division_by_zero_in_a_rule_names_the_rule_and_the_module(capsys, tmp_path):
    spec = tmp_path / "z.yaml"
    spec.write_text('name: z\naxiom: A(1)\nrules:\n  "A(x)": A(x - 1) F(1 / x)\n')
    code, _, err = run(capsys, "expand", str(spec), "-n", "2")
    assert code == 1
    assert "the rule 'A(x)', applied to A(0) (module 1 of the word at n=1)" in err
    assert "division by zero in '1 / x'" in err


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_is_a_bar_with_a_rate_on_a_terminal_and_a_line_a_spec_in_a_log():
    class Entry:
        name, ok = "koch-curve", True

    terminal, log = _Terminal(), io.StringIO()
    for stream in (terminal, log):
        progress = cli.options.Progress(stream)
        for done in (1, 2):
            progress(Entry(), done, 2)
        progress.close()
    assert "2/2" in terminal.getvalue() and "spec/s" in terminal.getvalue()
    assert terminal.getvalue().endswith("\n")
    assert log.getvalue() == "[1/2] koch-curve ok\n[2/2] koch-curve ok\n"


def test_a_long_word_shows_a_bar_for_each_depth_on_a_terminal_only():
    terminal, log = _Terminal(), io.StringIO()
    for stream in (terminal, log):
        progress = cli.options.WordProgress(stream)
        progress(13, 500_000, 1_000_000)
        progress(13, 1_000_000, 1_000_000)
        progress(14, 1_000_000, 4_000_000)
        progress.close()
    assert "n = 13" in terminal.getvalue() and "n = 14" in terminal.getvalue()
    assert "1.00M/1.00M" in terminal.getvalue()
    assert log.getvalue() == ""


@pytest.mark.parametrize(
    ("command", "deepest"),
    # measure follows a word too long to draw in pieces, keeping no drawing: one deeper
    [("validate", 12), ("render", 12), ("measure", 13), ("verify", 12)],
)
def test_every_command_locates_an_over_budget_iterations_at_its_line(
    capsys, command, deepest, tmp_path
):
    spec = str(BAD / "iterations-over-budget.yaml")
    argv = [command, spec] + (["-o", str(tmp_path)] if command == "render" else [])
    code, out, err = run(capsys, *argv)
    assert code == 1
    where = f"{spec}:13:1: iterations: the word at n=40"
    assert where in out + err
    assert f"lower iterations to at most {deepest}" in out + err


def test_an_explicit_depth_over_budget_says_to_lower_that_depth(capsys, tmp_path):
    code, _, err = run(capsys, "render", str(SPECS / "koch-curve.yaml"), "-n", "30")
    assert code == 1
    assert "the word at n=30 would have" in err and "lower -n" in err


def test_render_writes_into_renders_by_default_never_into_the_gallery(
    capsys, tmp_path, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    code, out, _ = run(capsys, "render", str(SPECS / "koch-curve.yaml"), "-n", "2", "--size", "64")
    assert code == 0
    assert out.split() == [
        str(Path("renders", "koch-curve", "koch-curve-n2.svg")),
        str(Path("renders", "koch-curve", "koch-curve-n2.png")),
    ]
    assert not (tmp_path / "outputs").exists()
    from PIL import Image

    with Image.open(tmp_path / "renders" / "koch-curve" / "koch-curve-n2.png") as picture:
        assert max(picture.size) == 64


def test_a_size_out_of_range_is_refused_with_the_usage(capsys, tmp_path):
    with pytest.raises(SystemExit) as exit:
        cli.main(["render", str(SPECS / "koch-curve.yaml"), "--size", "9000"])
    err = capsys.readouterr().err
    assert exit.value.code == 2 and err.startswith("usage: lsyspipe render ")
    assert err.endswith("argument --size: 9,000 pixels: sizes are 16 to 8,192 pixels\n")


def test_a_wrong_option_prints_the_usage_of_its_own_command(capsys):
    with pytest.raises(SystemExit) as exit:
        cli.main(["render", str(SPECS / "koch-curve.yaml"), "--bogus"])
    err = capsys.readouterr().err
    assert exit.value.code == 2
    assert err.startswith("usage: lsyspipe render ")
    assert "lsyspipe render: error: unrecognized arguments: --bogus" in err


@pytest.mark.parametrize(
    "command",
    [
        ["validate"],
        ["expand"],
        ["render"],
        ["measure"],
        ["verify"],
        ["gallery"],
        ["import"],
        ["import", "fractint"],
    ],
)
def test_every_help_ends_with_examples_of_its_command(capsys, command):
    with pytest.raises(SystemExit):
        cli.main([*command, "--help"])
    out = capsys.readouterr().out
    examples = out[out.index("examples:\n") :].splitlines()[1:]
    assert examples and all(line.startswith(f"  lsyspipe {command[0]}") for line in examples)


def test_only_takes_names_before_or_after_the_file_repeated_or_with_commas(capsys, tmp_path):
    fractint = str(ROOT / "tests" / "fractint" / "fractint.l")
    out = tmp_path / "fr"
    code, printed, _ = run(
        capsys,
        "import",
        "fractint",
        "--only",
        "koch1,Dragon",
        fractint,
        "--only",
        "peano1",
        "-o",
        str(out),
    )
    assert code == 0
    assert printed == f"wrote 3 of 3 entries to {out}/\n"
    assert sorted(p.name for p in out.iterdir()) == ["dragon.yaml", "koch1.yaml", "peano1.yaml"]


def test_an_unknown_entry_gets_a_guess_and_a_short_list(capsys):
    fractint = str(ROOT / "tests" / "fractint" / "fractint.l")
    code, _, err = run(capsys, "import", "fractint", fractint, "--only", "kch1")
    assert code == 1
    assert "no entry named kch1; did you mean Koch1? (entries: Koch1, Koch2," in err
    assert err.endswith(" and 57 more)\n")


def test_an_imported_spec_names_the_schema_from_where_it_is_written(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    out = tmp_path / "deep" / "folder"
    fractint = str(ROOT / "tests" / "fractint" / "fractint.l")
    run(capsys, "import", "fractint", fractint, "--only", "koch1", "-o", str(out))
    first = (out / "koch1.yaml").read_text().splitlines()[0]
    schema = first.removeprefix("# yaml-language-server: $schema=")
    assert (out / schema).resolve() == (ROOT / "schemas" / "lsystem.schema.json").resolve()


def test_counts_are_said_in_the_singular_and_plural(capsys, tmp_path):
    code, out, _ = run(capsys, "validate", str(SPECS / "koch-curve.yaml"))
    assert (code, out) == (0, "ok: 1 spec\n")
    code, out, _ = run(capsys, "validate", str(BAD / "missing-axiom.yaml"))
    assert out.splitlines()[-1] == "1 error in 1 spec"


def test_a_folder_without_specs_is_an_error_line(capsys, tmp_path):
    code, out, err = run(capsys, "validate", str(tmp_path))
    assert (code, out) == (1, "")
    assert err == f"error: no spec files (*.yaml) in {tmp_path}\n"


def test_verify_of_a_file_that_is_not_a_spec_prints_its_error_and_no_empty_table(capsys):
    code, out, _ = run(capsys, "verify", str(ROOT / "README.md"))
    assert code == 1
    lines = out.splitlines()
    assert lines[0].startswith(f"{ROOT / 'README.md'}:") and "YAML:" in lines[0]
    assert lines[1:] == ["0 passed, 0 failed; 1 spec not checked (not valid)"]


def test_measure_takes_its_depth_as_n_like_every_command(capsys):
    code, out, _ = run(capsys, "measure", str(SPECS / "koch-curve.yaml"), "-n", "2", "--json")
    assert code == 0 and [row["n"] for row in json.loads(out)] == [0, 1, 2]
    code, out, _ = run(capsys, "measure", str(SPECS / "koch-curve.yaml"), "--max-n", "1", "--json")
    assert code == 0 and [row["n"] for row in json.loads(out)] == [0, 1]


def test_a_long_error_is_cut_to_an_excerpt_saying_what_was_left_out():
    message = "\n".join(f"problem {i}" for i in range(25))
    cut = cli._cut(message).splitlines()
    assert cut[:10] == [f"problem {i}" for i in range(10)]
    assert cut[10:] == ["... and 15 lines more"]
    assert cli._cut("x" * 1200) == "x" * 500 + "... (700 characters more)"


def test_expand_into_a_pipe_closed_early_exits_quietly():
    # `lsyspipe expand ... | head -c 10`: the reader goes after ten bytes of 67 million.
    command = [
        sys.executable,
        "-m",
        "lsyspipe",
        "expand",
        str(SPECS / "koch-curve.yaml"),
        "-n",
        "12",
    ]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert process.stdout.read(10) == b"F+F--F+F+F"
    process.stdout.close()
    assert process.wait(timeout=60) == 0
    assert process.stderr.read() == b""


def test_expand_writes_the_word_as_bytes_with_a_newline(tmp_path):
    out = tmp_path / "word.txt"
    with out.open("wb") as file:
        subprocess.run(
            [sys.executable, "-m", "lsyspipe", "expand", str(SPECS / "algae.yaml"), "-n", "5"],
            stdout=file,
            check=True,
        )
    assert out.read_bytes() == b"ABAABABAABAAB\n"


@pytest.mark.parametrize(
    ("argv", "unloaded"),
    [
        (["validate", "specs/koch-curve.yaml"], ["numpy", "matplotlib", "cairocffi", "PIL"]),
        (["expand", "specs/koch-curve.yaml", "-n", "2"], ["matplotlib", "cairocffi", "PIL"]),
        (["render", "--help"], ["numpy", "yaml", "jsonschema", "matplotlib", "cairocffi"]),
        # Nothing changed: a gallery made here, with this machine's toolchain (the committed
        # one records the versions it was made with, which a fresh install may not have).
        (["gallery", "specs", "-o", "outputs", "--check"], ["numpy", "jinja2", "cairocffi", "PIL"]),
    ],
    ids=["validate", "expand", "help", "check"],
)
def test_each_command_imports_only_what_it_uses(argv, unloaded, built_gallery):
    cwd = ROOT
    if "--check" in argv:
        cwd = built_gallery(("koch-curve", "algae"))[0].parent
    program = (
        "import sys\nfrom lsyspipe import cli\ntry:\n    cli.main(sys.argv[1:])\n"
        "except SystemExit:\n    pass\n"
        f"print(sorted(m for m in {unloaded!r} if m in sys.modules))"
    )
    done = subprocess.run(
        [sys.executable, "-c", program, *argv], cwd=cwd, capture_output=True, text=True, check=True
    )
    assert "unchanged" in done.stdout or "--check" not in argv  # it did compare nothing afresh
    assert done.stdout.splitlines()[-1] == "[]"


@pytest.mark.slow
def test_expand_streams_a_word_larger_than_what_it_holds():
    """koch-curve at n = 13 is 156,587,348 symbols; written piece by piece from the
    derivation's memoised subtrees, the process never holds a copy of it."""
    measure = (
        "import resource, subprocess, sys\n"
        "subprocess.run([sys.executable, '-m', 'lsyspipe', 'expand', sys.argv[1], '-n', '13'],"
        " stdout=subprocess.DEVNULL, check=True)\n"
        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", measure, str(SPECS / "koch-curve.yaml")],
        capture_output=True,
        text=True,
        check=True,
    )
    assert int(done.stdout) * 1024 < 156_587_348 / 2  # peak resident bytes, under half of it


def test_a_depth_asked_for_is_refused_before_any_drawing_naming_the_deepest_that_fits(
    capsys, tmp_path, monkeypatch
):
    from lsyspipe.drawing import drawer

    def never(*_, **__):
        raise AssertionError("drew before refusing")

    monkeypatch.setattr(drawer, "drawing", never)
    monkeypatch.setattr(drawer, "drawings", never)
    koch = str(SPECS / "koch-curve.yaml")
    for command, n in (("animate", 40), ("render", 100)):
        code, _, err = run(capsys, command, koch, "-n", str(n), "-o", str(tmp_path))
        assert code == 1 and f"the word at n={n} would have" in err
        assert "lower -n to at most 12 or raise --max-symbols" in err


def test_an_angle_written_in_radians_gets_a_note(capsys, tmp_path):
    spec = tmp_path / "radians.yaml"
    spec.write_text("name: radians\naxiom: F\nrules: {F: F+F}\nangle: 2*pi/5\n")
    code, out, _ = run(capsys, "validate", str(spec))
    assert code == 0
    assert f"note: {spec}:4:1: angle: 2*pi/5 is 1.257 degrees: angles are in degrees" in out
    assert "(for 72 degrees, write 72)" in out


def test_the_house_rules_are_notes_and_errors_with_strict(capsys, tmp_path):
    spec = tmp_path / "bare.yaml"
    spec.write_text("name: bare\naxiom: F\nrules: {F: F+F}\ndescription: short\n")
    code, out, _ = run(capsys, "validate", str(spec))
    assert code == 0 and out.splitlines()[-1] == "ok: 1 spec (4 notes)"
    wanted = f"{spec}:4:1: description: add a description of at least 80 characters (it has 5)"
    assert f"note: {wanted}" in out
    code, out, _ = run(capsys, "validate", "--strict", str(spec))
    assert code == 1 and out.splitlines()[-1] == "4 errors in 1 spec"
    assert out.splitlines()[1].startswith(f"{spec}:1:1: title: add a title")
    assert wanted in out and f"{spec}:1:1: expect: add an expect block" in out


def test_relative_paths_that_are_missing_name_the_current_folder(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for command in (["gallery", "--check"], ["gallery"], ["validate"]):
        code, _, err = run(capsys, *command)
        assert code == 1
        assert err == (
            f"error: specs: cannot read: no such file or folder in the current folder, {tmp_path}\n"
        )
    (tmp_path / "specs").mkdir()
    shutil.copy(SPECS / "algae.yaml", tmp_path / "specs")
    code, _, err = run(capsys, "gallery", "--check")
    assert err == (
        "error: outputs: no such file or folder in the current folder, "
        f"{tmp_path}: there is no gallery to compare with\n"
    )


def test_a_file_that_cannot_be_written_is_named_never_its_scratch_file(capsys, tmp_path):
    (tmp_path / "a-file").write_text("")
    for folder in ("/proc", str(tmp_path / "a-file")):
        code, _, err = run(capsys, "export", str(SPECS / "koch-curve.yaml"), "-o", f"{folder}/x.py")
        assert code == 1 and ".x.py." not in err, err
        assert err.startswith(f"error: {folder}") and "cannot write" in err


def test_a_file_that_is_not_a_fractint_file_is_said_to_be_one(capsys, tmp_path):
    code, _, err = run(capsys, "import", "fractint", str(SPECS / "koch-curve.yaml"))
    assert code == 1
    assert "not a Fractint L-system file: no entry of the form 'Name { Axiom F ... }'" in err
    assert "it looks like a lsyspipe spec" in err


def test_a_depth_whose_word_has_thousands_of_digits_is_refused_saying_its_magnitude(capsys):
    code, _, err = run(capsys, "render", str(SPECS / "koch-curve.yaml"), "-n", "9000")
    assert code == 1 and "would have about 10^5418 symbols" in err
    assert "lower -n to at most 12" in err


def test_the_library_names_its_keywords_and_the_cli_its_flags(capsys):
    from lsyspipe import pipeline
    from lsyspipe.errors import LsysError

    koch = pipeline.load(SPECS / "koch-curve.yaml")
    with pytest.raises(LsysError) as caught:
        pipeline.show(koch, n=13)
    assert str(caught.value).endswith("; lower n to at most 12 or raise limits.max_memory")
    assert "--" not in str(caught.value)
    code, _, err = run(capsys, "render", str(SPECS / "koch-curve.yaml"), "-n", "13")
    assert code == 1 and err.endswith("; lower -n to at most 12 or raise --max-memory\n")


def test_no_string_of_the_library_names_a_flag():
    # The CLI words the advice of an error with its flags (cli.FLAGS): elsewhere, a string
    # that names one would reach the Python API's users too.
    import ast

    flags = tuple(cli.FLAGS.values())
    found = []
    for path in sorted((ROOT / "lsyspipe").rglob("*.py")):
        if path.parent.name == "cli":
            continue
        tree = ast.parse(path.read_text())
        parts = {id(v) for n in ast.walk(tree) if isinstance(n, ast.JoinedStr) for v in n.values}
        for node in ast.walk(tree):
            if isinstance(node, ast.JoinedStr):  # an f-string, its values as {}
                text = "".join(
                    v.value if isinstance(v, ast.Constant) else "{}" for v in node.values
                )
            elif isinstance(node, ast.Constant) and isinstance(node.value, str):
                text = "" if id(node) in parts else node.value
            else:
                continue
            words = text.replace("(", " ").replace(")", " ").replace(",", " ").split()
            found += [f"{path.name}: {text!r}" for w in words if w in flags]
    assert found == []


def test_the_check_says_what_it_found_and_what_it_wrote(capsys, tmp_path):
    specs = tmp_path / "specs"
    specs.mkdir()
    shutil.copy(SPECS / "koch-curve.yaml", specs)
    out = tmp_path / "outputs"
    assert run(capsys, "gallery", str(specs), "-o", str(out))[0] == 0
    shutil.copy(SPECS / "algae.yaml", specs)
    code, stdout, err = run(capsys, "gallery", str(specs), "-o", str(out), "--check")
    assert code == 1 and err.splitlines() == ["[1/1] algae made"]
    report = out / "_diff" / "report.html"
    assert stdout.splitlines() == [
        "new: algae: not in the baseline yet",
        f"1 spec differs from {out} or fails: the report in {report}; accept with "
        "'lsyspipe gallery --update'",
    ]
    assert "<style>" in report.read_text()
    koch = specs / "koch-curve.yaml"
    koch.write_text(koch.read_text().replace('stroke: "#1d3557"', 'stroke: "#9b2226"'))
    code, stdout, _ = run(capsys, "gallery", str(specs), "-o", str(out), "--check")
    lines = stdout.splitlines()
    assert lines[0] == "new: algae: not in the baseline yet"
    assert lines[1].startswith("changed: koch-curve: koch-curve.png differs by RMS ")
    assert lines[1].endswith(" (the tolerance is 2.0)") and "> 2.0" not in lines[1]
    assert lines[2] == (
        f"2 specs differ from {out} or fail: the report in {report}, before | after | "
        "difference of koch-curve beside it; accept with 'lsyspipe gallery --update'"
    )
