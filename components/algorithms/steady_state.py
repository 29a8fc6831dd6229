"""FARSA's steady-state GA (Massera et al. 2014, section 4.1; FARSA's Evoga).

Genes are 8-bit integers decoded as w = range - (g / 255) * 2 * range. Each generation
every parent makes one offspring by flipping each bit with probability mutation_rate;
parents and offspring are all evaluated, and offspring that beat parents replace the
worst parents. That is the best `parents` of the union, parents winning ties.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.algorithm import Algorithm, AlgorithmConfig
from farsa.errors import require
from farsa.registry import register


@dataclasses.dataclass
class SteadyStateConfig(AlgorithmConfig):
    name: str = "steady_state"
    generations: int = 5000
    parents: int = 20
    mutation_rate: float = 0.05  # per bit


@register("algorithm", "steady_state")
class SteadyStateGA(Algorithm):
    Config = SteadyStateConfig

    @staticmethod
    def validate(cfg) -> None:
        Algorithm.validate(cfg)
        require(cfg.parents >= 1, "algorithm.parents", "at least 1", cfg.parents)
        require(0.0 <= cfg.mutation_rate <= 1.0, "algorithm.mutation_rate", "a probability in [0, 1]", cfg.mutation_rate)

    def __init__(self, cfg, num_parameters, seed):
        super().__init__(cfg, num_parameters, seed)
        self.rng = np.random.default_rng(seed)
        self.parents = self.rng.integers(0, 256, size=(cfg.parents, num_parameters), dtype=np.uint8)
        self.offspring = None

    def decode(self, genes: np.ndarray) -> np.ndarray:
        r = self.cfg.weight_range
        return r - genes.astype(np.float64) / 255.0 * 2.0 * r

    def mutate(self, genes: np.ndarray) -> np.ndarray:
        bits = np.unpackbits(genes[..., None], axis=-1)
        flips = self.rng.random(bits.shape) < self.cfg.mutation_rate
        return np.packbits(bits ^ flips, axis=-1)[..., 0]

    def ask(self) -> np.ndarray:
        self.offspring = self.mutate(self.parents)
        return self.decode(np.concatenate([self.parents, self.offspring]))

    def tell(self, fitness) -> None:
        union = np.concatenate([self.parents, self.offspring])
        order = np.argsort(-np.asarray(fitness), kind="stable")[: self.cfg.parents]
        self.parents = union[order]
        self.best_params = self.decode(union[order[0]])
        self.best_fitness = float(fitness[order[0]])

    def state(self):
        return {"parents": self.parents, "best_params": self.best_params}, {
            "rng": self.rng.bit_generator.state, "best_fitness": self.best_fitness}

    def restore(self, arrays, meta) -> None:
        self.parents = arrays["parents"].astype(np.uint8)
        self.best_params, self.best_fitness = arrays["best_params"], meta["best_fitness"]
        self.rng.bit_generator.state = meta["rng"]

    def describe(self) -> dict:
        return super().describe() | {
            "parents": self.cfg.parents,
            "offspring": self.cfg.parents,
            "evaluated_per_generation": 2 * self.cfg.parents,
            "genes": f"8-bit, decoded to [-{self.cfg.weight_range}, {self.cfg.weight_range}]",
            "mutation_rate": self.cfg.mutation_rate,
        }
