import numpy as np
import pytest

from lsyspipe.drawing.geometry import Geometry, fingerprint


def square() -> Geometry:
    p = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], dtype=float)
    return Geometry.from_segments(np.stack([p[:-1], p[1:]], axis=1))


def test_length_and_bounds():
    g = square()
    assert g.length() == 4.0
    b = g.bounds()
    assert (b.xmin, b.ymin, b.xmax, b.ymax, b.size) == (0, 0, 1, 1, 1)


def test_joined_segments_make_one_run_and_gaps_split_runs():
    g = square()
    assert [r.shape for r in g.runs()] == [(5, 2)]
    gap = Geometry.from_segments(np.array([[[0, 0], [1, 0]], [[2, 0], [3, 0]]], float))
    assert [r.tolist() for r in gap.runs()] == [[[0, 0], [1, 0]], [[2, 0], [3, 0]]]


def test_transformed_rotates_and_translates():
    g = square().transformed(90, (5, 0))
    np.testing.assert_allclose(g.segments[0], [[5, 0], [5, 1]], atol=1e-15)
    assert g.length() == pytest.approx(4.0)


def test_empty_geometry():
    g = Geometry.empty()
    assert g.is_empty and g.length() == 0.0 and g.bounds() is None and g.runs() == []


def test_a_path_ends_at_its_last_drawn_step_not_at_trailing_moves():
    # Vertices after every step: F F then a move and a push that draw nothing.
    vertices = np.array([[0, 0], [1, 0], [2, 0], [3, 0], [3, 0]], dtype=float)
    g = Geometry(vertices, np.array([1, 2]), np.zeros((0, 2)))
    assert [r.tolist() for r in g.runs()] == [[[0, 0], [1, 0], [2, 0]]]
    assert g.bounds().xmax == 2.0


def test_fingerprint_ignores_float_noise_on_exact_fractions_of_the_size():
    # 1/128 of the size is 7812.5 millionths: on a rounding edge of a plain decimal grid.
    def drawing(x: float) -> Geometry:
        return Geometry.from_segments(np.array([[[0, 0], [x, 0]], [[x, 0], [1, 0]]], float))

    exact = fingerprint(drawing(1 / 128))
    assert fingerprint(drawing(1 / 128 + 1e-15)) == exact
    assert fingerprint(drawing(1 / 128 - 1e-15)) == exact
    assert fingerprint(drawing(1 / 128 + 1e-5)) != exact
