import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "ci",
    derandomize=True,
    deadline=None,
    max_examples=60,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("dev", max_examples=100, deadline=None)
# tox -e fuzz: the fuzz suite run long; what it finds is kept in .hypothesis/ and tried first
# on the next run.
settings.register_profile(
    "fuzz",
    max_examples=int(os.environ.get("LSYSPIPE_FUZZ_EXAMPLES", "12000")),
    deadline=None,
    suppress_health_check=list(HealthCheck),
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "dev"))

# The paths every test module shares (``from ..conftest import ROOT, SPECS``).
ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"
BAD = ROOT / "tests" / "bad_specs"
BUNDLED_FRACTINT = ROOT / "tests" / "fractint" / "fractint.l"  # shipped with Fractint 19.6


def assert_same_drawing(actual, expected, tolerance=1e-12, heading=True):
    """Two geometries draw the same: segments, leaves and end within ``tolerance`` of the
    drawing's size (at least 1), and, with ``heading``, the same end heading."""
    size = max(expected.bounds().size, 1.0) if expected.bounds() else 1.0
    assert actual.segment_count == expected.segment_count
    np.testing.assert_allclose(actual.segments, expected.segments, atol=tolerance * size)
    np.testing.assert_allclose(actual.leaves, expected.leaves, atol=tolerance * size)
    np.testing.assert_allclose(actual.end, expected.end, atol=tolerance * size)
    if heading:
        assert actual.end_heading % 360 == pytest.approx(expected.end_heading % 360)


@pytest.fixture
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def _galleries(tmp_path_factory):
    """Galleries built once a session, by the names of their specs; only ever copied."""
    from lsyspipe import gallery

    made = {}

    def built(names):
        key = tuple(sorted(names))
        if key not in made:
            root = tmp_path_factory.mktemp("gallery")
            (root / "specs").mkdir()
            for name in key:
                shutil.copy(SPECS / f"{name}.yaml", root / "specs")
            gallery.build([root / "specs"], root / "outputs", jobs=2)
            made[key] = root
        return made[key]

    return built


@pytest.fixture
def built_gallery(tmp_path, _galleries):
    """``built_gallery(names)``: a folder of those specs and their gallery, in ``tmp_path``
    (``specs/`` and ``outputs/``), copied from one built once a session."""

    def copy(names):
        source = _galleries(names)
        shutil.copytree(source / "specs", tmp_path / "specs")
        shutil.copytree(source / "outputs", tmp_path / "outputs")
        return tmp_path / "specs", tmp_path / "outputs"

    return copy
