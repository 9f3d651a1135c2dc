"""Parametric rewriting in bulk: one iteration of a word of modules made by numpy over all
its modules at once, the loop's word exactly, where its rules allow.

The loop (``_rewrite_loop`` of :mod:`lsyspipe.rewriting.rewrite`) rewrites a module at a
time, evaluating each rule's condition and arguments for it: about a microsecond a module.
:func:`rewritten` does the same for all the modules of a symbol at once. Their arguments
become columns (one array per parameter); each production, in the order the rules give
them, takes the modules that no production before it took and whose condition holds
(every expression is evaluated over columns, :meth:`lsyspipe.spec.numbers.Expression.over_columns`,
operation for operation as the loop evaluates it, so the numbers are the loop's, bit for
bit); a stochastic production's choice is drawn from the same hash of the same positions;
and each module's successor is laid out where it goes in the new word.

It says None, and the loop does the iteration, where a rule has a context (words without
parameters are :mod:`lsyspipe.rewriting.contexts`' to rewrite in bulk), an expression
takes a power or a function other than ``sqrt``, the modules of one symbol differ in their
number of arguments, or anything would raise (a division by zero, a square root of a
negative number, a number too large): the loop says where.
"""

from __future__ import annotations

import itertools
import operator
from dataclasses import dataclass

import numpy as np

from ..spec.model import Spec
from ..spec.modules import ModuleWord, Production, Template, productions_by_symbol
from .draws import chosen, draws, thresholds

__all__ = ["FROM", "rewritten"]

#: The shortest word rewritten in bulk: the loop rewrites shorter ones as fast (the
#: Monopodial tree's rules: at 1,804 modules 1.2 ms in bulk against 1.05 ms, at 4,861
#: 0.34 ms against 0.77 ms; the row of trees' at 152,916: 5.4 times faster in bulk).
FROM = 2048

#: What a rule's expression raises in bulk where the loop's would raise (or give a number
#: that is not finite): the loop then does the iteration, and says where.
_FAILED = (FloatingPointError, ZeroDivisionError, OverflowError, ValueError)


@dataclass
class _Piece:
    """The modules (their places in the word, in order) that one successor replaces, and
    each of its templates' arguments for them, as lists of floats (one list a parameter),
    and the first as an array (None for a template without arguments)."""

    modules: np.ndarray
    templates: tuple[Template, ...]
    arguments: list[list[list[float]]]
    firsts: list[np.ndarray | None]


def rewritten(spec: Spec, word: ModuleWord, k: int) -> ModuleWord | None:
    """Iteration ``k`` of ``word``: every module rewritten by the first production that
    applies to it, or kept, as the loop does it; None where the loop must (see the module's
    docstring). The word's length was checked against the limits already."""
    if any(p.has_context for p in spec.productions):
        return None
    codes = np.frombuffer(word.symbols.encode("ascii"), dtype=np.uint8)
    pieces: list[_Piece] = []
    try:
        with np.errstate(all="raise"):
            for symbol, productions in productions_by_symbol(spec.productions).items():
                where = np.flatnonzero(codes == ord(symbol))
                if where.size:
                    found = _symbol_pieces(spec, word, k, where, productions)
                    if found is None:
                        return None
                    pieces += found
    except _FAILED:
        return None
    return _laid_out(word, codes, pieces)


def _symbol_pieces(
    spec: Spec, word: ModuleWord, k: int, where: np.ndarray, productions: list[Production]
) -> list[_Piece] | None:
    """The pieces that rewrite the modules of one symbol (at ``where``); None where they
    differ in their number of arguments or an expression is not one numpy computes as the
    loop does."""
    picked = (
        operator.itemgetter(*where.tolist())(word.args)
        if where.size > 1
        else (word.args[int(where[0])],)
    )
    arities = set(map(len, picked))
    if len(arities) > 1:
        return None
    arity = arities.pop()
    flat = np.fromiter(itertools.chain.from_iterable(picked), np.float64, where.size * arity)
    columns = flat.reshape(-1, arity).T if arity else np.zeros((0, where.size))
    left = np.arange(where.size)  # the modules no production has taken yet
    pieces = []
    for production in productions:
        if len(production.strict.params) != arity or not left.size:
            continue
        taken = left
        if production.condition_expression is not None:
            test = production.condition_expression.over_columns()
            if test is None:
                return None
            holds = np.broadcast_to(np.asarray(test(columns[:, left]), dtype=bool), left.shape)
            taken, left = left[holds], left[~holds]
        else:
            left = left[:0]
        if not taken.size:
            continue
        choices = np.zeros(taken.size, dtype=np.int64)
        if production.stochastic:
            drawn = draws(spec.seed, k, where[taken].astype(np.uint64))
            choices = chosen(drawn, thresholds(production.weights))
        for choice in np.unique(choices).tolist():
            these = taken[choices == choice]
            piece = _piece(where[these], columns[:, these], production.successors[choice])
            if piece is None:
                return None
            pieces.append(piece)
    return pieces


def _piece(
    modules: np.ndarray, columns: np.ndarray, templates: tuple[Template, ...]
) -> _Piece | None:
    """The successor ``templates`` for the modules at ``modules`` whose arguments are
    ``columns``: each template's arguments evaluated over them; None where one is not an
    expression numpy computes as the loop does, or gives a number that is not finite."""
    arguments: list[list[list[float]]] = []
    firsts: list[np.ndarray | None] = []
    for template in templates:
        values: list[list[float]] = []
        first = None
        for expression in template.expressions:
            function = expression.over_columns()
            if function is None:
                return None
            result = np.broadcast_to(np.asarray(function(columns), dtype=np.float64), modules.shape)
            if not np.isfinite(result).all():
                raise FloatingPointError
            values.append(result.tolist())
            first = result if first is None else first
        arguments.append(values)
        firsts.append(first)
    return _Piece(modules, templates, arguments, firsts)


def _laid_out(word: ModuleWord, codes: np.ndarray, pieces: list[_Piece]) -> ModuleWord:
    """The new word: each module's successor at its place (a module no piece takes, kept)."""
    sizes = np.ones(codes.size, dtype=np.int64)
    for piece in pieces:
        sizes[piece.modules] = len(piece.templates)
    starts = np.cumsum(sizes) - sizes
    total = int(sizes.sum())
    symbols = np.empty(total, dtype=np.uint8)
    arguments = np.empty(total, dtype=object)
    kept = np.ones(codes.size, dtype=bool)
    for piece in pieces:
        kept[piece.modules] = False
    at = starts[kept]
    symbols[at] = codes[kept]
    arguments[at] = np.fromiter(word.args, dtype=object, count=codes.size)[kept]
    firsts = np.full(total, np.nan)
    firsts[at] = word.first_arguments()[kept]
    for piece in pieces:
        made_by = zip(piece.templates, piece.arguments, piece.firsts, strict=True)
        for j, (template, values, first) in enumerate(made_by):
            at = starts[piece.modules] + j
            symbols[at] = ord(template.symbol)
            if first is not None:
                firsts[at] = first
            if values:
                arguments[at] = np.fromiter(zip(*values, strict=True), dtype=object, count=at.size)
            else:  # the one empty tuple in each place (assigned whole, () is no sequence)
                made = np.empty(at.size, dtype=object)
                made.fill(())
                arguments[at] = made
    return ModuleWord(symbols.tobytes().decode("ascii"), tuple(arguments.tolist()), firsts)
