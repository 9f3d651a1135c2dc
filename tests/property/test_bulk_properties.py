"""The pen's words in bulk (lsyspipe/drawing/bulk.py) against the pen's loop over the same
modules: the same drawing, bit for bit, wherever the bulk pen takes a word, branched or
not; and it leaves exactly the words it says to the loop."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from lsyspipe.drawing import bulk, pen
from lsyspipe.errors import InterpretError
from lsyspipe.spec import loads
from lsyspipe.spec.actions import actions_for
from lsyspipe.spec.modules import ModuleWord

#: Draw, move, turn each way and about, a width, a colour, a polygon's marks, and a
#: symbol that does nothing.
SYMBOLS = "FfG+-|!'{.}X"

arguments = st.floats(-50, 50, allow_nan=False).map(lambda v: (v,)) | st.just(())


@st.composite
def symbol_runs(draw: st.DrawFn, depth: int = 3) -> str:
    """Symbols of :data:`SYMBOLS`, with branches (balanced) up to ``depth`` deep."""
    parts = draw(st.lists(st.text(st.sampled_from(SYMBOLS), max_size=12), max_size=5))
    if depth:
        for _ in range(draw(st.integers(0, 3))):
            parts.insert(draw(st.integers(0, len(parts))), f"[{draw(symbol_runs(depth - 1))}]")
    return "".join(parts)


@st.composite
def unbranched_words(draw: st.DrawFn) -> ModuleWord:
    """Modules of :data:`SYMBOLS`, each with one argument or none."""
    symbols = draw(st.text(st.sampled_from(SYMBOLS), max_size=60))
    return ModuleWord(symbols, tuple(draw(arguments) for _ in symbols))


@st.composite
def branched_words(draw: st.DrawFn) -> ModuleWord:
    """Modules of :data:`SYMBOLS` and balanced brackets, each with one argument or none."""
    symbols = draw(symbol_runs())
    return ModuleWord(symbols, tuple(() if s in "[]" else draw(arguments) for s in symbols))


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


@given(branched_words())
def test_a_word_with_its_first_arguments_as_an_array_is_drawn_from_them(word):
    """A word rewritten in bulk carries each module's first argument as an array: drawn
    from it, the drawing is the loop's from the arguments."""
    spec = loads("name: b\naxiom: F\nrules: {}\nangle: 86\n")
    actions = actions_for(spec)
    firsts = np.asarray([v[0] if v else np.nan for v in word.args], dtype=np.float64)
    drawn = bulk.run(spec, actions, ModuleWord(word.symbols, word.args, firsts), 1.5, 90.0)
    if drawn is not None:
        _same(drawn, pen.loop(spec, actions, word, 1.5, 90.0))


@given(unbranched_words())
def test_a_word_of_symbols_in_bulk_is_the_pens_loop_bit_for_bit(word):
    """A word without parameters (bytes), of ABOP's drawing symbols."""
    spec = loads("name: b\naxiom: F\nrules: {}\nangle: 30\n")
    actions, symbols = actions_for(spec), word.symbols.encode("ascii")
    drawn = bulk.run(spec, actions, symbols, 1.0, 90.0)
    assert (drawn is None) == _for_the_loop(ModuleWord(word.symbols, ((),) * len(word)))
    if drawn is not None:
        _same(drawn, pen.loop(spec, actions, symbols, 1.0, 90.0))


@given(branched_words(), st.sampled_from([90, 25.7, 86]), st.floats(-360, 360))
def test_a_branched_word_in_bulk_is_the_pens_loop_bit_for_bit(word, angle, heading):
    """Each branch summed along from the state at its [, as the loop restores it."""
    spec = loads(f"name: b\naxiom: F\nrules: {{}}\nangle: {angle}\n")
    actions = actions_for(spec)
    drawn = bulk.run(spec, actions, word, 0.75, heading, (3.0, 1.0))
    assert (drawn is None) == _for_the_loop(word)
    if drawn is not None:
        _same(drawn, pen.loop(spec, actions, word, 0.75, heading, (3.0, 1.0)))


@pytest.mark.parametrize("symbols", ["F]F", "F[F", "F[F]]", "[[F]"])
def test_a_bracket_that_does_not_close_is_left_to_the_loop_which_says_where(symbols):
    spec = loads("name: b\naxiom: F\nrules: {}\n")
    word = ModuleWord(symbols, ((),) * len(symbols))
    assert bulk.run(spec, actions_for(spec), word, 1.0, 0.0) is None
    with pytest.raises(InterpretError, match=r"position|never closed"):
        pen.run(spec, actions_for(spec), word, 1.0, 0.0)
