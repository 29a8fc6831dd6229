"""The ask/tell interface every adaptive algorithm implements.

ask() gives the parameter vectors to evaluate this generation, (P, n) in [-range, range];
tell() takes their fitness (higher is better). Bit genomes and real genomes go through
the same loop: an algorithm decodes its own genotype in ask().
"""

from __future__ import annotations

import abc
import dataclasses

import numpy as np

from .component import Component, ComponentConfig
from .errors import require


@dataclasses.dataclass
class AlgorithmConfig(ComponentConfig):
    generations: int = 1000
    weight_range: float = 5.0  # parameters lie in [-weight_range, weight_range]


class Algorithm(Component, abc.ABC):
    def __init__(self, cfg, num_parameters: int, seed: np.random.SeedSequence):
        super().__init__(cfg)
        self.num_parameters = num_parameters
        self.seed = seed
        self.best_params: np.ndarray | None = None  # best individual of the last generation
        self.best_fitness = -np.inf

    @staticmethod
    def validate(cfg) -> None:
        """Raise a FarsaError for settings out of range (called at compile time)."""
        require(cfg.generations >= 1, "algorithm.generations", "at least 1", cfg.generations)
        require(cfg.weight_range > 0, "algorithm.weight_range", "positive", cfg.weight_range)

    @abc.abstractmethod
    def ask(self) -> np.ndarray:
        """(P, n) parameters to evaluate."""

    @abc.abstractmethod
    def tell(self, fitness: np.ndarray) -> None:
        """Fitness (P,) of what ask() gave."""

    @abc.abstractmethod
    def state(self) -> tuple[dict[str, np.ndarray], dict]:
        """Everything needed to continue bit for bit: arrays, and JSON-able values."""

    @abc.abstractmethod
    def restore(self, arrays: dict[str, np.ndarray], meta: dict) -> None:
        """Continue from what state() returned (in a fresh instance with the same seed)."""

    def describe(self) -> dict:
        return {"name": self.name, "generations": self.cfg.generations}
