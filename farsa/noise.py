"""Sensor noise, as FARSA's NoisyDevice: uniform or Gaussian, added to a reading in [0, 1].

The noise is counter-based: each value is a hash of (the simulation's start state, the
step, the channel), so it is the same whatever the batch holds or its size, differs
trial by trial (each starts elsewhere), and needs no random state to save.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .errors import require

KINDS = ("none", "uniform", "gaussian")
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)


@dataclasses.dataclass
class NoiseConfig:
    kind: str = "none"  # none | uniform | gaussian
    amount: float = 0.0  # uniform: half-width; gaussian: standard deviation (sensor units, [0, 1])


def _mix(x: np.ndarray) -> np.ndarray:
    """splitmix64's finaliser: a well-spread 64-bit hash, elementwise (wraps by design)."""
    x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return x ^ (x >> np.uint64(31))


def _unit(x: np.ndarray) -> np.ndarray:
    """Hashes to uniform floats in (0, 1)."""
    return ((x >> np.uint64(11)).astype(np.float64) + 0.5) / float(1 << 53)


class Noise:
    """Adds noise to one sensor's (B, size) readings; `where` names it in errors."""

    def __init__(self, cfg: NoiseConfig, where: str, salt: int = 0):
        require(cfg.kind in KINDS, f"{where}.noise.kind", " | ".join(KINDS), cfg.kind)
        require(cfg.amount >= 0, f"{where}.noise.amount", "0 or more", cfg.amount)
        self.kind, self.amount = cfg.kind, cfg.amount
        self.enabled = cfg.kind != "none" and cfg.amount > 0
        self.salt = np.uint64(salt)

    def reset(self, start_state: np.ndarray, rows: int) -> None:
        """Key each of `rows` readings by its simulation's start state ((nsim, n) floats)."""
        if not self.enabled:
            return
        bits = np.ascontiguousarray(start_state, dtype=np.float64).view(np.uint64)
        with np.errstate(over="ignore"):
            key = np.full(len(bits), self.salt * _GOLDEN, dtype=np.uint64)
            for column in bits.T:
                key = _mix(key ^ column)
            per_row = rows // len(bits)  # the robots of one world: one key each
            self.keys = _mix(np.repeat(key, per_row) + np.tile(np.arange(per_row, dtype=np.uint64), len(bits)) * _GOLDEN)
        self.step = 0

    def apply(self, out: np.ndarray) -> None:
        """Add this step's noise to out (rows, size) and clip it back to [0, 1]."""
        if not self.enabled:
            return
        self.step += 1
        with np.errstate(over="ignore"):
            counter = np.uint64(self.step) * _GOLDEN + np.arange(out.shape[1], dtype=np.uint64)
            h = _mix(self.keys[:, None] ^ counter[None, :])
            if self.kind == "uniform":
                noise = (2.0 * _unit(h) - 1.0) * self.amount
            else:  # Box-Muller on two hashes of the same counter
                u1, u2 = _unit(h), _unit(_mix(h ^ _GOLDEN))
                noise = np.sqrt(-2.0 * np.log(u1)) * np.cos(2.0 * np.pi * u2) * self.amount
        out += noise
        np.clip(out, 0.0, 1.0, out=out)
