"""The gallery's charts: panels drawn with cairo, their ticks where a reader looks for them."""

import io

import numpy as np
from PIL import Image

from lsyspipe.pictures import chart


def _pixels(data):
    with Image.open(io.BytesIO(data)) as picture:
        return np.asarray(picture.convert("RGB"))


def test_log_ticks_are_one_two_five_over_decades_and_every_multiple_within_one():
    assert chart.log_ticks(1, 1000) == [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000]
    assert chart.log_ticks(2.5, 9) == [3, 4, 5, 6, 7, 8, 9]


def test_panels_side_by_side_draw_their_series_in_their_colours():
    red = chart.Series([1, 10, 100], [1, 3, 9], "points-line", "#ff0000", "red")
    blue = chart.Series([0.1, 0.01], [2, 4], "dashed", "#0000ff", "blue")
    pixels = _pixels(chart.png(chart.Panel("a", series=[red]), chart.Panel("b", series=[blue])))
    assert pixels.shape == (380, 960, 3)
    reddish = (pixels[:, :, 0] > 200) & (pixels[:, :, 1] < 80) & (pixels[:, :, 2] < 80)
    bluish = (pixels[:, :, 2] > 200) & (pixels[:, :, 0] < 80) & (pixels[:, :, 1] < 80)
    assert reddish[:, :480].sum() > 50 and reddish[:, 480:].sum() == 0
    assert bluish[:, 480:].sum() > 50 and bluish[:, :480].sum() == 0


def test_a_panel_without_data_says_why_and_the_bytes_are_the_same_each_time():
    empty = chart.Panel("divider", note="does not apply: not one connected path")
    first = chart.png(empty, width=320)
    assert first == chart.png(empty, width=320)
    silent = _pixels(chart.png(chart.Panel("divider"), width=320))
    assert (_pixels(first) != silent).any()  # the note is written
