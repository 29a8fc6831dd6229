"""Exponential natural evolution strategies (Glasmachers, Schaul, Yi, Wierstra & Schmidhuber
2010, Algorithm 1), as FARSA's Evoga ran it (`XnesAlgo` in S-A-L-S-A/salsa core/newga).

Samples x_k = mu + sigma B z_k, z_k ~ N(0, I), ranked by fitness into the paper's utilities
u_k = max(0, log(lambda/2 + 1) - log k) / sum - 1/lambda. The natural gradient in local
coordinates moves mu by eta_mu sigma B G_delta, sigma by exp(eta_sigma G_sigma / 2) and B
by expm(eta_B G_B / 2), with the paper's defaults: lambda = 4 + floor(3 ln d), eta_mu = 1,
eta_sigma = eta_B = 3 (3 + ln d) / (5 d sqrt d). Samples are clipped to the genome's range
for evaluation; the update uses the unclipped z. A short numpy implementation: expm of a
symmetric matrix is an eigendecomposition, and one 199 x 199 update takes milliseconds.

State: `centre` (mu), `sigma`, `B` (d x d), the asked `z` between ask and tell, `told`,
the PCG64 state `rng`, and `best_params`, `best_fitness` (the generation's best sample).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from farsa.errors import require
from farsa.interfaces import AlgorithmConfig
from farsa.registry import register

from ._gaussian_search import GaussianSearch
from farsa.ranges import ranged


@dataclasses.dataclass
class XnesConfig(AlgorithmConfig):
    name: str = "xnes"
    generations: int = ranged(1000, ge=1, le=10**8)
    population: int = ranged(0, ge=0, le=100000)  # 0: the paper's 4 + floor(3 ln d)
    sigma0: float = ranged(1.0, gt=0, le=1e6)
    centre_rate: float = ranged(1.0, gt=0, le=1e6)  # eta_mu
    scale_rate: float = ranged(0.0, ge=0, le=1e6)  # eta_sigma = eta_B; 0: the paper's 3 (3 + ln d) / (5 d sqrt d)


def symmetric_expm(m: np.ndarray) -> np.ndarray:
    w, v = np.linalg.eigh(m)
    return (v * np.exp(w)) @ v.T


@register("algorithm", "xnes")
class Xnes(GaussianSearch):
    Config = XnesConfig

    @staticmethod
    def validate(cfg) -> None:
        GaussianSearch.validate(cfg)
        require(cfg.population == 0 or cfg.population >= 2, "algorithm.population", "0 (automatic) or at least 2",
                cfg.population)

    def __init__(self, cfg, num_parameters):
        super().__init__(cfg, num_parameters)
        d = num_parameters
        self.population = cfg.population or 4 + int(math.floor(3 * math.log(d)))
        self.scale_rate = cfg.scale_rate or 3 * (3 + math.log(d)) / (5 * d * math.sqrt(d))
        ranks = np.arange(1, self.population + 1)
        u = np.maximum(0.0, math.log(self.population / 2 + 1) - np.log(ranks))
        self.utilities = u / u.sum() - 1.0 / self.population  # best first

    def init(self, seed: np.random.SeedSequence) -> dict:
        return self.fresh_state(seed, sigma=float(self.cfg.sigma0), B=np.eye(self.num_parameters))

    def ask(self, state: dict) -> tuple[np.ndarray, dict]:
        z, state = self.draw(state, (self.population, self.num_parameters))
        x = state["centre"] + state["sigma"] * z @ state["B"].T
        return self.clipped(x), state | {"z": z}

    def tell(self, state: dict, fitness: np.ndarray) -> dict:
        fitness = np.asarray(fitness, dtype=np.float64)
        z, B, sigma, d = state["z"], state["B"], float(state["sigma"]), self.num_parameters
        u = np.empty(self.population)
        u[np.argsort(-fitness, kind="stable")] = self.utilities
        g_delta = u @ z
        g_m = (z.T * u) @ z - u.sum() * np.eye(d)
        g_sigma = np.trace(g_m) / d
        g_b = g_m - g_sigma * np.eye(d)
        x = state["centre"] + sigma * z @ B.T
        told = {k: v for k, v in state.items() if k != "z"}
        return told | self.best_of(x, fitness) | {
            "centre": state["centre"] + self.cfg.centre_rate * sigma * B @ g_delta,
            "sigma": sigma * math.exp(self.scale_rate / 2 * g_sigma),
            "B": B @ symmetric_expm(self.scale_rate / 2 * g_b),
            "told": int(state["told"]) + 1}

    def logged(self, state: dict) -> dict:
        return {"sigma": round(float(state["sigma"]), 6)}

    def describe(self) -> dict:
        return super().describe() | {"population": self.population, "sigma0": self.cfg.sigma0,
                                     "scale_rate": round(self.scale_rate, 6),
                                     "genes": f"real, clipped to [-{self.cfg.weight_range}, {self.cfg.weight_range}]"}
