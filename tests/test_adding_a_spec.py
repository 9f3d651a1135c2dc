"""Adding a fractal is writing one YAML file: on a copy of the repository, the spec of the
README's quick start, the walkthrough's (docs/adding-a-fractal.md) and a spec of only a
name, an axiom and rules, accepted into the gallery with ``lsyspipe gallery --update``, leave
every test that reads ``specs/`` passing."""

import re
import shutil
import subprocess
import sys

import pytest

from .conftest import ROOT

#: What a copy of the repository leaves out: made by tools, never read by the tests.
LEFT_OUT = shutil.ignore_patterns(".git", ".tox", "__pycache__", "*.egg-info", "renders")
#: The tests that read the bundled specs or the committed gallery, and the README's
#: examples: what a new spec could break.
READING_SPECS = ["tests/test_specs.py", "tests/test_outputs_baseline.py", "tests/test_readme.py"]
MINIMAL = "name: sierpinski-carpet-sketch\naxiom: F\nrules:\n  F: F+F-F-F+F\n"


def written(page: str) -> tuple[str, str]:
    """The file name and text of the spec that ``page`` says to write (``specs/NAME.yaml``,
    then the YAML block that names it)."""
    text = (ROOT / page).read_text("utf-8")
    name = re.search(r"`specs/([a-z0-9-]+\.yaml)`", text).group(1)
    block = re.search(rf"```yaml\n(#[^\n]*\nname: {name[:-5]}\b.*?)```", text, re.S)
    return name, block.group(1)


@pytest.mark.slow
def test_a_spec_added_as_the_readme_shows_leaves_the_tests_passing(tmp_path):
    copy = tmp_path / "lsyspipe"
    shutil.copytree(ROOT, copy, ignore=LEFT_OUT)
    for page in ("README.md", "docs/adding-a-fractal.md"):
        name, text = written(page)
        (copy / "specs" / name).write_text(text)
    (copy / "specs" / "sierpinski-carpet-sketch.yaml").write_text(MINIMAL)

    def run(*argv):
        # The copy's own lsyspipe (the current folder comes first on the path with -m).
        done = subprocess.run(
            [sys.executable, "-m", *argv], cwd=copy, capture_output=True, text=True
        )
        return done.returncode, done.stdout + done.stderr

    code, said = run("lsyspipe", "validate", "specs")
    assert code == 0, said
    assert "note: specs/sierpinski-carpet-sketch.yaml:1:1: description: add a description" in said
    code, said = run("lsyspipe", "gallery", "--update", "--jobs", "2")
    assert code == 0, said
    assert re.search(r"\(3 rendered, \d+ unchanged[;)]", said), said  # only the new ones
    code, said = run("pytest", *READING_SPECS, "-p", "no:cacheprovider", "-q", "-n", "0")
    assert code == 0, said[-3000:]
