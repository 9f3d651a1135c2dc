"""The seeded choices of stochastic rules: a uniform draw for each position of a word from
(seed, iteration, position), the same on every machine, and the choice each draw makes
among a rule's successors by their weights. Words of symbols and words of modules, in bulk
or a module at a time, all choose by these."""

from __future__ import annotations

import numpy as np

__all__ = ["chosen", "draws", "thresholds"]

_GOLDEN = 0x9E3779B97F4A7C15
_MASK = (1 << 64) - 1


def draws(seed: int, iteration: int, positions: np.ndarray, offset: int = 0) -> np.ndarray:
    """A uniform 53-bit integer for each position (plus ``offset``), from (seed, iteration,
    position): the SplitMix64 of the position plus a key of the seed and the iteration, its
    top 53 bits. The same on every machine (``u = draw / 2**53`` is the uniform number in
    [0, 1)). Arrays of unsigned integers wrap modulo 2**64 without a warning, as SplitMix64
    multiplies."""
    key = _splitmix((_splitmix(seed & _MASK) ^ iteration) & _MASK)
    z: np.ndarray = positions + np.uint64((key + _GOLDEN + offset) & _MASK)
    shifted = np.empty_like(z)  # one buffer for the three shifts
    z ^= np.right_shift(z, np.uint64(30), out=shifted)
    z *= np.uint64(0xBF58476D1CE4E5B9)
    z ^= np.right_shift(z, np.uint64(27), out=shifted)
    z *= np.uint64(0x94D049BB133111EB)
    z ^= np.right_shift(z, np.uint64(31), out=shifted)
    z >>= np.uint64(11)
    return z


def thresholds(weights: tuple[float, ...]) -> np.ndarray:
    """The bounds between a stochastic rule's choices, as 53-bit integers: a draw takes the
    first choice whose share of the weights, summed so far, exceeds ``draw / 2**53``. The
    last choice has no bound, so a draw just under 2**53 still picks it. ``u >= share`` is
    ``draw >= ceil(share * 2**53)`` exactly (both sides are integers times 2**-53)."""
    shares = np.cumsum(np.asarray(weights, dtype=np.float64))
    shares = shares[:-1] / shares[-1]
    thresholds: np.ndarray = np.ceil(shares * (1 << 53)).astype(np.uint64)
    return thresholds


def chosen(draws: np.ndarray, thresholds: np.ndarray, first: int = 0) -> np.ndarray:
    """Each draw's choice: ``first`` plus how many thresholds it reaches (as bytes where
    ``first`` and the choices fit in one, as markers do)."""
    dtype = np.uint8 if first + len(thresholds) < 256 else np.int64
    chosen: np.ndarray = np.full(draws.size, first, dtype=dtype)
    for threshold in thresholds:
        chosen += draws >= threshold
    return chosen


def _splitmix(x: int) -> int:
    z = (x + _GOLDEN) & _MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
    return z ^ (z >> 31)
