"""Plotter output, read back with vpype's own reader (and HPGL with a parser of its
commands, and a real HPGL renderer where one is installed)."""

import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given

from lsyspipe import pipeline
from lsyspipe.drawing import drawer
from lsyspipe.errors import ExpansionLimitError, LsysError
from lsyspipe.exchange import plotter
from lsyspipe.limits import Limits

from ..conftest import ROOT, SPECS
from ..strategies import specs

vp = pytest.importorskip("vpype")

MM = plotter.PER_MM  # CSS pixels to the millimetre


def _lines(doc):
    """Every stroke of ``doc``, layer by layer, as complex points."""
    return [line for layer in doc.layers.values() for line in layer]


def _page_points(spec, n, sheet):
    """The drawing's runs as the page should hold them, worked out here: fitted inside the
    margins, centred, y turned down."""
    geometry = drawer.drawing(drawer.plan(spec, n))[1]
    b = geometry.bounds()
    room_x, room_y = sheet.width - 2 * sheet.margin, sheet.height - 2 * sheet.margin
    scale = min(room_x / b.width, room_y / b.height)
    left, top = (sheet.width - b.width * scale) / 2, (sheet.height - b.height * scale) / 2
    return [
        (run[:, 0] - b.xmin) * scale + left + 1j * ((b.ymax - run[:, 1]) * scale + top)
        for run in geometry.runs()
    ]


def test_the_svg_vpype_reads_back_has_the_drawing_s_lines_on_the_page_within_a_micrometre(
    tmp_path,
):
    spec = pipeline.load(SPECS / "fractal-plant.yaml")
    doc = pipeline.plot(spec, 4, sort="none", page="a5", margin="12mm")
    path = pipeline.write_plot(doc, tmp_path / "plant.svg")
    read = vp.read_multilayer_svg(str(path), quantization=0.01)
    expected = _page_points(spec, 4, plotter.page("a5", "12mm"))
    found = _lines(read)
    assert len(found) == len(expected)
    for a, b in zip(found, expected, strict=True):
        assert a.shape == b.shape and np.abs(a - b).max() / MM < 1e-3  # mm
    assert read.page_size == pytest.approx((148 * MM, 210 * MM), abs=1e-3)


@pytest.mark.parametrize("sort", plotter.SORTS)
def test_a_curve_drawn_as_one_path_is_one_stroke_with_no_pen_up_travel(sort):
    figures = pipeline.plot_figures(pipeline.plot(SPECS / "heighway-dragon.yaml", 8, sort=sort))
    assert figures.strokes == 1 and figures.pen_up == 0 == figures.pen_up_unsorted


@pytest.mark.parametrize("path", sorted(SPECS.glob("*.yaml")), ids=lambda p: p.stem)
def test_sorting_never_lengthens_the_pen_up_travel_of_a_bundled_spec(path):
    spec = pipeline.load(path)
    n = min(spec.iterations, 5)
    for sort in ("greedy", "two-opt"):
        figures = pipeline.plot_figures(pipeline.plot(spec, n, sort=sort))
        assert figures.pen_up <= figures.pen_up_unsorted * (1 + 1e-9) + 1e-9


def test_the_fractal_plant_s_pen_up_travel_sorted_is_at_most_half_the_turtle_s():
    figures = pipeline.plot_figures(pipeline.plot(SPECS / "fractal-plant.yaml"))
    assert figures.pen_up <= figures.pen_up_unsorted / 2


@pytest.mark.parametrize("name", ["fractal-plant", "hogeweg-hesper-e", "binary-tree"])
def test_two_opt_travels_no_further_than_the_best_of_vpype_s_own_two_opt_orders(name):
    import copy

    import vpype_cli

    spec = pipeline.load(SPECS / f"{name}.yaml")
    n = min(spec.iterations, 5)
    turtle_order = plotter.document(
        drawer.drawing(drawer.plan(spec, n))[1], spec.style, plotter.page()
    )
    theirs = min(
        plotter.figures(
            vpype_cli.execute(steps, copy.deepcopy(turtle_order)), turtle_order, 1
        ).pen_up
        for steps in ("linesort --two-opt", "linemerge linesort --two-opt")
    )
    ours = pipeline.plot_figures(pipeline.plot(spec, n, sort="two-opt")).pen_up
    assert ours <= theirs * 1.05


def test_each_pen_colour_is_a_layer_named_and_coloured(tmp_path):
    doc = pipeline.plot(SPECS / "monopodial-tree.yaml", 12)
    colours = [str(layer.property(vp.METADATA_FIELD_COLOR)) for layer in doc.layers.values()]
    assert colours == ["#5c4033", "#52b788"]  # the palette's: wood, then the leaves' polygons
    svg = pipeline.write_plot(doc, tmp_path / "tree.svg").read_text()
    assert len(re.findall(r'inkscape:groupmode="layer"', svg)) == 2
    assert 'stroke="#52b788"' in svg and "pen 2 #52b788" in svg
    leaves = pipeline.plot(SPECS / "binary-tree.yaml", 4)
    leaf = [
        layer for layer in leaves.layers.values() if str(layer.property("vp_color")) == "#52b788"
    ]
    assert len(leaf) == 1 and all(abs(line[0] - line[-1]) < 1e-9 for line in leaf[0])  # circles


@pytest.mark.parametrize(
    ("page", "landscape", "size"),
    [("a4", False, (210, 297)), ("a4", True, (297, 210)), ("200x100mm", False, (100, 200))],
)
def test_the_drawing_fits_inside_the_page_s_margins_and_is_centred(page, landscape, size):
    doc = pipeline.plot(
        SPECS / "koch-snowflake.yaml", 3, page=page, margin="20mm", landscape=landscape
    )
    width, height = (s * MM for s in size)
    assert doc.page_size == pytest.approx((width, height))
    xmin, ymin, xmax, ymax = doc.bounds()
    margin = 20 * MM
    assert xmin >= margin - 1e-6 and ymin >= margin - 1e-6
    assert xmax <= width - margin + 1e-6 and ymax <= height - margin + 1e-6
    assert (xmin + xmax) / 2 == pytest.approx(width / 2) and (ymin + ymax) / 2 == pytest.approx(
        height / 2
    )
    touches = [xmin - margin, width - margin - xmax, ymin - margin, height - margin - ymax]
    assert min(touches) == pytest.approx(0, abs=1e-6)  # as large as the margins allow


def _hpgl_strokes(text):
    """The pen-down strokes of HPGL (IN, SP, PU x,y, PR and PA, PD x,y,...), in plotter
    units, absolute."""
    strokes, x, y, relative, down = [], 0, 0, False, False
    for command in filter(None, (c.strip() for c in text.split(";"))):
        code, numbers = command[:2], [int(v) for v in re.findall(r"-?\d+", command[2:])]
        if code in ("PR", "PA"):
            relative = code == "PR"
            continue
        if code not in ("PU", "PD"):
            continue
        if code == "PD" and not down:
            strokes.append([(x, y)])
        down = code == "PD"
        for dx, dy in zip(numbers[::2], numbers[1::2], strict=True):
            x, y = (x + dx, y + dy) if relative else (dx, dy)
            if down:
                strokes[-1].append((x, y))
    return [np.asarray(s, dtype=float) for s in strokes]


def test_hpgl_for_a_device_reads_back_to_the_page_s_points(tmp_path):
    doc = pipeline.plot(SPECS / "fractal-plant.yaml", 3, sort="none", page="a4", landscape=True)
    text = pipeline.write_plot(doc, tmp_path / "plant.hpgl", "hpgl", "hp7475a").read_text()
    strokes = _hpgl_strokes(text)
    lines = _lines(doc)
    assert len(strokes) == len(lines)
    config = vp.config_manager.get_plotter_config("hp7475a")
    unit = config.plotter_unit_length  # CSS pixels per plotter unit
    ox, oy = config.paper_config("a4").origin_location
    for stroke, line in zip(strokes, lines, strict=True):
        expected = np.stack([(line.real - ox) / unit, (oy - line.imag) / unit], axis=1)
        assert stroke.shape == expected.shape
        assert np.abs(stroke - expected).max() <= 1  # a plotter unit: 0.025 mm


@pytest.mark.skipif(shutil.which("hp2xx") is None, reason="hp2xx is not installed")
def test_a_real_hpgl_renderer_draws_the_plant(tmp_path):
    from PIL import Image

    doc = pipeline.plot(SPECS / "fractal-plant.yaml", 5, page="a4", landscape=True)
    path = pipeline.write_plot(doc, tmp_path / "plant.hpgl", "hpgl", "hp7475a")
    subprocess.run(
        ["hp2xx", "-q", "-m", "png", "-d", "100", "-f", str(tmp_path / "plant.png"), str(path)],
        check=True,
        capture_output=True,
        cwd=tmp_path,
    )
    ink = np.asarray(Image.open(tmp_path / "plant.png").convert("L")) < 128
    rows, columns = np.flatnonzero(ink.any(axis=1)), np.flatnonzero(ink.any(axis=0))
    assert ink.sum() > 1000  # it drew something, of some size
    # Where it drew, it drew the plant's strokes: the ink spans what they span.
    strokes = _hpgl_strokes(path.read_text())
    points = np.concatenate(strokes)
    span = points.max(axis=0) - points.min(axis=0)
    drawn = (np.ptp(columns) + 1, np.ptp(rows) + 1)
    assert (drawn[0] > drawn[1]) == (span[0] > span[1])
    assert drawn[0] / drawn[1] == pytest.approx(span[0] / span[1], rel=0.05)


def test_a_plot_over_the_points_budget_is_refused_before_drawing_naming_the_deepest_that_fits(
    monkeypatch,
):
    monkeypatch.setattr(drawer, "drawing", lambda *a: pytest.fail("drew before refusing"))
    with pytest.raises(ExpansionLimitError) as refused:
        pipeline.plot(SPECS / "koch-curve.yaml", 12, limits=Limits(max_plot_points=10**6))
    assert "plotting n=12 takes 16,777,217 points" in str(refused.value)
    assert refused.value.advice.fits == 9  # 4^9 + 1 points fit, 4^10 + 1 do not


def test_two_opt_over_its_strokes_budget_is_refused_before_any_pass():
    with pytest.raises(ExpansionLimitError, match="2-opt is over the budget of 10 strokes"):
        pipeline.plot(
            SPECS / "fractal-plant.yaml", 3, sort="two-opt", limits=Limits(max_two_opt_strokes=10)
        )


@given(specs())
def test_the_points_predicted_are_never_fewer_than_the_strokes_have(spec):
    for n in range(4):
        geometry = drawer.drawing(drawer.plan(spec, n))[1]
        assert plotter.predicted_points(spec, n) >= plotter.points_of(geometry)


def test_a_bad_page_margin_or_sort_is_a_one_line_error():
    for keywords, said in (
        ({"page": "b9"}, "not a page size (a6, a5, a4"),
        ({"margin": "a lot"}, "not a length"),
        ({"margin": "200mm"}, "leaves nothing of the page"),
        ({"sort": "best"}, "cannot sort by 'best' (sorts: none, greedy, two-opt)"),
    ):
        with pytest.raises(LsysError, match=re.escape(said)):
            pipeline.plot(SPECS / "koch-curve.yaml", 2, **keywords)


def test_without_vpype_plot_says_how_to_install_it_and_exits_1(tmp_path):
    hidden = "import sys; sys.modules['vpype'] = None; sys.modules['vpype_cli'] = None\n"
    run = "from lsyspipe.cli import main; sys.exit(main(sys.argv[1:]))"
    done = subprocess.run(
        [
            sys.executable,
            "-c",
            hidden + run,
            "plot",
            str(SPECS / "koch-curve.yaml"),
            "-o",
            str(tmp_path / "k.svg"),
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert done.returncode == 1 and not (tmp_path / "k.svg").exists()
    assert done.stderr == f"error: {plotter.INSTALL}\n"


def test_a_gallery_card_gives_the_plotting_figures_which_the_check_leaves_out(tmp_path):
    from lsyspipe.gallery import entry, page
    from lsyspipe.limits import DEFAULT

    spec = pipeline.load(SPECS / "fractal-plant.yaml")
    metrics = entry.render_spec(spec, tmp_path, DEFAULT)
    figures = pipeline.plot_figures(pipeline.plot(spec))
    assert metrics["plotting"]["strokes"] == figures.strokes
    assert metrics["plotting"]["pen_up_mm"] == round(figures.pen_up)
    assert "Plotted on A4" in page.spec_html(metrics)
    without = {k: v for k, v in metrics.items() if k != "plotting"}  # made without vpype
    assert "Plotted on A4" not in page.spec_html(without)
    assert page.page_differences(without, metrics) == [] == page.page_differences(metrics, without)


def test_a_card_s_plotting_figures_are_kept_without_vpype_and_made_again_by_another(
    tmp_path, monkeypatch
):
    import json
    import shutil
    from importlib import metadata

    from lsyspipe import gallery
    from lsyspipe.gallery import digests

    specs = tmp_path / "specs"
    specs.mkdir()
    shutil.copy(SPECS / "binary-tree.yaml", specs)
    out = tmp_path / "gallery"
    gallery.build([specs], out, jobs=1)
    made = json.loads((out / "binary-tree" / "metrics.json").read_text())["plotting"]
    assert made["vpype"] == metadata.version("vpype")  # what made them, recorded
    monkeypatch.setattr(digests, "plotter_version", lambda: None)  # vpype not installed
    kept = gallery.build([specs], out, jobs=1)
    assert kept.unchanged == ("binary-tree",)  # its figures kept, not made again without
    assert json.loads((out / "binary-tree" / "metrics.json").read_text())["plotting"] == made
    monkeypatch.setattr(digests, "plotter_version", lambda: "0.0-another")
    assert gallery.build([specs], out, jobs=1).unchanged == ()  # made again by that vpype
