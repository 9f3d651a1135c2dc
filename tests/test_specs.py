"""Every spec in specs/ is itself a test: it validates, renders, and meets its expect block."""

import pytest

from lsyspipe import pipeline
from lsyspipe.drawing.drawer import interpret
from lsyspipe.measurement.verify import verify
from lsyspipe.rewriting.rewrite import expand

from .conftest import SPECS

SPEC_FILES = sorted(SPECS.glob("*.yaml"))

# Published segment counts, written here independently of the specs' own expect blocks.
PUBLISHED_SEGMENTS = {
    "koch-curve": lambda n: 4**n,
    "koch-snowflake": lambda n: 3 * 4**n,
    "heighway-dragon": lambda n: 2**n,
    "levy-c-curve": lambda n: 2**n,
    "hilbert-curve": lambda n: 4**n - 1,
    "moore-curve": lambda n: 4 ** (n + 1) - 1,
    "peano-curve": lambda n: 9**n - 1,
    "gosper-curve": lambda n: 7**n,
    "minkowski-sausage": lambda n: 8**n,
    "sierpinski-arrowhead": lambda n: 3**n,
    "sierpinski-triangle": lambda n: 3 ** (n + 1),
    "cesaro-torn-square": lambda n: 4 * 4**n,
    "algae": lambda n: 0,
}

REQUIRED = {
    "koch-curve",
    "koch-snowflake",
    "sierpinski-triangle",
    "sierpinski-arrowhead",
    "heighway-dragon",
    "levy-c-curve",
    "hilbert-curve",
    "moore-curve",
    "peano-curve",
    "minkowski-sausage",
    "gosper-curve",
    "cesaro-torn-square",
    "binary-tree",
    "fractal-plant",
    "algae",
}


def test_the_library_holds_every_fractal_of_the_notes():
    names = {p.stem for p in SPEC_FILES}
    assert names >= REQUIRED
    assert any(pipeline.load(p).stochastic for p in SPEC_FILES)


@pytest.mark.parametrize("path", SPEC_FILES, ids=lambda p: p.stem)
def test_spec_validates_under_its_own_name(path):
    # What the project asks beyond the schema (a description, an expect block) is
    # `lsyspipe validate --strict`'s to say, with the line to add it at, not a test's.
    assert pipeline.load(path).name == path.stem


@pytest.mark.parametrize("path", SPEC_FILES, ids=lambda p: p.stem)
def test_spec_renders_at_its_default_depth(path, tmp_path):
    spec = pipeline.load(path)
    result = pipeline.render(spec, out_dir=tmp_path)
    assert [p.suffix for p in result.paths] == [".svg", ".png"]
    assert all(p.stat().st_size > 100 for p in result.paths)


@pytest.mark.parametrize("path", SPEC_FILES, ids=lambda p: p.stem)
def test_spec_meets_its_expect_block(path):
    checks = verify(pipeline.load(path))
    assert [f"{c.check}: {c.measured}" for c in checks if not c.ok] == []


@pytest.mark.parametrize("name", sorted(PUBLISHED_SEGMENTS))
def test_segment_counts_agree_with_the_published_systems(name):
    spec = pipeline.load(next(p for p in SPEC_FILES if p.stem == name))
    for n in range(6):
        assert interpret(spec, expand(spec, n), n).segment_count == PUBLISHED_SEGMENTS[name](n)
