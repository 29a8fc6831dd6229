"""FARSA's steady-state GA (Massera et al. 2014, section 4.1; FARSA's Evoga).

Genes are 8-bit integers decoded as w = range - (g / 255) * 2 * range. Each generation
every parent makes one offspring by flipping each bit with probability mutation_rate;
parents and offspring are all evaluated, and offspring that beat parents replace the
worst parents. That is the best `parents` of the union, parents winning ties.

State: `parents` (uint8), `offspring` (between ask and tell), the PCG64 state `rng`, and
`best_params`, `best_fitness`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.errors import require
from farsa.interfaces import Algorithm, AlgorithmConfig
from farsa.registry import register


@dataclasses.dataclass
class SteadyStateConfig(AlgorithmConfig):
    name: str = "steady_state"
    generations: int = 5000
    parents: int = 20
    mutation_rate: float = 0.05  # per bit


def generator(state: dict) -> np.random.Generator:
    """The state's random stream, continued where it stopped."""
    bits = np.random.PCG64()
    bits.state = state
    return np.random.Generator(bits)


@register("algorithm", "steady_state")
class SteadyStateGA(Algorithm):
    Config = SteadyStateConfig

    @staticmethod
    def validate(cfg) -> None:
        Algorithm.validate(cfg)
        require(cfg.parents >= 1, "algorithm.parents", "at least 1", cfg.parents)
        require(0.0 <= cfg.mutation_rate <= 1.0, "algorithm.mutation_rate", "a probability in [0, 1]", cfg.mutation_rate)

    def init(self, seed: np.random.SeedSequence) -> dict:
        rng = np.random.default_rng(seed)
        parents = rng.integers(0, 256, size=(self.cfg.parents, self.num_parameters), dtype=np.uint8)
        return {"parents": parents, "rng": rng.bit_generator.state, "best_params": None, "best_fitness": -np.inf}

    def decode(self, genes: np.ndarray) -> np.ndarray:
        r = self.cfg.weight_range
        return r - genes.astype(np.float64) / 255.0 * 2.0 * r

    def mutate(self, genes: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        bits = np.unpackbits(genes[..., None], axis=-1)
        flips = rng.random(bits.shape) < self.cfg.mutation_rate
        return np.packbits(bits ^ flips, axis=-1)[..., 0]

    def ask(self, state: dict) -> tuple[np.ndarray, dict]:
        rng = generator(state["rng"])
        offspring = self.mutate(state["parents"], rng)
        return self.decode(np.concatenate([state["parents"], offspring])), state | {"offspring": offspring,
                                                                                   "rng": rng.bit_generator.state}

    def tell(self, state: dict, fitness: np.ndarray) -> dict:
        union = np.concatenate([state["parents"], state["offspring"]])
        order = np.argsort(-np.asarray(fitness), kind="stable")[: self.cfg.parents]
        told = {k: v for k, v in state.items() if k != "offspring"}
        return told | {"parents": union[order], "best_params": self.decode(union[order[0]]),
                       "best_fitness": float(fitness[order[0]])}

    def describe(self) -> dict:
        return super().describe() | {
            "parents": self.cfg.parents,
            "offspring": self.cfg.parents,
            "evaluated_per_generation": 2 * self.cfg.parents,
            "genes": f"8-bit, decoded to [-{self.cfg.weight_range}, {self.cfg.weight_range}]",
            "mutation_rate": self.cfg.mutation_rate,
        }
