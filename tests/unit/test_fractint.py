"""The Fractint importer, checked against Fractint's documented semantics written out here
independently: a reader, a segment counter and a turtle of its own (y pointing down, as on
Fractint's screen, with its two headings), none of which uses the importer's code."""

import math
import re
from functools import cache

import numpy as np
import pytest

from lsyspipe import pipeline
from lsyspipe.errors import LsysError
from lsyspipe.exchange import fractint
from lsyspipe.pictures.render import svg_document
from lsyspipe.spec import load_spec

from ..conftest import BUNDLED_FRACTINT

BUNDLED = BUNDLED_FRACTINT


# --- Fractint, from its documentation ----------------------------------------------------


def read_entries(text):
    """{name: (angle, axiom, rules)}: lines lower-cased, ';' comments, a repeated rule
    appended to the first."""
    entries, name = {}, None
    for line in text.splitlines():
        code = line.split(";")[0]
        if name is None:
            if "{" in code:
                name, code = code.split("{")[0].strip(), code.split("{", 1)[1]
                entries[name] = [None, None, {}]
            else:
                continue
        words = code.lower().replace("=", " ", 1).split()
        if not words:
            continue
        if words[0] == "}":
            name = None
        elif words[0] == "angle":
            entries[name][0] = int(words[1])
        elif words[0] == "axiom":
            entries[name][1] = words[1]
        else:
            rules = entries[name][2]
            rules[words[0]] = rules.get(words[0], "") + (words[1] if len(words) > 1 else "")
    return {k: tuple(v) for k, v in entries.items()}


def commands(word):
    """Fractint's commands: @ / \\ c < > take the number after them (@ also i and q)."""
    return re.findall(r"@[iq]{0,2}[\d.]*|[/\\c<>][\d.]*|.", word)


def count_segments(axiom, rules, n):
    """F and D draw; a command with a rule is rewritten while depth remains."""
    compiled = {k: commands(v) for k, v in rules.items()}

    @cache
    def count(command, depth):
        if depth and command in compiled:
            return sum(count(c, depth - 1) for c in compiled[command])
        return int(command in ("f", "d"))

    return sum(count(c, n) for c in commands(axiom))


def number(text):
    digits = re.match(r"[\d]*\.?[\d]*", text).group()
    value = float(digits) if digits not in ("", ".") else 0.0
    return max(value, 0.0)


def fractint_turtle(angle, axiom, rules, n):
    """Fractint's turtle on its screen (y down): F/G follow a heading in steps of 360/angle,
    which + (one step less), - (one more) and | (half the steps, rounded down) change; D/M
    follow a heading in degrees, which \\ (less) and / (more) change; ! swaps + with - and
    \\ with /; @ scales the step; C, <, > pick colours; [ ] save everything."""
    word = commands(axiom)
    for _ in range(n):
        word = [
            c
            for command in word
            for c in (commands(rules[command]) if command in rules else [command])
        ]
    x = y = 0.0
    steps, degrees, reverse, size, color = 0, 0.0, False, 1.0, 15
    stack, segments, colors = [], [], []
    for c in word:
        head = c[0]
        if head in "fgdm":
            theta = 2 * math.pi * steps / angle if head in "fg" else math.radians(degrees)
            nx, ny = x + size * math.cos(theta), y + size * math.sin(theta)
            if head in "fd":
                segments.append(((x, y), (nx, ny)))
                colors.append(color)
            x, y = nx, ny
        elif head in "+-":
            steps = (steps + (-1 if (head == "+") != reverse else 1)) % angle
        elif head == "|":
            steps = (steps + angle // 2) % angle
        elif head in "\\/":
            degrees += (-1 if (head == "\\") != reverse else 1) * number(c[1:])
        elif head == "!":
            reverse = not reverse
        elif head == "@":
            flags = re.match(r"[iq]*", c[1:]).group()
            value = number(c[1 + len(flags) :])
            value = math.sqrt(value) if "q" in flags and value else value
            size *= 1 / value if "i" in flags and value else value
        elif head == "c":
            color = int(number(c[1:])) % 256
        elif head == "<":
            color = (color + int(number(c[1:]))) % 256 or 1
        elif head == ">":
            color = (color - int(number(c[1:]))) % 256 or 255
        elif head == "[":
            stack.append((x, y, steps, degrees, reverse, size, color))
        elif head == "]":
            x, y, steps, degrees, reverse, size, color = stack.pop()
    return segments, colors


@cache
def bundled():
    return read_entries(BUNDLED.read_text())


@pytest.fixture(scope="module")
def imported(tmp_path_factory):
    out = tmp_path_factory.mktemp("fractint")
    results = pipeline.import_fractint(BUNDLED, out)
    return {r.entry: r for r in results}


# --- the bundled file --------------------------------------------------------------------


def test_every_entry_of_the_bundled_file_is_imported(imported):
    assert len(bundled()) == 69
    assert sorted(imported) == sorted(bundled())
    assert [r.error for r in imported.values() if r.error] == []


@pytest.mark.parametrize("entry", sorted(bundled()))
def test_imported_segment_counts_equal_fractints(entry, imported):
    spec = load_spec(imported[entry].path)
    _, axiom, rules = bundled()[entry]
    for n in range(5):
        assert pipeline.draw(spec, n).segment_count == count_segments(axiom, rules, n), n
    assert svg_document(pipeline.draw(spec, 2), spec.style).startswith("<?xml")


@pytest.mark.parametrize("entry", sorted(bundled()))
def test_imported_drawings_are_fractints_seen_with_y_up(entry, imported):
    spec = load_spec(imported[entry].path)
    angle, axiom, rules = bundled()[entry]
    segments, colors = fractint_turtle(angle, axiom, rules, 3)
    ours = pipeline.draw(spec, 3)
    expected = np.asarray(segments, dtype=float).reshape(-1, 2, 2) * [1, -1]  # y up
    np.testing.assert_allclose(ours.segments, expected, atol=1e-9)
    palette = spec.style.colors
    drawn = (
        [palette[0]] * len(segments)
        if ours.colors is None
        else [palette[i % len(palette)] for i in ours.colors]
    )
    vga = fractint._vga_palette()
    assert drawn == [vga[c] if spec.style.palette else palette[0] for c in colors]


# --- reading and refusing ----------------------------------------------------------------


def import_text(tmp_path, text, **kwargs):
    source = tmp_path / "test.l"
    source.write_text(text)
    return pipeline.import_fractint(source, tmp_path / "out", **kwargs)


def test_comments_names_case_and_repeated_rules(tmp_path):
    (result,) = import_text(
        tmp_path,
        "; before\nMyCurve { ; first\n ; second\n  ANGLE=4;\n  Axiom fX\n  x=F+\n  X=x\n}\n",
    )
    spec = load_spec(result.path)
    assert (result.name, spec.title) == ("my-curve", "MyCurve")
    assert spec.description == "first second"
    assert spec.axiom == "FX" and spec.rules["X"].successors == ("F+X",)
    assert spec.angle.exact == 90
    assert "entry MyCurve (line 2)" in result.path.read_text()


def test_a_bad_entry_is_refused_with_its_reason_and_the_others_are_written(tmp_path):
    results = import_text(
        tmp_path,
        "Good {\n angle 4\n axiom F\n F=F+F\n}\n"
        "Reserved {\n angle 4\n axiom F\n +=F\n}\n"
        "NoAngle {\n axiom F\n}\n"
        "Unmatched {\n angle 4\n axiom F]F\n}\n"
        "Colours {\n angle 4\n axiom F<2F\n}\n"
        "Headings {\n angle 4\n axiom F+D\n}\n"
        "Extra {\n angle 4\n axiom F F\n}\n",
    )
    errors = {r.entry: r.error for r in results}
    assert errors["Good"] == ""
    assert "'+' is a command, it cannot have a rule" in errors["Reserved"]
    assert "no angle" in errors["NoAngle"]
    assert "a ] without its [" in errors["Unmatched"]
    assert "steps 2 colours" in errors["Colours"]
    assert "cannot be drawn with one heading" in errors["Headings"]
    assert "text after the command: 'f'" in errors["Extra"]
    assert [r.entry for r in results if r.path] == ["Good"]


def test_only_picks_entries_in_any_case_and_names_a_missing_one(tmp_path):
    text = "A {\n angle 4\n axiom F\n}\nB {\n angle 4\n axiom F\n}\n"
    assert [r.entry for r in import_text(tmp_path, text, only=["b"])] == ["B"]
    with pytest.raises(LsysError, match="no entry named C"):
        import_text(tmp_path, text, only=["C"])


def test_bang_swaps_turns_until_the_branch_ends(tmp_path):
    (result,) = import_text(tmp_path, "S {\n angle 4\n axiom F[!+F]+F\n}\n")
    geometry = pipeline.draw(load_spec(result.path), 0)
    # F east; in the branch ! makes + turn right: south; after ] + turns left: north.
    np.testing.assert_allclose(
        geometry.segments, [[[0, 0], [1, 0]], [[1, 0], [1, -1]], [[1, 0], [1, 1]]], atol=1e-12
    )


def test_the_cli_imports_and_validates(tmp_path, capsys):
    from lsyspipe import cli

    out = tmp_path / "fr"
    assert cli.main(["import", "fractint", str(BUNDLED), "-o", str(out), "--only", "Koch1"]) == 0
    assert capsys.readouterr().out.endswith(f"wrote 1 of 1 entry to {out}/\n")
    assert cli.main(["validate", str(out)]) == 0


@pytest.mark.slow
def test_a_gallery_of_imported_specs_is_built_beside_the_bundled_one(tmp_path):
    from lsyspipe import gallery

    specs = tmp_path / "fractint"
    pipeline.import_fractint(BUNDLED, specs, only=["Koch1", "Dragon", "ColorPenrose1"])
    result = gallery.build([specs], tmp_path / "outputs-fractint", jobs=1)
    assert not result.failed
    index = (tmp_path / "outputs-fractint" / "index.html").read_text()
    for name in ("koch1", "dragon", "color-penrose1"):
        assert (tmp_path / "outputs-fractint" / name / f"{name}.png").exists()
        assert name in index
