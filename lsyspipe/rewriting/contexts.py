"""Context-sensitive rewriting in bulk: one iteration of a word whose rules look at a
module's neighbours (ABOP's 2L-systems, Hogeweg and Hesper's plants), made by numpy over
all its modules at once, the loop's word exactly, where its rules allow.

The loop (``_rewrite_loop`` of :mod:`lsyspipe.rewriting.rewrite`) finds a module's
neighbours in tables made a position at a time (:class:`lsyspipe.spec.modules.Neighbours`),
then tries each production on it: a few microseconds a module. Here the same tables are
made at once. Each position points at where its neighbour is looked for (itself where it
counts; the position before it past a ``[`` or an ignored symbol; past a finished branch,
the position before its ``[``), and the pointers are followed by doubling: each round every
pointer jumps to where its target points, so a chain of any length takes about log2 of it
rounds. Each production, in the order the rules give them, then takes the modules of its
symbol that no production before it took and whose contexts it finds (the loop's
matching, a pattern symbol at a time, over all of them at once); a stochastic production's
choice is drawn from the same hash of the same positions.

It says None, and the loop does the iteration, where a module has parameters, a
production has a condition, a context names a bracket, or the word's brackets do not pair.
"""

from __future__ import annotations

import numpy as np

from ..spec.model import Spec
from ..spec.modules import ModuleWord, Pattern, productions_by_symbol
from .draws import chosen, draws, thresholds
from .pool import Pool

__all__ = ["FROM", "rewritten"]

#: The shortest word rewritten in bulk: below it the loop is as fast (Hogeweg and Hesper's
#: plant (b): at 143 modules 0.59 ms in bulk against 0.43 ms, at 396 0.92 against 1.05 ms,
#: at 16,792 3.1 ms against 49 ms).
FROM = 256

_OPEN, _CLOSE = ord("["), ord("]")


def rewritten(spec: Spec, word: ModuleWord, k: int) -> ModuleWord | None:
    """Iteration ``k`` of ``word``: every module rewritten by the first production that
    applies to it, its contexts found as the loop finds them, or kept; None where the loop
    must (see the module's docstring). The word's length was checked against the limits
    already."""
    if not _bulk_rules(spec) or any(word.args):
        return None
    codes = np.frombuffer(word.symbols.encode("ascii"), dtype=np.uint8)
    partner = _partners(codes)
    if partner is None:
        return None
    ignored = np.isin(codes, np.frombuffer(spec.ignore.encode("ascii"), dtype=np.uint8))
    before, after = _before(codes, partner, ignored), _after(codes, partner, ignored)
    # Each module's successor, by its id in a pool: its own symbol (kept), or a rule's.
    successors: list[bytes] = []
    ids = codes.astype(np.int64)
    for symbol, productions in productions_by_symbol(spec.productions).items():
        left = np.flatnonzero(codes == ord(symbol))
        for production in productions:
            if not left.size:
                break
            found = _matched(codes, before, after, left, production.left, production.right)
            taken = left[found]
            first = 256 + len(successors)  # the id its first successor takes
            successors += [
                "".join(t.symbol for t in successor).encode("ascii")
                for successor in production.successors
            ]
            if production.stochastic:
                drawn = draws(spec.seed, k, taken.astype(np.uint64))
                ids[taken] = chosen(drawn, thresholds(production.weights), first)
            else:
                ids[taken] = first
            left = left[~found]
    symbols = Pool.of(successors).laid_out(ids).tobytes().decode("ascii")
    return ModuleWord(symbols, ((),) * len(symbols))


def _bulk_rules(spec: Spec) -> bool:
    """Whether the rules are for :func:`rewritten`: none has parameters or a condition,
    and no context names a bracket."""
    for production in spec.productions:
        patterns = (*production.left, production.strict, *production.right)
        if production.condition is not None or any(p.params for p in patterns):
            return False
        if any(p.symbol in "[]" for p in patterns):
            return False
        if any(t.args for successor in production.successors for t in successor):
            return False
    return True


def _partners(codes: np.ndarray) -> np.ndarray | None:
    """For each ``[`` the position of its ``]`` and back, -1 for every other symbol (the
    loop's :func:`~lsyspipe.spec.modules.partners`); None where the brackets do not pair
    (a ``]`` before its ``[``, or one left open)."""
    opens, closes = codes == _OPEN, codes == _CLOSE
    depth = np.cumsum(opens.astype(np.int64) - closes)  # after each position
    if depth.size and (depth.min() < 0 or depth[-1] != 0):
        return None
    brackets = np.flatnonzero(opens | closes)
    # A [ and its ] stand at one depth (the ['s after it, the ]'s before it); at each depth
    # they alternate, in order, [ then its ].
    level = depth[brackets] + closes[brackets]
    paired = brackets[np.lexsort((brackets, level))]
    partner = np.full(codes.size, -1, dtype=np.int64)
    partner[paired[0::2]], partner[paired[1::2]] = paired[1::2], paired[0::2]
    return partner


def _followed(pointer: np.ndarray) -> np.ndarray:
    """Where each pointer leads, followed until it points at itself: doubled each round
    (every pointer to its target's), so about log2 of the longest chain rounds."""
    while True:
        further = pointer[pointer]
        if np.array_equal(further, pointer):
            return pointer
        pointer = further


def _before(codes: np.ndarray, partner: np.ndarray, ignored: np.ndarray) -> np.ndarray:
    """For each position, the first at or left of it that a left context counts (finished
    branches, ``[`` and ignored symbols skipped), -1 where none is: the loop's
    ``Neighbours.before``."""
    size = codes.size
    position = np.arange(size, dtype=np.int64)
    pointer = np.append(position, size)  # ``size`` stands for -1: nothing to the left
    closes = codes == _CLOSE
    passed = ~closes & ((codes == _OPEN) | ignored)
    pointer[:-1][passed] = position[passed] - 1
    pointer[:-1][closes] = partner[closes] - 1  # before the branch's [
    pointer[pointer < 0] = size
    found = _followed(pointer)[:-1]
    return np.where(found == size, -1, found)


def _after(codes: np.ndarray, partner: np.ndarray, ignored: np.ndarray) -> np.ndarray:
    """For each position, the first at or right of it that a right context counts
    (branches and ignored symbols skipped), ``len`` where none is: the loop's
    ``Neighbours.after``."""
    size = codes.size
    position = np.arange(size, dtype=np.int64)
    pointer = np.append(position, size)  # ``size``: nothing to the right
    opens = ~ignored & (codes == _OPEN)
    pointer[:-1][ignored] = position[ignored] + 1
    pointer[:-1][opens] = partner[opens] + 1  # past the branch's ]
    return _followed(pointer)[:-1]


def _matched(
    codes: np.ndarray,
    before: np.ndarray,
    after: np.ndarray,
    at: np.ndarray,
    left: tuple[Pattern, ...],
    right: tuple[Pattern, ...],
) -> np.ndarray:
    """Whether the modules at ``at`` have the contexts ``left`` and ``right``, found as the
    loop's ``match_left`` and ``match_right`` find them."""
    size = codes.size
    found = np.ones(at.size, dtype=bool)
    j = at - 1
    for pattern in reversed(left):
        j = np.where(j >= 0, before[np.maximum(j, 0)], -1)
        found &= (j >= 0) & (codes[np.maximum(j, 0)] == ord(pattern.symbol))
        j -= 1
    j = at + 1
    for pattern in right:
        j = np.where(j < size, after[np.minimum(j, size - 1)], j)
        symbol = codes[np.minimum(j, size - 1)]
        found &= (j < size) & (symbol != _CLOSE) & (symbol == ord(pattern.symbol))
        j += 1
    return found
