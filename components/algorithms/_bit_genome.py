"""Evoga's 8-bit genome, shared by the GAs: genes are uint8 decoded as
w = range - (g / 255) * 2 * range, mutated by flipping each bit with a probability; the
random stream is a PCG64 state kept in the algorithm's state (checkpointed as JSON)."""

from __future__ import annotations

import numpy as np


def generator(state: dict) -> np.random.Generator:
    """The state's random stream, continued where it stopped."""
    bits = np.random.PCG64()
    bits.state = state
    return np.random.Generator(bits)


def decode(genes: np.ndarray, weight_range: float) -> np.ndarray:
    return weight_range - genes.astype(np.float64) / 255.0 * 2.0 * weight_range


def mutate(genes: np.ndarray, rng: np.random.Generator, rate: float) -> np.ndarray:
    """Each of the genes' bits flipped with probability `rate`."""
    bits = np.unpackbits(genes[..., None], axis=-1)
    flips = rng.random(bits.shape) < rate
    return np.packbits(bits ^ flips, axis=-1)[..., 0]
