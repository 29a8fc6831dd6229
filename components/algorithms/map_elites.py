"""MAP-Elites (Mouret & Clune 2015) through pyribs: a grid archive over the task's behaviour
descriptors (interfaces.WithDescriptors), filled by Gaussian emitters around its elites.

pyribs keeps its archive and its emitters' random streams inside its objects. farsa's state
is arrays instead: the elites (genome, fitness, descriptors, in pyribs's store order) and the
count of generations told. Each ask and tell builds the archive and emitters anew from that
state, seeded from the run's stream by the generation, so a run that stops and resumes builds
the same objects as one that never stopped: bit-identical, with no pyribs object pickled.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.errors import FarsaError
from farsa.interfaces import Algorithm, AlgorithmConfig, QualityDiversity
from farsa.ranges import ranged
from farsa.registry import register


@dataclasses.dataclass
class MapElitesConfig(AlgorithmConfig):
    name: str = "map_elites"
    generations: int = ranged(1000, ge=1, le=10**8)
    cells: int = ranged(10, ge=1, le=10000)  # grid cells along each descriptor
    emitters: int = ranged(2, ge=1, le=1000)  # Gaussian emitters, each asking batch_size genomes
    batch_size: int = ranged(20, ge=1, le=100000)
    sigma: float = ranged(0.5, gt=0, le=1e6)  # the Gaussian's standard deviation around an elite
    candidates: int = ranged(20, ge=1, le=100000)  # the best elites re-tested at the end of a run


def _ribs():
    try:
        from ribs.archives import GridArchive
        from ribs.emitters import GaussianEmitter
        from ribs.schedulers import Scheduler
    except ImportError:  # a declared dependency: an install without it is broken
        raise FarsaError("algorithm=map_elites needs pyribs: pip install -e . (it is a dependency of farsa)") from None
    return GridArchive, GaussianEmitter, Scheduler


@register("algorithm", "map_elites")
class MapElites(Algorithm, QualityDiversity):
    Config = MapElitesConfig

    def init(self, seed: np.random.SeedSequence) -> dict:
        return {"entropy": int(seed.entropy), "told": 0, "space": [], "solutions": np.zeros((0, self.num_parameters)),
                "fitness": np.zeros(0), "descriptors": np.zeros((0, 0)), "best_params": None, "best_fitness": -np.inf}

    def _seed(self, state: dict, stream: int) -> int:
        return int(np.random.SeedSequence([state["entropy"], int(state["told"]), stream]).generate_state(1)[0])

    def _scheduler(self, state: dict, space: list):
        """pyribs's archive (the state's elites, added in their order) and emitters, for this generation."""
        GridArchive, GaussianEmitter, Scheduler = _ribs()
        bound = self.cfg.weight_range
        archive = GridArchive(solution_dim=self.num_parameters, dims=[self.cfg.cells] * len(space),
                              ranges=[(low, high) for _, low, high in space], seed=self._seed(state, 0))
        if len(state["fitness"]):
            archive.add(state["solutions"], state["fitness"], state["descriptors"])
        emitters = [GaussianEmitter(archive, sigma=self.cfg.sigma, x0=np.zeros(self.num_parameters),
                                    bounds=[(-bound, bound)] * self.num_parameters, batch_size=self.cfg.batch_size,
                                    seed=self._seed(state, 1 + k)) for k in range(self.cfg.emitters)]
        return archive, Scheduler(archive, emitters)

    def ask(self, state: dict) -> tuple[np.ndarray, dict]:
        if not state["space"]:  # the first generation: the archive's space is not known yet; random genomes
            rng = np.random.default_rng(self._seed(state, 0))
            bound = self.cfg.weight_range
            return rng.uniform(-bound, bound, (self.cfg.emitters * self.cfg.batch_size, self.num_parameters)), state
        _, scheduler = self._scheduler(state, state["space"])
        return scheduler.ask(), state

    def tell(self, state: dict, fitness: np.ndarray) -> dict:
        raise FarsaError("algorithm=map_elites is told behaviour descriptors too (tell_descriptors)")

    def tell_descriptors(self, state: dict, fitness: np.ndarray, descriptors: np.ndarray, space: list) -> dict:
        fitness = np.asarray(fitness, dtype=np.float64)
        space = [list(s) for s in space]
        if not state["space"]:  # the random first generation fills the empty archive
            asked, _ = self.ask(state)
            archive, _ = self._scheduler(state, space)
            archive.add(asked, fitness, descriptors)
        else:  # the same objects, from the same seeds, as this generation's ask: pyribs tells after its own ask
            archive, scheduler = self._scheduler(state, state["space"])
            asked = scheduler.ask()
            scheduler.tell(fitness, descriptors)
        elites = archive.data(["solution", "objective", "measures"])
        best = int(np.argmax(fitness))
        return state | {"told": int(state["told"]) + 1, "space": space,
                        "solutions": np.asarray(elites["solution"], dtype=np.float64),
                        "fitness": np.asarray(elites["objective"], dtype=np.float64),
                        "descriptors": np.asarray(elites["measures"], dtype=np.float64),
                        "best_params": asked[best], "best_fitness": float(fitness[best])}

    def archive(self, state: dict) -> dict:
        """The filled cells: their elites' fitness and descriptors, and the grid they lie on."""
        return {"names": [name for name, _, _ in state["space"]], "bounds": [[lo, hi] for _, lo, hi in state["space"]],
                "cells": self.cfg.cells, "fitness": np.round(state["fitness"], 6).tolist(),
                "descriptors": np.round(state["descriptors"], 6).tolist()}

    def candidates(self, state: dict) -> np.ndarray:
        order = np.argsort(-state["fitness"], kind="stable")[:self.cfg.candidates]
        return state["solutions"][order] if len(order) else super().candidates(state)

    def logged(self, state: dict) -> dict:
        filled = len(state["fitness"])
        return {"archive_size": filled, "coverage": filled / self.cfg.cells ** max(len(state["space"]), 1),
                "qd_score": float(np.sum(state["fitness"]))}

    def describe(self) -> dict:
        return {"name": self.name, "generations": self.cfg.generations, "cells_per_descriptor": self.cfg.cells,
                "evaluated_per_generation": self.cfg.emitters * self.cfg.batch_size, "sigma": self.cfg.sigma}
