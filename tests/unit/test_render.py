import io
import xml.etree.ElementTree as ET
from dataclasses import replace

import numpy as np
from PIL import Image

from lsyspipe.drawing.geometry import Geometry, Polygon
from lsyspipe.gallery.regress import RMS_TOLERANCE, compare_images
from lsyspipe.pictures import render, strip
from lsyspipe.pictures.render import SUBPIXELS, png_bytes, png_drawing, svg_document, write_svg
from lsyspipe.spec.model import Style

SVG = "{http://www.w3.org/2000/svg}"


def l_shape() -> Geometry:
    # Up the y axis, then right along the top: an "Γ" in y-up coordinates.
    segments = np.array([[[0, 0], [0, 2]], [[0, 2], [1, 2]]], dtype=float)
    return Geometry.from_segments(segments, np.array([[1.0, 2.0]]))


def test_svg_flips_y_so_the_picture_is_not_mirrored():
    root = ET.fromstring(svg_document(l_shape(), Style(size=200)))
    d = root.find(f"{SVG}path").get("d")
    numbers = [int(v) for v in d.replace("M", " ").replace("L", " ").split()]
    (x0, y0), (x1, y1), (x2, y2) = zip(numbers[::2], numbers[1::2], strict=True)
    assert x0 == x1 and y1 < y0  # going up in y-up is going up the image (smaller y)
    assert x2 > x1 and y2 == y1


def test_one_path_element_for_a_whole_run_and_fitted_size():
    root = ET.fromstring(svg_document(l_shape(), Style(size=200)))
    assert len(root.findall(f"{SVG}path")) == 2  # the lines, and the leaves
    assert root.get("height") == "200" and int(root.get("width")) < 200
    assert root.get("viewBox") == f"0 0 {int(root.get('width')) * SUBPIXELS} {200 * SUBPIXELS}"


def test_text_is_escaped():
    svg = svg_document(l_shape(), Style(), title="<script>alert(1)</script>")
    assert "<script>" not in svg and "&lt;script&gt;" in svg
    ET.fromstring(svg)


def test_png_has_the_svg_size_and_draws_in_the_stroke_colour():
    svg = svg_document(l_shape(), Style(size=120, stroke="#ff0000", stroke_width=3))
    image = Image.open(io.BytesIO(png_bytes(svg))).convert("RGB")
    assert image.height == 120
    pixels = np.asarray(image).reshape(-1, 3)
    assert (pixels == [255, 255, 255]).all(axis=1).mean() > 0.5
    assert ((pixels[:, 0] > 200) & (pixels[:, 1] < 80)).any()


def test_empty_drawing_says_so():
    svg = svg_document(Geometry.empty(), Style(), empty_note="algae: nothing to draw")
    assert "algae: nothing to draw" in svg
    ET.fromstring(svg)


def test_writes_are_atomic_and_leave_no_temporary_files(tmp_path):
    target = tmp_path / "deep" / "a.svg"
    write_svg(target, "<svg/>")
    write_svg(target, "<svg></svg>")
    assert target.read_text() == "<svg></svg>"
    assert [p.name for p in target.parent.iterdir()] == ["a.svg"]
    assert target.stat().st_mode & 0o777 == 0o644


def test_picture_size_does_not_jump_a_pixel_on_float_noise():
    # Half as high as wide: 0.5 of the fitted width is a whole number of pixels.
    sizes = set()
    for height in (0.5, 0.5 + 1e-15):
        segments = np.array([[[0, 0], [1, 0]], [[1, 0], [1, height]]], dtype=float)
        root = ET.fromstring(svg_document(Geometry.from_segments(segments), Style(size=200)))
        sizes.add((root.get("width"), root.get("height")))
    assert len(sizes) == 1


def test_polylines_are_one_moveto_each_and_line_tos_after_it():
    gap = Geometry.from_segments(np.array([[[0, 0], [1, 0]], [[1, 0], [1, 1]], [[3, 0], [4, 0]]]))
    d = ET.fromstring(svg_document(gap, Style(size=100))).find(f"{SVG}path").get("d")
    first, second = d.split("M")[1:]
    assert len(first.split()) == 6 and len(second.split()) == 4  # 3 points, then 2


def test_direct_png_has_the_pixels_cairosvg_makes_of_the_svg():
    tree = Geometry.from_segments(
        np.array([[[0, 0], [0, 1]], [[0, 1], [-0.5, 1.7]], [[0, 1], [0.6, 1.5]]]),
        np.array([[-0.5, 1.7], [0.6, 1.5]]),
    )
    style = Style(size=240, stroke="#336699", background="#fafafa", stroke_width=3)
    via_svg = png_bytes(svg_document(tree, style))
    direct = png_drawing(tree, style)
    assert compare_images(via_svg, direct) <= RMS_TOLERANCE
    pixels = np.asarray(Image.open(io.BytesIO(direct)).convert("RGB"))
    assert (pixels == (0x33, 0x66, 0x99)).all(axis=2).any()  # the stroke colour is there


def _styled_plant() -> Geometry:
    """A drawing with every mark a strip shows: lines of two widths and colours, a filled
    polygon, round leaves."""
    tree = Geometry.from_segments(
        np.array([[[0, 0], [0, 1]], [[0, 1], [-0.5, 1.7]], [[0, 1], [0.6, 1.5]]]),
        np.array([[-0.5, 1.7], [0.6, 1.5], [0.1, 0.33]]),
    )
    leaf = Polygon(np.array([[0.6, 1.5], [0.9, 1.6], [0.8, 1.9]]), color=1)
    return replace(
        tree, widths=np.array([3.0, 1.5, 1.5]), colors=np.array([0, 1, 2]), polygons=(leaf,)
    )


def test_a_strip_drawn_straight_is_byte_for_byte_the_png_cairosvg_makes_of_its_svg():
    empty = Geometry.from_segments(np.zeros((0, 2, 2)))
    drawings = [empty, l_shape(), _styled_plant(), _styled_plant()]
    labels = ["n = 0", "n = 1", "n = 12", "a longer caption, set smaller to fit"]
    style = Style(size=150, stroke="#336699", background="#fafafa", leaf_size=2.5)
    style = replace(style, palette=("#2d6a4f", "#e76f51", "#264653"))
    for bounds in (None, _styled_plant().bounds()):
        svg = render.svg_strip(drawings, style, labels, bounds)
        assert strip.png_strip(drawings, style, labels, bounds) == png_bytes(svg)


def test_drawings_are_the_same_however_many_points_go_at_a_time(monkeypatch):
    gap = Geometry.from_segments(
        np.array([[[0, 0], [1, 0]], [[1, 0], [1, 1]], [[1, 1], [2, 1]], [[3, 0], [4, 0]]])
    )
    style = Style(size=120)
    whole_svg, whole_png = svg_document(gap, style), png_drawing(gap, style)
    for block in (1, 2, 3):
        monkeypatch.setattr(render, "_BLOCK", block)
        assert svg_document(gap, style) == whole_svg
        assert png_drawing(gap, style) == whole_png
