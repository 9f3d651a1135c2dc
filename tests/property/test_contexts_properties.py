"""Context-sensitive rewriting in bulk is the loop's, module for module: the same contexts
found (branches skipped, ignored symbols passed, ties between productions taken in order),
the same stochastic choices; and where it declines, the loop does the iteration."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lsyspipe.rewriting import contexts
from lsyspipe.rewriting.rewrite import _rewrite_loop, expand
from lsyspipe.spec import loads
from lsyspipe.spec.modules import (
    ModuleWord,
    Neighbours,
    Pattern,
    match_left,
    match_right,
    partners,
)

from .test_context_parametric_properties import signal_words, yaml_spec

SUCCESSORS = st.sampled_from(["0", "1", "1F1", "1[+F1F1]", "1[-F1F1]", "0F", "", "[1]0"])


@st.composite
def context_rules(draw):
    """Productions of 0 and 1 with contexts of up to two symbols each side (of 0, 1 and F;
    one length each side for all, so that no two apply at one place), some stochastic, and
    turns that swap."""
    left, right = draw(st.integers(0, 2)), draw(st.integers(0, 2))
    context = st.tuples(st.text("01F", min_size=left, max_size=left), st.sampled_from("01"))
    keys = draw(
        st.lists(
            st.tuples(context, st.text("01F", min_size=right, max_size=right)),
            min_size=1,
            max_size=8,
            unique=True,
        )
    )
    rules = {}
    for (before, symbol), after in keys:
        key = f"{before or '*'}<{symbol}>{after or '*'}"
        if draw(st.booleans()):
            rules[key] = draw(SUCCESSORS)
        else:
            choices = draw(st.lists(SUCCESSORS, min_size=2, max_size=3))
            size = len(choices)
            weights = draw(st.lists(st.integers(1, 5), min_size=size, max_size=size))
            pairs = zip(choices, weights, strict=True)
            rules[key] = [{"successor": s, "weight": w} for s, w in pairs]
    return {**rules, "+": "-", "-": "+"}


def _spec(axiom, rules, ignore):
    extra = f"ignore: {json.dumps(ignore)}\nseed: 3\n" if ignore else "seed: 3\n"
    return loads(yaml_spec(axiom, rules, extra))


@given(
    signal_words(max_size=12, depth=3),
    st.sets(st.sampled_from("01F+-")).map("".join),
)
@settings(max_examples=200)
def test_the_neighbour_tables_are_the_loops(symbols, ignore):
    """Where a left and a right context are looked for from each position."""
    codes = np.frombuffer(symbols.encode("ascii"), dtype=np.uint8)
    ignored = np.isin(codes, np.frombuffer(ignore.encode("ascii"), dtype=np.uint8))
    partner = contexts._partners(codes)
    near = Neighbours.of(symbols, ignore)
    assert partner.tolist() == partners(symbols)
    assert contexts._before(codes, partner, ignored).tolist() == near.before
    assert contexts._after(codes, partner, ignored).tolist() == near.after


@given(signal_words(max_size=12, depth=3), st.sets(st.sampled_from("+-F")).map("".join), st.data())
@settings(max_examples=400)  # a few milliseconds each
def test_contexts_are_found_where_the_loop_finds_them(symbols, ignore, data):
    # Contexts of any symbols, or (more often found) runs of the word's own letters.
    letters = "".join(c for c in symbols if c in "01F")
    runs = st.integers(0, len(letters)).flatmap(
        lambda a: st.integers(a, min(a + 3, len(letters))).map(lambda b: letters[a:b])
    )
    left, right = (data.draw(st.text("01F", max_size=3) | runs) for _ in "lr")
    codes = np.frombuffer(symbols.encode("ascii"), dtype=np.uint8)
    ignored = np.isin(codes, np.frombuffer(ignore.encode("ascii"), dtype=np.uint8))
    partner = contexts._partners(codes)
    before, after = (
        contexts._before(codes, partner, ignored),
        contexts._after(codes, partner, ignored),
    )
    lefts, rights = tuple(map(Pattern, left)), tuple(map(Pattern, right))
    near = Neighbours.of(symbols, ignore)
    expected = [
        match_left(near, i, lefts) is not None and match_right(near, i, rights) is not None
        for i in range(len(symbols))
    ]
    at = np.arange(len(symbols))
    assert contexts._matched(codes, before, after, at, lefts, rights).tolist() == expected


@given(signal_words(max_size=10), context_rules(), st.sampled_from(["", "+-", "+-F", "F"]))
def test_each_iteration_in_bulk_is_the_loops(axiom, rules, ignore):
    spec = _spec(axiom, rules, ignore)
    word = spec.axiom_word
    for k in range(1, 6):
        made = contexts.rewritten(spec, word, k)
        word = _rewrite_loop(spec, word, k)
        assert made == word
        if len(word) > 3000:
            break


@pytest.mark.parametrize("symbols", ["0]1[0", "0[1"])
def test_the_bulk_declines_brackets_that_do_not_pair(symbols):
    """A spec's words pair their brackets (an axiom or successor that does not is refused);
    a word made otherwise is the loop's to rewrite."""
    spec = loads(yaml_spec("0", {"0<1>0": "1"}))
    assert contexts.rewritten(spec, ModuleWord(symbols, ((),) * len(symbols)), 1) is None


@pytest.mark.parametrize(
    ("axiom", "rules"),
    [
        ("0[1]0", {"0<1>[0]": "1"}),  # a context naming a branch
        ("A(1)B", {"A<B": "C"}),  # parameters
    ],
)
def test_the_loop_does_what_the_bulk_declines(axiom, rules):
    spec = loads(yaml_spec(axiom, rules))
    assert contexts.rewritten(spec, spec.axiom_word, 1) is None
    word = spec.axiom_word
    for k in (1, 2):
        word = _rewrite_loop(spec, word, k)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(contexts, "FROM", 0)  # offered to the bulk at every size
        made = expand(spec, 2)
    assert made == (word if spec.parametric else word.symbols.encode("ascii"))
