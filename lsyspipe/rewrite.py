"""Expansion: rewrite every symbol of a word in parallel, n times.

Words are ``bytes`` (symbols are one ASCII character each), so that they cost a byte a symbol
and numpy can work on them without copying.

Deterministic rules are expanded by memoised joining: the expansion of a symbol after k
iterations is the concatenation of its successor's symbols after k - 1, so each level is a
few ``bytes.join`` calls over the previous level's pieces and no string is ever built a
character at a time. Stochastic rules are expanded level by level with numpy; the successor
chosen for the symbol at position i of iteration k depends only on (seed, k, i) through a
fixed integer hash (SplitMix64), so the same spec gives the same word on every machine and
Python version.

Context-sensitive and parametric rules (:mod:`lsyspipe.modules`) are applied module by
module, left to right: a context rule is tried before a context-free one, then file order;
the first whose context, arity and condition hold is applied; stochastic choices use the
same (seed, k, i) numbers. Their words are ``bytes`` again when the spec has no parameters,
a :class:`~lsyspipe.modules.ModuleWord` when it has.

Before any work the growth matrix predicts the size (for stochastic rules, an upper bound)
and :class:`~lsyspipe.errors.ExpansionLimitError` refuses a word over the budget. Rules
with contexts or conditions need not apply, so their bound is checked one iteration ahead,
from the word in hand: a condition that stops growth is never refused for what it stops.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

import numpy as np

from .budget import DEFAULT_MAX_SYMBOLS, check_budget, effective_depth
from .errors import LOWER_N, ExpansionLimitError, ExpressionError
from .growth import reachable_from
from .model import Rule, Spec
from .modules import ModuleWord, Neighbours, Production, match_left, match_right

__all__ = [
    "DEFAULT_CHUNK",
    "expand",
    "expand_chunks",
    "expand_word",
    "iterate",
]

#: What :func:`expand` gives: bytes, or modules with parameters for a parametric spec.
Word = bytes | ModuleWord

#: Symbols per piece of :func:`expand_chunks`.
DEFAULT_CHUNK = 1 << 22

_GOLDEN = 0x9E3779B97F4A7C15
_MASK = (1 << 64) - 1


def expand(spec: Spec, n: int, max_symbols: int = DEFAULT_MAX_SYMBOLS) -> Word:
    """The word of ``spec`` after ``n`` iterations."""
    if n < 0:
        raise ValueError("n must be at least 0")
    check_budget(spec, n, max_symbols)
    if spec.general:
        return _general(spec, _expand_modules(spec, n, max_symbols))
    n = effective_depth(spec, n)
    axiom = spec.axiom.encode("ascii")
    if spec.stochastic:
        return _expand_stochastic(axiom, spec.rules, n, spec.seed)
    return expand_word(axiom, {s: r.successors[0] for s, r in spec.rules.items()}, n)


def iterate(spec: Spec, n: int, max_symbols: int = DEFAULT_MAX_SYMBOLS) -> Iterator[Word]:
    """The words of iterations ``0..n`` in order (stochastic words as :func:`expand` gives)."""
    check_budget(spec, n, max_symbols)
    if spec.general:  # each word from the one before
        assert spec.axiom_word is not None
        word = spec.axiom_word
        yield _general(spec, word)
        for k in range(1, n + 1):
            word = _rewrite_modules(spec, word, k, max_symbols)
            yield _general(spec, word)
        return
    for k in range(n + 1):
        yield expand(spec, k, max_symbols)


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
    max_symbols: int = DEFAULT_MAX_SYMBOLS,
) -> Iterator[bytes]:
    """The word of a deterministic ``spec`` after ``n`` iterations, in consecutive pieces of
    about ``chunk`` symbols (at most twice that), never holding the whole word.

    The word is the derivation tree's leaves in order: a symbol after k iterations is its
    successor's symbols after k - 1. The walk goes down that tree until a subtree's word is
    at most ``chunk`` long, which it joins (and remembers: the same few subtrees recur).
    """
    if spec.stochastic or spec.general:
        raise ValueError("only deterministic context-free words are expanded in pieces")
    if n < 0:
        raise ValueError("n must be at least 0")
    check_budget(spec, n, max_symbols)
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


def _expand_modules(spec: Spec, n: int, max_symbols: int) -> ModuleWord:
    assert spec.axiom_word is not None
    word = spec.axiom_word
    for k in range(1, n + 1):
        word = _rewrite_modules(spec, word, k, max_symbols)
    return word


def _rewrite_modules(spec: Spec, word: ModuleWord, k: int, max_symbols: int) -> ModuleWord:
    """Iteration ``k``: every module of ``word`` rewritten by the first production that
    applies to it (see the module's docstring), or kept."""
    table = _productions_by_symbol(spec.productions)
    longest = {c: max([1, *(len(s) for p in ps for s in p.successors)]) for c, ps in table.items()}
    bound = len(word) + sum(
        (longest[c] - 1) * word.symbols.count(c) for c in longest if longest[c] > 1
    )
    if bound > max_symbols:
        raise ExpansionLimitError(
            f"{spec.name}: the word at n={k} could have up to {bound:,} symbols (its "
            f"{len(word):,} modules at n={k - 1}, each rewritten by its longest rule), over "
            f"the budget of {max_symbols:,}; {LOWER_N} or raise --max-symbols",
            predicted=bound,
            budget=max_symbols,
        )
    symbols, args = word.symbols, word.args
    context = any(p.has_context for p in spec.productions)
    near = Neighbours.of(symbols, spec.ignore) if context else None
    chance = (
        _uniform(spec.seed, k, np.arange(len(symbols), dtype=np.uint64)).tolist()
        if spec.stochastic
        else []
    )
    # The upper bounds of each stochastic production's choices, as the core computes them.
    bounds = {
        id(p): (np.cumsum(p.weights) / np.sum(p.weights))[:-1]
        for p in spec.productions
        if p.stochastic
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
                choice = int(np.searchsorted(bounds[id(production)], chance[i], side="right"))
            try:
                for template in production.successors[choice]:
                    out_symbols.append(template.symbol)
                    out_args.append(tuple(f(*values) for f in template.args))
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


def _productions_by_symbol(productions: tuple[Production, ...]) -> dict[str, list[Production]]:
    table: dict[str, list[Production]] = {}
    for production in productions:
        table.setdefault(production.strict.symbol, []).append(production)
    return table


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


def _expand_stochastic(word: bytes, rules: Mapping[str, Rule], n: int, seed: int) -> bytes:
    pool, start, length, first, cumulative = _successor_table(rules)
    current = np.frombuffer(word, dtype=np.uint8)
    for k in range(1, n + 1):
        ids = first[current].astype(np.int64)
        for symbol, bounds in cumulative.items():
            where = np.flatnonzero(current == symbol)
            if where.size:
                u = _uniform(seed, k, where.astype(np.uint64))
                ids[where] += np.searchsorted(bounds, u, side="right")
        sizes = length[ids]
        total = int(sizes.sum())
        offsets = np.cumsum(sizes) - sizes
        source = np.repeat(start[ids] - offsets, sizes) + np.arange(total, dtype=np.int64)
        current = pool[source]
    return current.tobytes()


def _successor_table(
    rules: Mapping[str, Rule],
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[int, np.ndarray]]:
    """Every successor in one pool: ids 0..255 are the symbols themselves, rules follow.

    Returns the pool, each id's start and length in it, each byte's first id, and for each
    stochastic symbol the upper bounds of its choices in [0, 1).
    """
    pieces = [bytes(range(256))]
    start = list(range(256))
    length = [1] * 256
    first = np.arange(256, dtype=np.int64)
    cumulative: dict[int, np.ndarray] = {}
    offset = 256
    for symbol, rule in rules.items():
        code = ord(symbol)
        first[code] = len(start)
        for successor in rule.successors:
            encoded = successor.encode("ascii")
            pieces.append(encoded)
            start.append(offset)
            length.append(len(encoded))
            offset += len(encoded)
        if rule.stochastic:
            weights = np.asarray(rule.weights, dtype=np.float64)
            # The last bound stays below 1 so a u just under 1 still picks the last choice.
            cumulative[code] = (np.cumsum(weights) / weights.sum())[:-1]
    pool = np.frombuffer(b"".join(pieces), dtype=np.uint8)
    return pool, np.asarray(start, np.int64), np.asarray(length, np.int64), first, cumulative


def _uniform(seed: int, iteration: int, positions: np.ndarray) -> np.ndarray:
    """Uniform numbers in [0, 1) from (seed, iteration, position), the same everywhere."""
    key = _splitmix((_splitmix(seed & _MASK) ^ iteration) & _MASK)
    with np.errstate(over="ignore"):
        z = positions + np.uint64(key) + np.uint64(_GOLDEN)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        z = z ^ (z >> np.uint64(31))
    return (z >> np.uint64(11)).astype(np.float64) * (1.0 / (1 << 53))


def _splitmix(x: int) -> int:
    z = (x + _GOLDEN) & _MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
    return z ^ (z >> 31)
