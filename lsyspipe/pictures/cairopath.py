"""numpy arrays as cairo's path data, so that cairo is handed thousands of polylines or
polygons without a call a point.

cairo's path data is an array of 16-byte items: a header (the item's kind, and how many
items it spans) and, for a move or a line, the point's item after it; a close is a header
alone. numpy lays out the items of a whole drawing at once, and cairo is handed a
``cairo_path_t`` over a slice of them (:func:`path_of`) for each stroke or polygon.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["path_of", "polygon_items", "polyline_items"]


def polyline_items(cairo: Any, units: np.ndarray, first: np.ndarray) -> np.ndarray:
    """The path data of polylines: a move or a line to each point (``units``, ``(P, 2)``;
    ``first``: whether each begins a polyline), two items a point."""
    data = np.zeros((2 * len(units), 2))
    data[1::2] = units
    headers = data[0::2].view(np.int32)  # the first two ints of each header item
    headers[:, 0] = np.where(first, cairo.constants.PATH_MOVE_TO, cairo.constants.PATH_LINE_TO)
    headers[:, 1] = 2  # a header and its point
    return data


def polygon_items(
    cairo: Any, units: np.ndarray, sizes: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The path data of polygons (``units``: their points one after the other; ``sizes``:
    how many each has): a move, lines, a close, each; with each polygon's first item and
    its count of items."""
    constants = cairo.constants
    items = 2 * sizes + 1  # a header and a point for each point, and a close
    starts = np.cumsum(items) - items
    points = np.repeat(starts - 2 * (np.cumsum(sizes) - sizes), sizes) + 1
    points += 2 * np.arange(len(points))  # each point's item, after its header
    data = np.zeros((int(items.sum()), 2))
    data[points] = units
    headers = data.view(np.int32)  # the first two ints of each item: its kind and length
    headers[points - 1, 0], headers[points - 1, 1] = constants.PATH_LINE_TO, 2
    headers[starts, 0] = constants.PATH_MOVE_TO
    headers[starts + items - 1, 0], headers[starts + items - 1, 1] = constants.PATH_CLOSE_PATH, 1
    return data, starts, items


def path_of(cairo: Any, data: np.ndarray) -> tuple[Any, Any]:
    """A ``cairo_path_t`` over all of ``data`` (which must outlive it), and a pointer to
    its first item: a slice is ``path.data, path.num_data = first + start, length``."""
    path = cairo.ffi.new("cairo_path_t *")
    path.status = cairo.constants.STATUS_SUCCESS
    first = cairo.ffi.cast("cairo_path_data_t *", cairo.ffi.from_buffer(data))
    path.data, path.num_data = first, data.shape[0]
    return path, first
