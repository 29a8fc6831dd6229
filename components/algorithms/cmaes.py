"""CMA-ES (Hansen & Ostermeier 2001) through pycma, on real genomes in [-range, range].

The best individual is the best sample of a generation, not the distribution mean: on
the reach task the mean post-evaluates far worse than the samples.

pycma's state is only picklable, and checkpoints never hold pickles; pycma is
deterministic for a seed, so the checkpoint keeps every generation's fitness and a
resume replays ask/tell with them (milliseconds per generation, no evaluation).
"""

from __future__ import annotations

import dataclasses

import warnings

import numpy as np

with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # pycma warns that matplotlib is absent; plots are not ours
    import cma

from farsa.algorithm import Algorithm, AlgorithmConfig
from farsa.errors import require
from farsa.registry import register


@dataclasses.dataclass
class CmaesConfig(AlgorithmConfig):
    name: str = "cmaes"
    population: int = 40
    sigma0: float = 1.0


@register("algorithm", "cmaes")
class Cmaes(Algorithm):
    Config = CmaesConfig

    @staticmethod
    def validate(cfg) -> None:
        Algorithm.validate(cfg)
        require(cfg.population >= 2, "algorithm.population", "at least 2", cfg.population)
        require(cfg.sigma0 > 0, "algorithm.sigma0", "positive", cfg.sigma0)

    def __init__(self, cfg, num_parameters, seed):
        super().__init__(cfg, num_parameters, seed)
        r = cfg.weight_range
        cma_seed = int(seed.generate_state(1)[0] % (2**31 - 2)) + 1  # pycma: 0 means "from the clock"
        self.es = cma.CMAEvolutionStrategy(
            np.zeros(num_parameters),
            cfg.sigma0,
            {"popsize": cfg.population, "bounds": [-r, r], "seed": cma_seed, "verbose": -9},
        )
        self.samples = None
        self.fitness_history: list[np.ndarray] = []

    def ask(self) -> np.ndarray:
        self.samples = np.array(self.es.ask())
        return np.clip(self.samples, -self.cfg.weight_range, self.cfg.weight_range)

    def tell(self, fitness) -> None:
        fitness = np.asarray(fitness, dtype=float)
        self.fitness_history.append(fitness.copy())
        self.es.tell(list(self.samples), list(-fitness))  # pycma minimises
        best = int(np.argmax(fitness))
        self.best_params = np.clip(self.samples[best], -self.cfg.weight_range, self.cfg.weight_range)
        self.best_fitness = float(fitness[best])

    def state(self):
        return {"fitness_history": np.array(self.fitness_history)}, {}

    def restore(self, arrays, meta) -> None:
        for fitness in arrays["fitness_history"]:
            self.ask()
            self.tell(fitness)

    def describe(self) -> dict:
        return super().describe() | {"population": self.cfg.population, "sigma0": self.cfg.sigma0,
                                     "genes": f"real, bounded to [-{self.cfg.weight_range}, {self.cfg.weight_range}]"}
