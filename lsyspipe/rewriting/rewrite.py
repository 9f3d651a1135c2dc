"""Expansion: rewrite every symbol of a word in parallel, n times.

Words are ``bytes`` (symbols are one ASCII character each), so that they cost a byte a symbol
and numpy can work on them without copying.

Deterministic rules are expanded by memoised joining: the expansion of a symbol after k
iterations is the concatenation of its successor's symbols after k - 1, so each level is a
few ``bytes.join`` calls over the previous level's pieces and no string is ever built a
character at a time. Stochastic rules are expanded a level at a time over the whole word: the
successor chosen for the symbol at position i of iteration k depends only on (seed, k, i)
through a fixed integer hash (SplitMix64, in numpy for every position at once), so the same
spec gives the same word on every machine and Python version; marker bytes then put the
chosen successors in place with ``bytes.translate`` and ``bytes.replace``.

Context-sensitive and parametric rules (:mod:`lsyspipe.spec.modules`) are applied module by
module, left to right: a context rule is tried before a context-free one, then file order;
the first whose context, arity and condition hold is applied; stochastic choices use the
same (seed, k, i) numbers. Their words are ``bytes`` again when the spec has no parameters,
a :class:`~lsyspipe.spec.modules.ModuleWord` when it has.

Before any work the growth matrix predicts the size (for stochastic rules, an upper bound)
and :class:`~lsyspipe.errors.ExpansionLimitError` refuses a word over the budget. Rules
with contexts or conditions need not apply, so their bound is checked one iteration ahead,
from the word in hand: a condition that stops growth is never refused for what it stops.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

import numpy as np

from ..errors import ExpressionError
from ..limits import DEFAULT, Limits
from ..spec.model import Rule, Spec
from ..spec.modules import (
    ModuleWord,
    Neighbours,
    Production,
    match_left,
    match_right,
    productions_by_symbol,
)
from . import budget, columns, contexts
from . import draws as seeded
from .budget import check_budget, over_symbols
from .growth import effective_depth, reachable_from
from .pool import Pool

__all__ = [
    "DEFAULT_CHUNK",
    "expand",
    "expand_checked",
    "expand_chunks",
    "expand_word",
    "iterate",
    "iterate_checked",
]

#: What :func:`expand` gives: bytes, or modules with parameters for a parametric spec.
Word = bytes | ModuleWord

#: Symbols per piece of :func:`expand_chunks`.
DEFAULT_CHUNK = 1 << 22


def expand(spec: Spec, n: int, *, limits: Limits = DEFAULT) -> Word:
    """The word of ``spec`` after ``n`` iterations, refused before any work past the
    limits."""
    check_budget(spec, n, limits=limits)
    return expand_checked(spec, n, limits)


def expand_checked(spec: Spec, n: int, limits: Limits, *, drawing: bool = False) -> Word:
    """:func:`expand` where the budget was checked already (a drawing's plan, see
    :mod:`lsyspipe.drawing.drawer`): words with context or parameters, and stochastic ones
    (sized up front by their shortest words), are still held to ``limits`` as they are made
    (and, to be ``drawing``, to the memory), which no prediction bounds."""
    if n < 0:
        raise ValueError("n must be at least 0")
    if spec.general:
        return _general(spec, _expand_modules(spec, n, limits))
    axiom = spec.axiom.encode("ascii")
    if spec.stochastic:  # stopped the moment it passes the most it may have
        most = budget.most_symbols(limits, drawing)
        try:
            return _expand_stochastic(axiom, spec.rules, n, spec.seed, most)
        except _Over as over:
            budget.check_made(spec, over.iteration, over.size, limits=limits, drawing=drawing)
            raise AssertionError("check_made refuses what is over") from over
    n = effective_depth(spec, n)
    return expand_word(axiom, {s: r.successors[0] for s, r in spec.rules.items()}, n)


def iterate(spec: Spec, n: int, *, limits: Limits = DEFAULT) -> Iterator[Word]:
    """The words of iterations ``0..n`` in order (stochastic words as :func:`expand` gives),
    refused before any work past the limits."""
    check_budget(spec, n, limits=limits)
    return iterate_checked(spec, n, limits)


def iterate_checked(spec: Spec, n: int, limits: Limits) -> Iterator[Word]:
    """:func:`iterate` where the budget was checked already (a drawing's plan); words with
    context or parameters are still held to ``limits`` as they are made."""
    if spec.general:  # each word from the one before
        assert spec.axiom_word is not None
        word = spec.axiom_word
        yield _general(spec, word)
        for k in range(1, n + 1):
            word = _rewrite_modules(spec, word, k, limits)
            yield _general(spec, word)
        return
    for k in range(n + 1):
        yield expand_checked(spec, k, limits)


def expand_word(word: bytes, rules: dict[str, str], n: int) -> bytes:
    """``word`` after ``n`` parallel rewritings by the deterministic ``rules`` (no budget check).

    >>> expand_word(b"A", {"A": "AB", "B": "A"}, 5)
    b'ABAABABAABAAB'
    """
    if n == 0 or not rules:
        return bytes(word)
    table = {ord(s): successor.encode("ascii") for s, successor in rules.items()}
    symbols = reachable_from(set(word), table)
    # level[s]: the expansion of symbol s after k iterations, starting at k = 0. The word is
    # joined from level n - 1 and the successors, which saves building level n for symbols
    # the axiom does not hold.
    level = {s: bytes((s,)) for s in symbols}
    for _ in range(n - 1):
        level = {
            s: b"".join([level[c] for c in table[s]]) if s in table else level[s] for s in symbols
        }
    return b"".join([level[c] for s in word for c in table.get(s, (s,))])


def expand_chunks(
    spec: Spec,
    n: int,
    chunk: int = DEFAULT_CHUNK,
    *,
    join: bool = True,
) -> Iterator[bytes]:
    """The word of a deterministic ``spec`` after ``n`` iterations, its budget checked
    already (a drawing's plan, see :mod:`lsyspipe.drawing.drawer`), in consecutive pieces of
    about ``chunk`` symbols (at most twice that), never holding the whole word; without
    ``join``, the subtrees' words as they are found (at most ``chunk`` each, many of them
    the same object), for a writer that copies nothing.

    The word is the derivation tree's leaves in order: a symbol after k iterations is its
    successor's symbols after k - 1. The walk goes down that tree until a subtree's word is
    at most ``chunk`` long, which it joins (and remembers: the same few subtrees recur).
    """
    if spec.stochastic or spec.general:
        raise ValueError("only deterministic context-free words are expanded in pieces")
    if n < 0:
        raise ValueError("n must be at least 0")
    n = effective_depth(spec, n)
    text_rules = {s: r.successors[0] for s, r in spec.rules.items()}
    rules = {ord(s): successor.encode("ascii") for s, successor in text_rules.items()}
    sizes = _subtree_sizes(rules, n)
    joined: dict[tuple[int, int], bytes] = {}  # few: each symbol's words just under `chunk`
    pending: list[bytes] = []
    held = 0
    # Depth-first, left to right: a stack of (symbols still to visit, their depth).
    stack: list[tuple[Iterator[int], int]] = [(iter(spec.axiom.encode("ascii")), n)]
    while stack:
        symbols, depth = stack[-1]
        symbol = next(symbols, None)
        if symbol is None:
            stack.pop()
            continue
        if symbol not in rules or depth == 0:
            piece = bytes((symbol,))
        elif not sizes[depth][symbol]:  # erased by then
            continue
        elif sizes[depth][symbol] > chunk:
            stack.append((iter(rules[symbol]), depth - 1))
            continue
        else:
            piece = joined.get((symbol, depth), b"")
            if not piece:
                piece = joined[(symbol, depth)] = expand_word(bytes((symbol,)), text_rules, depth)
        if not join:
            yield piece
            continue
        pending.append(piece)
        held += len(piece)
        if held >= chunk:
            yield b"".join(pending)
            pending, held = [], 0
    if pending:
        yield b"".join(pending)


def _subtree_sizes(rules: Mapping[int, bytes], n: int) -> list[dict[int, int]]:
    """``sizes[k][b]``: the length of the word of byte b (with a rule) after k iterations."""
    sizes = [dict.fromkeys(rules, 1)]
    for _ in range(n):
        below = sizes[-1]
        sizes.append({s: sum(below.get(c, 1) for c in successor) for s, successor in rules.items()})
    return sizes


def _general(spec: Spec, word: ModuleWord) -> Word:
    return word if spec.parametric else word.symbols.encode("ascii")


def _expand_modules(spec: Spec, n: int, limits: Limits) -> ModuleWord:
    assert spec.axiom_word is not None
    word = spec.axiom_word
    for k in range(1, n + 1):
        word = _rewrite_modules(spec, word, k, limits)
    return word


def _rewrite_modules(spec: Spec, word: ModuleWord, k: int, limits: Limits) -> ModuleWord:
    """Iteration ``k``: every module of ``word`` rewritten by the first production that
    applies to it (see the module's docstring), or kept; in bulk where the rules allow
    (:mod:`lsyspipe.rewriting.columns`), else a module at a time."""
    table = productions_by_symbol(spec.productions)
    longest = {c: max([1, *(len(s) for p in ps for s in p.successors)]) for c, ps in table.items()}
    bound = len(word) + sum(
        (longest[c] - 1) * word.symbols.count(c) for c in longest if longest[c] > 1
    )
    if bound > limits.max_symbols:
        raise over_symbols(
            f"{spec.name}: the word at n={k} could have up to {bound:,} symbols (its "
            f"{len(word):,} modules at n={k - 1}, each rewritten by its longest rule)",
            bound,
            limits,
        )
    made = None
    if any(p.has_context for p in spec.productions):
        made = contexts.rewritten(spec, word, k) if len(word) >= contexts.FROM else None
    elif len(word) >= columns.FROM:
        made = columns.rewritten(spec, word, k)
    return made if made is not None else _rewrite_loop(spec, word, k)


def _rewrite_loop(spec: Spec, word: ModuleWord, k: int) -> ModuleWord:
    """:func:`_rewrite_modules` a module at a time (whatever the rules), each error
    located."""
    table = productions_by_symbol(spec.productions)
    symbols, args = word.symbols, word.args
    context = any(p.has_context for p in spec.productions)
    near = Neighbours.of(symbols, spec.ignore) if context else None
    draws = (
        seeded.draws(spec.seed, k, np.arange(len(symbols), dtype=np.uint64)).tolist()
        if spec.stochastic
        else []
    )
    # The bounds of each stochastic production's choices, as the core computes them.
    bounds = {
        id(p): seeded.thresholds(p.weights).tolist() for p in spec.productions if p.stochastic
    }
    out_symbols: list[str] = []
    out_args: list[tuple[float, ...]] = []
    for i, symbol in enumerate(symbols):
        for production in table.get(symbol, ()):
            values = _bind(production, args, near, i)
            if values is None:
                continue
            choice = 0
            if production.stochastic:
                choice = sum(draws[i] >= bound for bound in bounds[id(production)])
            try:
                for template in production.successors[choice]:
                    out_symbols.append(template.symbol)
                    out_args.append(tuple([f(*values) for f in template.args]))
            except ExpressionError as error:
                module = ModuleWord(symbol, (args[i],)).text()
                raise ExpressionError(
                    f"{spec.name}: the rule {production.key!r}, applied to {module} (module "
                    f"{i + 1} of the word at n={k - 1}): {error}"
                ) from None
            break
        else:
            out_symbols.append(symbol)
            out_args.append(args[i])
    return ModuleWord("".join(out_symbols), tuple(out_args))


def _bind(
    production: Production,
    args: tuple[tuple[float, ...], ...],
    near: Neighbours | None,
    i: int,
) -> list[float] | None:
    """The values of the production's parameters where it applies at ``i``, else None
    (``near``: the word's context tables, where any production has a context)."""
    if len(args[i]) != len(production.strict.params):
        return None
    if not (production.left or production.right):  # most productions: the module's own
        own = args[i]
        if production.condition is not None and not production.condition(*own):
            return None
        return list(own)
    left: list[int] = []
    right: list[int] = []
    if production.left and near is not None:
        found = match_left(near, i, production.left)
        if found is None:
            return None
        left = found[::-1]
    if production.right and near is not None:
        found = match_right(near, i, production.right)
        if found is None:
            return None
        right = found
    patterns = [
        *production.left,
        production.strict,
        *(p for p in production.right if p.symbol not in "[]"),
    ]
    values: list[float] = []
    for at, pattern in zip([*left, i, *right], patterns, strict=True):
        if len(args[at]) != len(pattern.params):
            return None
        values += args[at]
    if production.condition is not None and not production.condition(*values):
        return None
    return values


def _expand_stochastic(
    word: bytes, rules: Mapping[str, Rule], n: int, seed: int, most: int | None = None
) -> bytes:
    """Each iteration at once, over the whole word: by markers (:func:`_by_markers`) where
    the rules have at most 128 choices in all, as every spec bundled has, else by the index
    of each output symbol in a pool of the successors (:func:`_by_index`). Both give the
    choice of each position by :mod:`~lsyspipe.rewriting.draws`. A word growing past
    ``most`` symbols is stopped the moment it does (:class:`_Over`)."""
    if sum(len(rule.successors) for rule in rules.values()) <= MARKERS:
        return _by_markers(word, rules, n, seed, most)
    return _by_index(word, rules, n, seed, most)


class _Over(Exception):
    """A stochastic word stopped as it grew past the most symbols it may have: the
    iteration, and the symbols it had reached."""

    def __init__(self, iteration: int, size: int) -> None:
        super().__init__(iteration, size)
        self.iteration, self.size = iteration, size


#: Marker bytes, 128 to 255: a word is ASCII, so none is a symbol.
MARKERS = 128


def _by_markers(
    word: bytes, rules: Mapping[str, Rule], n: int, seed: int, most: int | None = None
) -> bytes:
    """Each (symbol, choice) of the rules has a marker byte: ``bytes.translate`` marks every
    rewritten symbol with its first choice's marker, numpy sets each stochastic one to the
    marker of the choice its position draws, and one ``bytes.replace`` a marker puts its
    successor in place (successors are ASCII: no replacement makes a marker). All of it C
    loops over bytes, about 2.3 times faster than laying out indices, and it runs over
    pieces of :data:`PIECE` symbols: what each makes stays in the processor's cache, and
    the memory it takes is the last piece's again (a word of megabytes run whole took a
    thousand page faults)."""
    table = bytearray(range(256))
    first: dict[int, int] = {}  # a rewritten symbol's byte: its first choice's marker
    successors: list[tuple[bytes, bytes]] = []  # (marker, successor)
    for symbol, rule in rules.items():
        first[ord(symbol)] = table[ord(symbol)] = MARKERS + len(successors)
        for successor in rule.successors:
            successors.append((bytes((MARKERS + len(successors),)), successor.encode("ascii")))
    bounds = _bounds(rules)
    current = word
    for k in range(1, n + 1):
        pieces, made = [], 0
        for start in range(0, len(current), PIECE):
            piece = current[start : start + PIECE]
            marked = bytearray(piece.translate(table))
            symbols, markers = np.frombuffer(piece, np.uint8), np.frombuffer(marked, np.uint8)
            for code, thresholds in bounds.items():
                where = np.flatnonzero(symbols == code)
                if where.size:  # a position is where's (not negative) plus the piece's start
                    draws = seeded.draws(seed, k, where.view(np.uint64), start)
                    markers[where] = seeded.chosen(draws, thresholds, first[code])
            for marker, replacement in successors:
                marked = marked.replace(marker, replacement)
            pieces.append(marked)
            made += len(marked)
            if most is not None and made > most:  # stopped the moment it passes
                raise _Over(k, made)
        current = b"".join(pieces)
    return current


#: Symbols of a word rewritten at once by :func:`_by_markers`.
PIECE = 1 << 15


def _by_index(
    word: bytes, rules: Mapping[str, Rule], n: int, seed: int, most: int | None = None
) -> bytes:
    """Every successor in one pool (ids 0..255 are the symbols themselves, the rules'
    choices follow); each output symbol is read from the pool at the index of its place in
    its chosen successor."""
    successors: list[bytes] = []
    first = np.arange(256, dtype=np.int64)  # each byte's first choice
    for symbol, rule in rules.items():
        first[ord(symbol)] = 256 + len(successors)
        successors += [successor.encode("ascii") for successor in rule.successors]
    pool = Pool.of(successors)
    bounds = _bounds(rules)
    current = np.frombuffer(word, dtype=np.uint8)
    for k in range(1, n + 1):
        ids = first[current]
        for code, thresholds in bounds.items():
            where = np.flatnonzero(current == code)
            if where.size:
                ids[where] += seeded.chosen(
                    seeded.draws(seed, k, where.view(np.uint64)), thresholds
                )
        sizes = pool.lengths[ids]
        size = int(sizes.sum())
        if most is not None and size > most:  # before it is laid out
            raise _Over(k, size)
        current = pool.laid_out(ids, sizes)
    return current.tobytes()


def _bounds(rules: Mapping[str, Rule]) -> dict[int, np.ndarray]:
    """For each stochastic symbol (its byte), the bounds of its choices."""
    return {ord(s): seeded.thresholds(rule.weights) for s, rule in rules.items() if rule.stochastic}
