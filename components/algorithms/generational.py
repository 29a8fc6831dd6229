"""Evoga's generational GA with truncation selection (`evolveGenerational` in
S-A-L-S-A/salsa, core/experiments/evorobot/src/evoga.cpp), on the 8-bit genome of
steady_state.

Each generation the whole population (`parents` x `offspring`) is evaluated, the best
`parents` are selected (ties: the earlier individual), and each makes `offspring` copies,
every bit flipped with `mutation_rate`. With `elitism` the best one's first copy is left
unmutated. Evoga leaves all `offspring` copies of the best unmutated; with farsa's trials
shared by a generation's individuals those copies would score alike, so one is kept.

State: `population` (uint8, the individuals the next ask returns), `selected` (the last
generation's best `parents`, best first: the candidates of the end-of-run selection),
`told`, the PCG64 state `rng`, and `best_params`, `best_fitness` (the generation's best).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.errors import require
from farsa.interfaces import Algorithm, AlgorithmConfig
from farsa.registry import register

from ._bit_genome import decode, generator, mutate
from farsa.ranges import ranged


@dataclasses.dataclass
class GenerationalConfig(AlgorithmConfig):
    name: str = "generational"
    generations: int = ranged(1000, ge=1, le=10**8)
    parents: int = ranged(20, ge=1, le=10000)  # Evoga's nreproducing
    offspring: int = ranged(5, ge=1, le=10000)  # copies per parent: a population of parents x offspring
    mutation_rate: float = ranged(0.05, ge=0, le=1)  # per bit
    elitism: bool = False


@register("algorithm", "generational")
class GenerationalGA(Algorithm):
    Config = GenerationalConfig

    @staticmethod
    def validate(cfg) -> None:
        Algorithm.validate(cfg)
        require(cfg.parents * cfg.offspring >= 2, "algorithm.parents x algorithm.offspring", "at least 2",
                cfg.parents * cfg.offspring)

    @property
    def population_size(self) -> int:
        return self.cfg.parents * self.cfg.offspring

    def init(self, seed: np.random.SeedSequence) -> dict:
        rng = np.random.default_rng(seed)
        population = rng.integers(0, 256, size=(self.population_size, self.num_parameters), dtype=np.uint8)
        return {"population": population, "selected": population[:self.cfg.parents], "told": 0,
                "rng": rng.bit_generator.state, "best_params": None, "best_fitness": -np.inf}

    def ask(self, state: dict) -> tuple[np.ndarray, dict]:
        return decode(state["population"], self.cfg.weight_range), state

    def tell(self, state: dict, fitness: np.ndarray) -> dict:
        fitness = np.asarray(fitness, dtype=np.float64)
        ranked = np.argsort(-fitness, kind="stable")[:self.cfg.parents]
        selected = state["population"][ranked]
        rng = generator(state["rng"])
        children = mutate(np.repeat(selected, self.cfg.offspring, axis=0), rng, self.cfg.mutation_rate)
        if self.cfg.elitism:
            children[0] = selected[0]
        return state | {"population": children, "selected": selected, "told": int(state["told"]) + 1,
                        "rng": rng.bit_generator.state, "best_params": decode(selected[0], self.cfg.weight_range),
                        "best_fitness": float(fitness[ranked[0]])}

    def candidates(self, state: dict) -> np.ndarray:
        return decode(state["selected"], self.cfg.weight_range)

    def describe(self) -> dict:
        return super().describe() | {
            "parents": self.cfg.parents, "offspring": self.cfg.offspring,
            "evaluated_per_generation": self.population_size,
            "genes": f"8-bit, decoded to [-{self.cfg.weight_range}, {self.cfg.weight_range}]",
            "mutation_rate": self.cfg.mutation_rate, "elitism": self.cfg.elitism,
        }
