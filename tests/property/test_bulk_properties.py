"""The pen's words in bulk (lsyspipe/drawing/bulk.py) against the pen's loop over the same
modules: the same drawing, bit for bit, wherever the bulk pen takes a word."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from lsyspipe.drawing import bulk, pen
from lsyspipe.spec import loads
from lsyspipe.spec.actions import actions_for
from lsyspipe.spec.modules import ModuleWord

#: Draw, move, turn each way and about, a width, a colour, a polygon's marks, and a
#: symbol that does nothing.
SYMBOLS = "FfG+-|!'{.}X"

arguments = st.floats(-50, 50, allow_nan=False).map(lambda v: (v,)) | st.just(())


@st.composite
def unbranched_words(draw: st.DrawFn) -> ModuleWord:
    """Modules of :data:`SYMBOLS`, each with one argument or none."""
    symbols = draw(st.text(st.sampled_from(SYMBOLS), max_size=60))
    return ModuleWord(symbols, tuple(draw(arguments) for _ in symbols))


def _for_the_loop(word: ModuleWord) -> bool:
    """What the bulk pen leaves to the loop in such a word: a bare ``!`` (a width scaled),
    a ``'`` with an argument (a colour set), a ``{`` while one is open."""
    open_polygon = False
    for symbol, values in zip(word.symbols, word.args, strict=True):
        if (symbol == "!" and not values) or (symbol == "'" and values):
            return True
        if symbol == "{" and open_polygon:
            return True
        open_polygon = symbol == "{" or (open_polygon and symbol != "}")
    return False


def _same(a, b) -> None:
    for name in ("vertices", "draws", "leaves"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    for name in ("widths", "colors"):
        x, y = getattr(a, name), getattr(b, name)
        assert (x is None) == (y is None) and (x is None or np.array_equal(x, y)), name
    assert len(a.polygons) == len(b.polygons)
    for p, q in zip(a.polygons, b.polygons, strict=True):
        assert p.color == q.color and np.array_equal(p.points, q.points)
    assert (a.start, a.end, a.start_heading, a.end_heading) == (
        b.start,
        b.end,
        b.start_heading,
        b.end_heading,
    )


@given(
    unbranched_words(),
    st.sampled_from([90, 60, 25.7, 86, 1e-3]),
    st.floats(0.1, 10),
    st.floats(-360, 360),
)
def test_an_unbranched_word_in_bulk_is_the_pens_loop_bit_for_bit(word, angle, step, heading):
    spec = loads(f"name: b\naxiom: F\nrules: {{}}\nangle: {angle}\n")
    actions = actions_for(spec)
    drawn = bulk.run(spec, actions, word, step, heading, (0.5, -2.0))
    assert (drawn is None) == _for_the_loop(word)
    if drawn is not None:
        _same(drawn, pen.loop(spec, actions, word, step, heading, (0.5, -2.0)))


@given(unbranched_words())
def test_a_word_of_symbols_in_bulk_is_the_pens_loop_bit_for_bit(word):
    """A word without parameters (bytes), of ABOP's drawing symbols."""
    spec = loads("name: b\naxiom: F\nrules: {}\nangle: 30\n")
    actions, symbols = actions_for(spec), word.symbols.encode("ascii")
    drawn = bulk.run(spec, actions, symbols, 1.0, 90.0)
    assert (drawn is None) == _for_the_loop(ModuleWord(word.symbols, ((),) * len(word)))
    if drawn is not None:
        _same(drawn, pen.loop(spec, actions, symbols, 1.0, 90.0))
