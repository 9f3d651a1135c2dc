"""A word laid out from a pool of successors, in numpy: the pool holds the 256 byte values
themselves (id ``b`` keeps the symbol ``b``), then each successor (ids 256 on); a word is
rewritten by giving each of its symbols an id and reading every output symbol from the
pool at its place in its id's successor. Stochastic rules with many choices
(:mod:`lsyspipe.rewriting.rewrite`) and context-sensitive rules
(:mod:`lsyspipe.rewriting.contexts`) lay their words out so."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["Pool"]


@dataclass(frozen=True)
class Pool:
    """The pool's bytes, and each id's start and length in them."""

    data: np.ndarray
    starts: np.ndarray
    lengths: np.ndarray

    @classmethod
    def of(cls, successors: Sequence[bytes]) -> Pool:
        """The byte values, then ``successors`` (successor ``i`` has the id ``256 + i``)."""
        lengths = np.asarray([1] * 256 + [len(s) for s in successors], dtype=np.int64)
        data = np.frombuffer(bytes(range(256)) + b"".join(successors), dtype=np.uint8)
        return cls(data, np.cumsum(lengths) - lengths, lengths)

    def laid_out(self, ids: np.ndarray, sizes: np.ndarray | None = None) -> np.ndarray:
        """The symbols of each id's successor, one after the other (``sizes``: their
        lengths, ``lengths[ids]``, where the caller has them)."""
        sizes = self.lengths[ids] if sizes is None else sizes
        ends = np.cumsum(sizes)
        # Output position j of symbol i reads its successor at start[i] + (j - offset[i]).
        source = np.repeat(self.starts[ids] - (ends - sizes), sizes)
        source += np.arange(source.size, dtype=np.int64)
        laid: np.ndarray = self.data[source]
        return laid
