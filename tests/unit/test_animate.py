"""Animations: each frame is the picture it stands for (compared as pixels, with the
gallery's tolerance), frames spread evenly over the drawing in the turtle's order, the same
bytes on every run, and every limit refused before any work."""

import io
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from PIL import Image

from lsyspipe import cli, pipeline
from lsyspipe.drawing import drawer
from lsyspipe.errors import LsysError
from lsyspipe.gallery.regress import RMS_TOLERANCE
from lsyspipe.limits import Limits
from lsyspipe.pictures import animate, render
from lsyspipe.pictures.animate import Request

from ..conftest import SPECS


def load(name):
    return pipeline.load(SPECS / f"{name}.yaml")


def frames_of(data):
    """Every frame of a GIF or APNG as RGB pixels, and each frame's milliseconds."""
    with Image.open(io.BytesIO(data)) as image:
        assert image.is_animated
        frames, durations = [], []
        for i in range(image.n_frames):
            image.seek(i)
            frames.append(np.asarray(image.convert("RGB"), dtype=np.float64))
            durations.append(image.info["duration"])
    return frames, durations


def rms(a, b):
    assert a.shape == b.shape
    return float(np.sqrt(np.mean((np.asarray(a, np.float64) - b) ** 2)))


@pytest.mark.parametrize("fmt", ["gif", "apng"])
def test_each_frame_of_the_iterations_is_that_iterations_picture(fmt):
    spec = load("koch-snowflake")
    made = animate.animate(drawer.plan(spec, 4), Request("iterations", fmt, size=200))
    frames, durations = frames_of(made.data)
    drawings = [g for _, g in drawer.drawings(drawer.plan(spec, 4))]
    style = spec.style.at(200)
    bounds = animate._union(drawings)  # the snowflake shrinks its step: one frame for all
    assert len(frames) == made.frames == 5
    for n, (frame, geometry) in enumerate(zip(frames, drawings, strict=True)):
        label = animate._label(n, geometry)
        assert label.startswith(f"n = {n} · {3 * 4**n:,} segments · L = ")
        colours = render.panel_pixels(geometry, style, label, bounds)  # 0xRRGGBB
        expected = np.stack([colours >> 16, (colours >> 8) & 255, colours & 255], axis=2)
        assert rms(frame, expected) <= RMS_TOLERANCE
    assert durations == [1000] * 4 + [1000 + 1000 * animate.HOLD_SECONDS]


def test_a_curve_that_grows_fills_each_frame_and_one_that_shrinks_stays_in_place():
    grown = animate.animate(
        drawer.plan(load("hogeweg-hesper-a"), 3), Request(size=120)
    )  # no scale: it grows
    shrunk = animate.animate(
        drawer.plan(load("koch-curve"), 3), Request(size=120)
    )  # scale 1/3: the same span
    for made, fills in ((grown, True), (shrunk, False)):
        frames, _ = frames_of(made.data)
        extents = []
        for frame in frames:
            ink = (frame[:120] < 230).any(axis=2)  # the drawing's square, not its caption
            rows, columns = np.flatnonzero(ink.any(axis=1)), np.flatnonzero(ink.any(axis=0))
            extents.append((rows.max() - rows.min(), columns.max() - columns.min()))
        if fills:  # each iteration fitted to its own bounds: its longer side spans the frame
            assert {max(e) for e in extents} <= set(range(108, 116))
        else:  # one frame for all: n = 0's segment spans what n = 3's curve spans
            assert max(e[1] for e in extents) - min(e[1] for e in extents) <= 2
            assert extents[0][0] < extents[-1][0]  # and the curve rises out of it


def test_the_drawing_is_cut_evenly_in_the_turtles_order_and_its_last_frame_is_the_picture():
    spec = load("heighway-dragon")
    whole = pipeline.draw(spec, 8)
    parts = animate._parts(whole, 30)
    sizes = [p.segment_count for p in parts]
    assert len(parts) == 30 and max(sizes) - min(sizes) <= 1
    np.testing.assert_array_equal(np.concatenate([p.draws for p in parts]), whole.draws)
    made = animate.animate(
        drawer.plan(spec, 8), Request("drawing", "gif", fps=5, seconds=6, size=300)
    )
    frames, durations = frames_of(made.data)
    assert len(frames) == 30 and sum(durations) == 6000 + 1000 * animate.HOLD_SECONDS
    picture = Image.open(io.BytesIO(render.png_drawing(whole, spec.style.at(300))))
    assert rms(frames[-1], np.asarray(picture.convert("RGB"))) <= RMS_TOLERANCE
    ink = [int((f < 200).any(axis=2).sum()) for f in frames]
    assert ink == sorted(ink) and ink[0] < ink[-1] / 10  # it grows, from a start


def test_a_leaf_appears_with_the_segment_that_reaches_it():
    whole = pipeline.draw(load("binary-tree"), 5)
    assert whole.leaves.shape[0] == 32
    parts = animate._parts(whole, 10)
    assert sum(p.leaves.shape[0] for p in parts) == 32
    drawn_ends = set()
    for part in parts:
        drawn_ends |= {tuple(p) for p in part.ends.tolist()}
        assert all(tuple(leaf) in drawn_ends for leaf in part.leaves.tolist())


def test_there_are_never_more_frames_than_segments():
    parts = animate._parts(pipeline.draw(load("koch-curve"), 1), 90)
    assert [p.segment_count for p in parts] == [1, 1, 1, 1]


@pytest.mark.parametrize(
    ("mode", "fmt"), [("iterations", "gif"), ("drawing", "apng"), ("drawing", "svg")]
)
def test_the_same_spec_gives_the_same_bytes(mode, fmt):
    spec = load("fractal-plant")
    first = animate.animate(drawer.plan(spec, 3), Request(mode, fmt, size=160))
    assert animate.animate(drawer.plan(spec, 3), Request(mode, fmt, size=160)).data == first.data


def test_a_six_second_drawing_of_the_dragon_at_12_is_under_2_mb():
    made = animate.animate(drawer.plan(load("heighway-dragon"), 12), Request("drawing", "gif"))
    frames, durations = frames_of(made.data)
    assert len(made.data) < 2_000_000
    assert len(frames) == 90 and sum(durations) == 6000 + 1000 * animate.HOLD_SECONDS
    with Image.open(io.BytesIO(made.data)) as image:  # each frame stores what changed
        whole = image.size[0] * image.size[1]
        for k in range(1, image.n_frames):
            image.seek(k)
            left, top, right, bottom = image.tile[0][1]
            assert (right - left) * (bottom - top) < whole / 4


def test_the_animated_svg_shows_each_part_from_its_time_and_repeats():
    made = animate.animate(
        drawer.plan(load("heighway-dragon"), 6), Request("drawing", "svg", fps=4, seconds=4)
    )
    root = ET.fromstring(made.data)
    ns = {"s": "http://www.w3.org/2000/svg"}
    timed = root.findall("s:g/s:animate", ns)
    assert len(timed) == 15  # 16 frames; the first is shown from the start
    starts = [float(a.get("keyTimes").split(";")[1]) for a in timed]
    assert starts == sorted(starts) and starts[-1] < 1
    assert {a.get("repeatCount") for a in timed} == {"indefinite"}
    assert {a.get("dur") for a in timed} == {f"{4 + animate.HOLD_SECONDS:g}s"}
    assert b"<script" not in made.data


def test_the_iterations_svg_shows_one_panel_at_a_time():
    made = animate.animate(drawer.plan(load("koch-curve"), 3), Request("iterations", "svg"))
    root = ET.fromstring(made.data)
    ns = {"s": "http://www.w3.org/2000/svg"}
    values = [a.get("values") for a in root.findall("s:g/s:animate", ns)]
    middle = "hidden;visible;hidden"
    assert values == ["visible;hidden", middle, middle, "hidden;visible"]


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"mode": "drawing", "fps": 50, "seconds": 100}, "5,000 frames, over the budget"),
        ({"mode": "drawing", "size": 8000}, "over the budget of 100,000,000"),
        ({"max_frames": 4}, "n = 4 is 5 iterations, over the budget of 4 frames; lower n"),
        ({"fps": 0.0}, "0 frames a second: an animation shows more than 0, at most 50; set fps"),
        ({"fps": 51}, "at most 50"),
        ({"seconds": 3}, "a length in seconds is how long the drawing mode takes to draw"),
        ({"mode": "drawing", "seconds": float("inf")}, "inf seconds: an animation takes more"),
        ({"mode": "growing"}, "unknown mode 'growing'"),
        ({"fmt": "webp"}, "unknown format 'webp'"),
    ],
)
def test_limits_are_refused_before_any_drawing(monkeypatch, options, message):
    def no_drawing(*args, **kwargs):
        raise AssertionError("drew before refusing")

    monkeypatch.setattr(drawer, "drawing", no_drawing)
    monkeypatch.setattr(drawer, "drawings", no_drawing)
    options = dict(options)
    limits = Limits(max_frames=options.pop("max_frames", Limits().max_frames))
    with pytest.raises(LsysError, match=message):
        animate.animate(drawer.plan(load("heighway-dragon"), 4, limits=limits), Request(**options))


def test_the_command_writes_the_file_and_prints_its_path(capsys, tmp_path):
    code = cli.main(["animate", str(SPECS / "koch-snowflake.yaml"), "-n", "2", "-o", str(tmp_path)])
    written = tmp_path / "koch-snowflake" / "koch-snowflake-n2-iterations.gif"
    assert code == 0 and capsys.readouterr().out.strip() == str(written)
    assert frames_of(written.read_bytes())[0][0].shape == (440, 400, 3)


def test_the_command_refuses_a_length_in_the_iterations_mode_with_its_usage(capsys, tmp_path):
    argv = ["animate", str(SPECS / "koch-snowflake.yaml"), "--seconds", "2", "-o", str(tmp_path)]
    with pytest.raises(SystemExit) as exit:
        cli.main(argv)
    err = capsys.readouterr().err
    assert exit.value.code == 2 and err.startswith("usage: lsyspipe animate ")
    assert err.splitlines()[-1].startswith("lsyspipe animate: error: --seconds is how long")
    assert not any(tmp_path.iterdir())
