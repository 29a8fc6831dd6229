"""FARSA's steady-state GA (Massera et al. 2014, section 4.1), as FARSA2's Evoga runs it
(`evolveSteadyState` in S-A-L-S-A/salsa, core/experiments/evorobot/src/evoga.cpp).

Genes are 8-bit integers decoded as w = range - (g / 255) * 2 * range. Each generation
every parent makes one offspring by flipping each bit with the generation's mutation
rate; parents and offspring are all evaluated. With `average_parent_fitness` (Evoga's
averageIndividualFitnessOverGenerations, on by default) a parent's fitness is the mean of
all its evaluations so far, the count carried with it; off, its new score replaces the old.
The best `parents` of the union survive, offspring winning ties (Evoga keeps a parent only
when it is strictly better). The rate starts at `initial_mutation_rate` and falls by
`mutation_decay` per generation to `mutation_rate`.

Evoga's single-thread branch evaluates every offspring with offspring 0's genome (it calls
getGenes(popSize) for each); its multi-thread branch evaluates each one, and so does this.

State: `parents` (uint8), `fitness_sum` and `evaluations` (a parent's lifetime record),
`told` (generations told so far, which sets the mutation rate), `offspring` (between ask and tell), the PCG64
state `rng`, and `best_params`, `best_fitness` (the parent with the best fitness after
replacement, as Evoga saves it).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.interfaces import Algorithm, AlgorithmConfig
from farsa.registry import register

from ._bit_genome import decode, generator, mutate
from farsa.ranges import ranged


@dataclasses.dataclass
class SteadyStateConfig(AlgorithmConfig):
    name: str = "steady_state"
    generations: int = ranged(5000, ge=1, le=10**8)  # how many generations a run evolves
    parents: int = ranged(20, ge=1, le=10000)  # kept each generation, each making one offspring
    mutation_rate: float = ranged(0.05, ge=0, le=1)  # per bit, once the schedule has decayed to it
    initial_mutation_rate: float = ranged(0.5, ge=0, le=1)  # FARSA's: the first generation flips half the bits
    mutation_decay: float = ranged(0.01, ge=0, le=1)  # per generation: 0.05 from generation 45
    average_parent_fitness: bool = True  # a parent's fitness: the mean of all its evaluations (Evoga's default); false: its last


@register("algorithm", "steady_state")
class SteadyStateGA(Algorithm):
    Config = SteadyStateConfig

    @staticmethod
    def validate(cfg) -> None:
        Algorithm.validate(cfg)

    def init(self, seed: np.random.SeedSequence) -> dict:
        rng = np.random.default_rng(seed)
        parents = rng.integers(0, 256, size=(self.cfg.parents, self.num_parameters), dtype=np.uint8)
        return {"parents": parents, "fitness_sum": np.zeros(self.cfg.parents), "evaluations": np.zeros(self.cfg.parents, np.int64),
                "told": 0, "rng": rng.bit_generator.state, "best_params": None, "best_fitness": -np.inf}

    def decode(self, genes: np.ndarray) -> np.ndarray:
        return decode(genes, self.cfg.weight_range)

    def ask(self, state: dict) -> tuple[np.ndarray, dict]:
        rng = generator(state["rng"])
        offspring = mutate(state["parents"], rng, self.mutation_rate(int(state["told"])))
        return self.decode(np.concatenate([state["parents"], offspring])), state | {"offspring": offspring,
                                                                                   "rng": rng.bit_generator.state}

    def tell(self, state: dict, fitness: np.ndarray) -> dict:
        fitness = np.asarray(fitness, dtype=np.float64)
        n = self.cfg.parents
        if self.cfg.average_parent_fitness:
            sums = np.concatenate([state["fitness_sum"] + fitness[:n], fitness[n:]])
            counts = np.concatenate([state["evaluations"] + 1, np.ones(n, np.int64)])
        else:
            sums, counts = fitness, np.ones(2 * n, np.int64)
        mean = sums / counts
        # offspring first, then a stable sort: on equal fitness the offspring survives
        union = np.concatenate([n + np.arange(n), np.arange(n)])
        keep = union[np.argsort(-mean[union], kind="stable")[:n]]
        genes = np.concatenate([state["parents"], state["offspring"]])[keep]
        told = {k: v for k, v in state.items() if k != "offspring"}
        return told | {"parents": genes, "fitness_sum": sums[keep], "evaluations": counts[keep], "told": int(state["told"]) + 1,
                       "best_params": self.decode(genes[0]), "best_fitness": float(mean[keep[0]])}

    def mutation_rate(self, generation: int) -> float:
        """Evoga's schedule, without its float drift (it subtracts the decay once per generation)."""
        return max(self.cfg.mutation_rate, self.cfg.initial_mutation_rate - self.cfg.mutation_decay * generation)

    def logged(self, state: dict) -> dict:
        """The rate the generation just told was bred with, and the best parent's evaluation count."""
        return {"mutation_rate": round(self.mutation_rate(int(state["told"]) - 1), 6),
                "best_parent_evaluations": int(state["evaluations"][0])}

    def candidates(self, state: dict) -> np.ndarray:
        return self.decode(state["parents"])

    def describe(self) -> dict:
        return super().describe() | {
            "parents": self.cfg.parents,
            "offspring": self.cfg.parents,
            "evaluated_per_generation": 2 * self.cfg.parents,
            "genes": f"8-bit, decoded to [-{self.cfg.weight_range}, {self.cfg.weight_range}]",
            "mutation_rate": (f"{self.cfg.initial_mutation_rate} falling by {self.cfg.mutation_decay} per generation "
                              f"to {self.cfg.mutation_rate}"),
            "parent_fitness": "mean over its lifetime" if self.cfg.average_parent_fitness else "its last evaluation",
        }
