"""Sensor noise, as FARSA's NoisyDevice: uniform or Gaussian, added to a reading in [0, 1].

The noise is counter-based: each value is a hash of (the simulation's start state, the
step, the channel), so it is the same whatever the batch holds or its size, differs
trial by trial (each starts elsewhere), and needs no random state to save.
"""

from __future__ import annotations

import dataclasses

import numba
import numpy as np

from .errors import require
from .ranges import ranged

KINDS = ("none", "uniform", "gaussian")
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)


@dataclasses.dataclass
class NoiseConfig:
    kind: str = "none"  # none | uniform | gaussian
    amount: float = ranged(0.0, ge=0, le=1)  # uniform: half-width; gaussian: standard deviation (sensor units, [0, 1])


@numba.njit(cache=True)
def _mix_one(x):  # pragma: no cover - compiled
    """splitmix64's finaliser: a well-spread 64-bit hash (uint64 arithmetic wraps by design)."""
    x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return x ^ (x >> np.uint64(31))


_mix = numba.vectorize(["uint64(uint64)"], cache=True)(_mix_one.py_func)  # the same hash, elementwise


@numba.njit(cache=True)
def _unit(x):  # pragma: no cover - compiled
    """A hash to a uniform float in (0, 1)."""
    return (np.float64(x >> np.uint64(11)) + 0.5) / 9007199254740992.0  # 2**53


@numba.njit(cache=True)
def _add_noise(out, keys, step, gaussian, amount):  # pragma: no cover - compiled
    """out[i, j] += the noise of (key i, step, channel j), then clip to [0, 1]."""
    golden = np.uint64(0x9E3779B97F4A7C15)
    base = np.uint64(step) * golden
    for i in range(out.shape[0]):
        for j in range(out.shape[1]):
            h = _mix_one(keys[i] ^ (base + np.uint64(j)))
            if gaussian:  # Box-Muller on two hashes of the same counter
                u1, u2 = _unit(h), _unit(_mix_one(h ^ golden))
                noise = np.sqrt(-2.0 * np.log(u1)) * np.cos(2.0 * np.pi * u2) * amount
            else:
                noise = (2.0 * _unit(h) - 1.0) * amount
            out[i, j] = min(max(out[i, j] + noise, 0.0), 1.0)


class Noise:
    """Adds noise to one sensor's (B, size) readings; `where` names it in errors."""

    def __init__(self, cfg: NoiseConfig, where: str, salt: int = 0):
        require(cfg.kind in KINDS, f"{where}.noise.kind", " | ".join(KINDS), cfg.kind)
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
        _add_noise(out, self.keys, self.step, self.kind == "gaussian", self.amount)
