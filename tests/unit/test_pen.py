"""The pen: parameters and ABOP's drawing state (width, colour, polygons, cut, step)."""

import numpy as np
import pytest

from lsyspipe import pipeline
from lsyspipe.drawing import drawer
from lsyspipe.errors import InterpretError, SpecError
from lsyspipe.pictures.render import png_drawing, svg_document
from lsyspipe.spec import loads
from lsyspipe.spec.modules import ModuleWord


def draw(text, word=None, n=0):
    spec = loads(text)
    return drawer.interpret(spec, pipeline.expand(spec, n) if word is None else word, n)


def test_parametric_steps_and_turns_take_their_arguments():
    geometry = draw("name: p\naxiom: F(2) +(90) F(3) -(45) f(1) F(1)\nrules: {}\n")
    np.testing.assert_allclose(
        geometry.segments,
        [
            [[0, 0], [2, 0]],
            [[2, 0], [2, 3]],
            [[2 + 0.5**0.5, 3 + 0.5**0.5], [2 + 2 * 0.5**0.5, 3 + 2 * 0.5**0.5]],
        ],
        atol=1e-12,
    )


def test_widths_are_set_by_an_argument_and_scaled_by_a_bare_bang():
    text = "name: p\naxiom: F !(4) F ! F [ !(1) F ] F\nrules: {}\nrender: {width_factor: 0.5}\n"
    geometry = draw(text)
    # 1 until set; then 4; a bare ! halves it; a branch's width is restored at its ].
    assert geometry.widths.tolist() == [1.0, 4.0, 2.0, 1.0, 2.0]


def test_a_quote_steps_through_the_palette_and_brackets_restore_the_colour():
    geometry = draw("name: p\naxiom: F ' F [ ' F ] F\nrules: {}\n")
    assert geometry.colors.tolist() == [0, 1, 2, 1]


def test_plain_drawings_carry_no_style():
    geometry = draw("name: p\naxiom: F+F\nrules: {}\n")
    assert geometry.widths is None and geometry.colors is None and not geometry.polygons


def test_braces_and_dots_make_a_filled_polygon():
    geometry = draw('name: p\naxiom: "\'{ . f . + f . + f . }"\nrules: {}\nangle: 90\n')
    (polygon,) = geometry.polygons
    np.testing.assert_allclose(polygon.points, [[0, 0], [1, 0], [1, 1], [0, 1]], atol=1e-12)
    assert polygon.color == 1
    assert geometry.segment_count == 0 and not geometry.is_empty
    assert geometry.bounds().size == pytest.approx(1.0)


def test_a_percent_cuts_the_rest_of_its_branch_and_nothing_else():
    geometry = draw("name: p\naxiom: F [ + F % F F [ F ] ] F\nrules: {}\n")
    assert geometry.segment_count == 3  # F, the first F of the branch, and the F after it
    np.testing.assert_allclose(geometry.segments[-1], [[1, 0], [2, 0]], atol=1e-12)


def test_a_cut_at_the_top_level_ends_the_drawing():
    assert draw("name: p\naxiom: F % F F\nrules: {}\n").segment_count == 1


def test_scale_step_multiplies_the_step_until_the_branch_ends():
    text = "name: p\naxiom: F [ s F s F ] F\nrules: {}\nactions:\n  s: {scale_step: 0.5}\n"
    geometry = draw(text)
    assert geometry.lengths().tolist() == pytest.approx([1, 0.5, 0.25, 1])


def test_a_parametric_bracket_error_is_located():
    # The loader refuses such an axiom; the pen still checks the words it is given.
    word = ModuleWord("F]", ((1.0,), ()))
    with pytest.raises(InterpretError, match="position 2 of the word pops an empty stack"):
        draw("name: p\naxiom: F(1)\nrules: {}\n", word)


def test_an_unclosed_branch_is_an_error():
    word = ModuleWord("F[F", ((1.0,), (), (1.0,)))
    with pytest.raises(InterpretError, match="never closed"):
        draw("name: p\naxiom: F(1)\nrules: {}\n", word)


def test_the_loader_refuses_a_parametric_axiom_whose_branch_is_never_closed():
    with pytest.raises(SpecError, match=r"axiom F\(1\) \[ F\(1\) opens a branch at module 2"):
        loads("name: p\naxiom: F(1) [ F(1)\nrules: {}\n")


def test_the_svg_has_a_stroke_per_width_and_colour_and_fills_polygons():
    text = (
        "name: p\naxiom: F !(3) F ' F '{ . f . + f . + f . }\nrules: {}\n"
        "render: {palette: ['#112233', '#445566', '#778899']}\n"
    )
    spec = loads(text)
    geometry = drawer.interpret(spec, pipeline.expand(spec, 0), 0)
    svg = svg_document(geometry, spec.style)
    assert svg.count('fill="none"') == 3
    assert 'stroke="#112233" stroke-width="10"' in svg
    assert 'stroke="#112233" stroke-width="30"' in svg
    assert 'stroke="#445566" stroke-width="30"' in svg
    assert 'fill="#778899" stroke="none"' in svg
    assert png_drawing(geometry, spec.style).startswith(b"\x89PNG")


def test_the_monopodial_tree_tapers_by_its_rule_and_stops_growing(root):
    spec = pipeline.load(root / "specs" / "monopodial-tree.yaml")
    geometry = pipeline.draw(spec, spec.iterations)
    # The trunk: !(w) F(l) with w times 0.707 and l times 0.9 from one segment to the next.
    trunk = [
        i
        for i, (start, end) in enumerate(geometry.segments)
        if abs(start[0]) < 1e-9 and abs(end[0]) < 1e-9
    ]
    widths = geometry.widths[trunk]
    assert widths[0] == 10
    np.testing.assert_allclose(widths[1:] / widths[:-1], 0.707)
    assert len(geometry.polygons) > 100  # the spent apices became leaves
    # Every rule has failed its condition by n = 20: the word no longer changes.
    assert pipeline.expand(spec, 20) == pipeline.expand(spec, 21) == pipeline.expand(spec, 30)
