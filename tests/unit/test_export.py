"""A spec exported as a Python turtle program draws what lsyspipe draws: the program is run
with a stand-in ``turtle`` module on its path that records every move."""

import atexit
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest

from lsyspipe import cli, pipeline
from lsyspipe.errors import LsysError
from lsyspipe.rewriting import growth
from lsyspipe.spec import load_spec

from ..conftest import SPECS

STAND_IN = '''"""A stand-in for the standard library's turtle: it records, it draws nothing."""
import json
import math
import os

segments, dots = [], []


class Screen:
    def setworldcoordinates(self, *corners):
        pass

    def screensize(self):
        return (400, 300)

    def bgcolor(self, colour):
        pass


def tracer(*args):
    pass


def update():
    pass


def done():
    with open(os.environ["RECORD"], "w") as out:
        json.dump({"segments": segments, "dots": dots}, out)


class Turtle:
    def __init__(self):
        self.x, self.y, self.h, self.down = 0.0, 0.0, 0.0, True

    def hideturtle(self):
        pass

    def pencolor(self, colour):
        pass

    def pensize(self, width):
        pass

    def setheading(self, h):
        self.h = h

    def heading(self):
        return self.h

    def position(self):
        return (self.x, self.y)

    def penup(self):
        self.down = False

    def pendown(self):
        self.down = True

    def goto(self, place):
        self.x, self.y = place

    def left(self, degrees):
        self.h += degrees

    def dot(self, size, colour):
        dots.append([self.x, self.y])

    def forward(self, distance):
        r = math.radians(self.h)
        x, y = self.x + distance * math.cos(r), self.y + distance * math.sin(r)
        if self.down:
            segments.append([[self.x, self.y], [x, y]])
        self.x, self.y = x, y
'''


def _exportable():
    """The bundled specs the export can say, each at a depth its Python loops draw quickly."""
    found = []
    for path in sorted(SPECS.glob("*.yaml")):
        spec = load_spec(path)
        if spec.parametric or spec.productions:
            continue
        n = spec.iterations
        while n > 0 and growth.max_word_length(spec, n)[0] > 60_000:
            n -= 1
        found.append((path.stem, n))
    return found


def _sorted(points, size):
    """The rows in an order that float noise does not change: by their coordinates on a
    grid of a ten-millionth of the drawing's size."""
    if not len(points):
        return np.zeros((0, 2))
    rows = np.asarray(points, dtype=float).reshape(len(points), -1)
    keys = np.round(rows / size * 1e7)
    return rows[np.lexsort(keys.T[::-1])]


@pytest.mark.parametrize(("name", "n"), _exportable(), ids=lambda v: str(v))
def test_the_exported_program_draws_the_segments_and_leaves_lsyspipe_draws(name, n, tmp_path):
    spec = load_spec(SPECS / f"{name}.yaml")
    program = tmp_path / "program.py"
    program.write_text(pipeline.export(spec, n))
    (tmp_path / "turtle.py").write_text(STAND_IN)
    record = tmp_path / "record.json"
    environment = {**os.environ, "PYTHONPATH": str(tmp_path), "RECORD": str(record)}
    subprocess.run([sys.executable, str(program)], env=environment, check=True, timeout=120)
    drawn = json.loads(record.read_text())
    ours = pipeline.draw(spec, n)
    size = max(ours.bounds().size, 1.0) if ours.bounds() else 1.0
    assert len(drawn["segments"]) == ours.segment_count
    np.testing.assert_allclose(
        _sorted(drawn["segments"], size), _sorted(ours.segments, size), atol=1e-9 * size, rtol=0
    )
    np.testing.assert_allclose(
        _sorted(drawn["dots"], size), _sorted(ours.leaves, size), atol=1e-9 * size, rtol=0
    )


@pytest.mark.parametrize(
    ("name", "reason"),
    [("row-of-trees", "parameters"), ("hogeweg-hesper-a", "context")],
)
def test_what_the_export_cannot_say_is_refused_with_the_reason(name, reason):
    with pytest.raises(LsysError, match=reason):
        pipeline.export(load_spec(SPECS / f"{name}.yaml"))


def test_a_depth_the_turtle_would_take_minutes_over_is_refused_before_any_work():
    with pytest.raises(LsysError, match=r"n=20 is too deep for Python's turtle: .*; lower n"):
        pipeline.export(load_spec(SPECS / "koch-curve.yaml"), 20)


def test_the_cli_writes_the_program_to_a_file_or_to_stdout(capsys, tmp_path):
    out = tmp_path / "koch.py"
    assert cli.main(["export", str(SPECS / "koch-curve.yaml"), "-n", "2", "-o", str(out)]) == 0
    assert capsys.readouterr().out == f"{out}\n"
    assert cli.main(["export", str(SPECS / "koch-curve.yaml"), "-n", "2"]) == 0
    assert capsys.readouterr().out == out.read_text()
    assert "import turtle" in out.read_text() and "lsyspipe import" not in out.read_text()


REAL_TURTLE = """
import json, runpy, sys, turtle
turtle.done = lambda: None  # the program waits for its window to be closed; here it goes on
runpy.run_path(sys.argv[1], run_name="__main__")
canvas = turtle.getcanvas()
lines = [i for i in canvas.find_all() if canvas.type(i) == "line"]
points = [canvas.coords(i) for i in lines]
xs = [x for p in points for x in p[0::2]]
ys = [y for p in points for y in p[1::2]]
print(json.dumps({
    "points": sum(len(p) // 2 for p in points),  # the points the lines pass through
    "extent": [max(xs) - min(xs), max(ys) - min(ys)],  # in the canvas's pixels
    "fills": sorted({canvas.itemcget(i, "fill") for i in lines} - {""}),
    "widths": sorted({canvas.itemcget(i, "width") for i in lines if canvas.itemcget(i, "fill")}),
    "background": canvas.cget("bg"),
}))
"""


def _display() -> dict[str, str] | None:
    """An environment with an X display for Tk: the one there is, else a virtual one
    (Xvfb) started for the test session; None where there is neither."""
    if os.environ.get("DISPLAY"):
        return dict(os.environ)
    if shutil.which("Xvfb") is None:
        return None
    number = 90 + os.getpid() % 1000  # one display per test process
    server = subprocess.Popen(
        ["Xvfb", f":{number}", "-screen", "0", "800x600x24", "-nolisten", "tcp"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    atexit.register(server.kill)
    for _ in range(100):  # up within a second or two
        if os.path.exists(f"/tmp/.X11-unix/X{number}"):
            return {**os.environ, "DISPLAY": f":{number}"}
        time.sleep(0.05)
    server.kill()
    return None


@pytest.mark.slow
@pytest.mark.parametrize(
    ("name", "n", "window"),
    [
        ("koch-snowflake", 3, "800x600"),
        ("stochastic-plant", 4, "800x600"),
        ("koch-curve", 3, "300x900"),
    ],
)
def test_the_exported_program_keeps_the_drawings_shape_and_colours_under_the_real_turtle(
    tmp_path, name, n, window
):
    if importlib.util.find_spec("tkinter") is None:
        pytest.skip("this Python has no tkinter, so no real turtle to run the program with")
    environment = _display()
    if environment is None:
        pytest.skip("no X display and no Xvfb to make one (apt-get install xvfb)")
    program = tmp_path / f"{name}.py"
    path = str(SPECS / f"{name}.yaml")
    assert cli.main(["export", path, "-n", str(n), "-o", str(program)]) == 0
    width, height = map(int, window.split("x"))
    text = program.read_text()  # the window of another shape than the drawing's
    program.write_text(
        text.replace("    fit(screen)", f"    screen.setup({width}, {height})\n    fit(screen)")
    )
    runner = tmp_path / "runner.py"
    runner.write_text(REAL_TURTLE)
    done = subprocess.run(
        [sys.executable, str(runner), str(program)],
        env=environment,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    drawn = json.loads(done.stdout.splitlines()[-1])
    spec = load_spec(path)
    bounds = pipeline.draw(spec, n).bounds()
    assert drawn["points"] >= pipeline.draw(spec, n).segment_count + 1
    shape = (bounds.xmax - bounds.xmin) / (bounds.ymax - bounds.ymin)
    assert drawn["extent"][0] / drawn["extent"][1] == pytest.approx(shape, rel=0.02)
    assert max(drawn["extent"][0] / (width - 20), drawn["extent"][1] / (height - 20)) > 0.85
    assert drawn["fills"] == [spec.style.stroke] and drawn["background"] == spec.style.background
    assert [float(w) for w in drawn["widths"]] == [spec.style.stroke_width]
