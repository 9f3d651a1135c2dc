"""The README's and the docs' examples are the commands' real output: every ``$ lsyspipe
...`` line of a code block is run, and what it prints must be the lines that follow it.
Commands that build galleries, time themselves or read files outside the repository are
shown, not run here (``/usr/bin/time``, ``gallery``, ``import``)."""

import shlex

import pytest

from lsyspipe import cli

from .conftest import ROOT

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
README = "\n".join(page.read_text("utf-8") for page in PAGES)
NOT_RUN = ("gallery", "import")
#: Where an example's files are, when not at the root.
FOLDERS = {
    name: ROOT / "tests" / "bad_specs"
    for name in ("many-mistakes.yaml", "unbalanced-branch.yaml", "iterations-over-budget.yaml")
}


def blocks():
    """The README's code blocks, each as its lines."""
    found, current = [], None
    for line in README.splitlines():
        if line.startswith("```"):
            if current is None:
                current = []
            else:
                found.append(current)
                current = None
        elif current is not None:
            current.append(line)
    return found


def examples():
    found = []
    for lines in blocks():
        starts = [i for i, line in enumerate(lines) if line.startswith("$ ")]
        for k, i in enumerate(starts):
            end = starts[k + 1] if k + 1 < len(starts) else len(lines)
            argv = shlex.split(lines[i][2:], comments=True)
            if argv[0] != "lsyspipe" or argv[1] in NOT_RUN:
                break  # what follows in the block may need what this one made
            found.append((argv[1:], lines[i + 1 : end]))
    return found


@pytest.mark.parametrize(("argv", "shown"), examples(), ids=lambda v: " ".join(v)[:60])
def test_the_readme_shows_what_the_command_prints(argv, shown, capsys, monkeypatch):
    folder = next((FOLDERS[a] for a in argv if a in FOLDERS), ROOT)
    monkeypatch.chdir(folder)
    cli.main(argv)
    out, err = capsys.readouterr()
    assert (out + err).splitlines() == shown


def test_the_readme_has_examples_to_check():
    assert len(examples()) >= 5
