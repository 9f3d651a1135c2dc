"""The Python API takes what users have: a Spec, a path, YAML text or a mapping, and
prints what it gives in one readable line."""

import inspect

import pytest

import lsyspipe
from lsyspipe import pipeline
from lsyspipe.spec.model import Spec

from ..conftest import SPECS

KOCH = SPECS / "koch-curve.yaml"
TEXT = "name: koch\naxiom: F\nrules: {F: F+F--F+F}\nangle: 60\nscale: 1/3\n"
MAPPING = {"name": "koch", "axiom": "F", "rules": {"F": "F+F--F+F"}, "angle": 60, "scale": "1/3"}


@pytest.mark.parametrize("given", [pipeline.load(KOCH), KOCH, str(KOCH), TEXT, MAPPING], ids=type)
def test_every_function_that_takes_a_spec_takes_a_spec_a_path_text_or_a_mapping(given, tmp_path):
    assert pipeline.draw(given, 2).segment_count == 16
    assert pipeline.expand(given, 1) == b"F+F--F+F"
    assert pipeline.counts(given, 3)["F"] == 64
    assert pipeline.show(given, 1).geometry.segment_count == 4
    assert "<svg" in pipeline.strip(given, 2).svg
    assert [p.suffix for p in pipeline.render(given, 1, tmp_path).paths] == [".svg", ".png"]
    assert pipeline.measure_spec(given, 2)[-1].segments == 16
    assert "import turtle" in pipeline.export(given, 1)
    assert pipeline.animation(given, 1).frames == 2


def test_every_function_that_takes_a_spec_says_so_in_its_signature():
    for name in pipeline.__all__:
        function = getattr(pipeline, name)
        if inspect.isfunction(function) and "spec" in inspect.signature(function).parameters:
            annotation = inspect.signature(function).parameters["spec"].annotation
            assert annotation == "SpecLike", name


def test_a_spec_and_a_geometry_print_as_one_line():
    spec = pipeline.load(KOCH)
    assert repr(spec) == (
        "Spec('koch-curve', axiom='F', rules={F: F+F--F+F}, angle=60, scale=1/3, iterations=5)"
    )
    shown = repr(pipeline.draw(spec, 3))
    assert shown == "Geometry(64 segments, 0 leaves, bounds [0, 1] x [0, 0.2887])"


def test_the_package_lists_its_public_api():
    names = dir(lsyspipe)
    assert {"load", "loads", "draw", "show", "Spec", "Geometry", "Limits", "LsysError"} <= set(
        names
    )
    assert not [n for n in names if n.startswith("_") and n != "__version__"]
    assert all(getattr(lsyspipe, n) is not None for n in names)
    assert isinstance(lsyspipe.loads(TEXT), Spec)
