"""What the pyribs algorithms (map_elites, cma_me) share: a grid archive over the task's
behaviour descriptors (interfaces.WithDescriptors), filled by emitters around its elites.

pyribs keeps its archive, its emitters and their random streams inside its objects. farsa's
state is arrays instead: the elites (genome, fitness, descriptors, in pyribs's store order),
whatever the emitters adapt (`emitter_state`), and the count of generations told. Each ask
and tell builds the archive and emitters anew from that state, seeded from the run's stream
by the generation, so a run that stops and resumes builds the same objects as one that never
stopped: bit-identical, with no pyribs object pickled. The first generation is drawn
uniformly (the descriptors' bounds come with its tell) and fills the empty archive.
"""

from __future__ import annotations

import abc
import dataclasses

import numpy as np

from farsa.errors import FarsaError
from farsa.interfaces import Algorithm, AlgorithmConfig, QualityDiversity
from farsa.ranges import ranged


@dataclasses.dataclass
class RibsArchiveConfig(AlgorithmConfig):
    generations: int = ranged(1000, ge=1, le=10**8)
    cells: int = ranged(10, ge=1, le=10000)  # grid cells along each descriptor
    emitters: int = ranged(2, ge=1, le=1000)  # each asks batch_size genomes a generation
    batch_size: int = ranged(20, ge=1, le=100000)
    sigma: float = ranged(0.5, gt=0, le=1e6)  # the emitters' (initial) standard deviation
    candidates: int = ranged(20, ge=1, le=100000)  # the best elites re-tested at the end of a run


def ribs():
    """pyribs's modules; an install without them is broken (ribs is a dependency of farsa)."""
    try:
        from ribs import archives, emitters, schedulers
    except ImportError:
        raise FarsaError("the quality-diversity algorithms need pyribs: pip install -e . (it is a dependency of farsa)") from None
    return archives, emitters, schedulers


class RibsArchive(Algorithm, QualityDiversity):
    """Subclasses make the emitters (`make_emitters`) and keep what they adapt (`emitter_state`)."""

    @abc.abstractmethod
    def make_emitters(self, archive, state: dict, seeds: list[int]) -> list:
        """This generation's pyribs emitters on `archive`, their adapted state restored from `state`."""

    def emitter_state(self, emitters: list) -> dict:
        """The arrays the emitters adapted (after a tell), to keep in the state; none by default."""
        return {}

    def init(self, seed: np.random.SeedSequence) -> dict:
        return {"entropy": int(seed.entropy), "told": 0, "space": [], "solutions": np.zeros((0, self.num_parameters)),
                "fitness": np.zeros(0), "descriptors": np.zeros((0, 0)), "best_params": None, "best_fitness": -np.inf}

    def _seed(self, state: dict, stream: int) -> int:
        return int(np.random.SeedSequence([state["entropy"], int(state["told"]), stream]).generate_state(1)[0])

    def bounds(self) -> list[tuple[float, float]]:
        return [(-self.cfg.weight_range, self.cfg.weight_range)] * self.num_parameters

    def _scheduler(self, state: dict, space: list):
        """pyribs's archive (the state's elites, added in their order) and scheduler, for this generation."""
        archives, _, schedulers = ribs()
        archive = archives.GridArchive(solution_dim=self.num_parameters, dims=[self.cfg.cells] * len(space),
                                       ranges=[(low, high) for _, low, high in space], seed=self._seed(state, 0))
        if len(state["fitness"]):
            archive.add(state["solutions"], state["fitness"], state["descriptors"])
        emitters = self.make_emitters(archive, state, [self._seed(state, 1 + k) for k in range(self.cfg.emitters)])
        return archive, schedulers.Scheduler(archive, emitters), emitters

    def ask(self, state: dict) -> tuple[np.ndarray, dict]:
        if not state["space"]:  # the first generation: the archive's space is not known yet; uniform genomes
            rng = np.random.default_rng(self._seed(state, 0))
            bound = self.cfg.weight_range
            return rng.uniform(-bound, bound, (self.cfg.emitters * self.cfg.batch_size, self.num_parameters)), state
        _, scheduler, _ = self._scheduler(state, state["space"])
        return self._asked(scheduler), state

    def _asked(self, scheduler) -> np.ndarray:
        """The scheduler's asked genomes, clipped in place to the genome's range: what is evaluated is
        what the archive gets. An emitter adapts with its own unclipped samples (cma_me's CMA-ES,
        unbounded: pyribs's resampling to bounds stalls near them)."""
        asked = scheduler.ask()
        np.clip(asked, -self.cfg.weight_range, self.cfg.weight_range, out=asked)
        return asked.copy()

    def tell(self, state: dict, fitness: np.ndarray) -> dict:
        raise FarsaError(f"algorithm={self.name} is told behaviour descriptors too (tell_descriptors)")

    def tell_descriptors(self, state: dict, fitness: np.ndarray, descriptors: np.ndarray, space: list) -> dict:
        fitness = np.asarray(fitness, dtype=np.float64)
        space = [list(s) for s in space]
        adapted = {}
        if not state["space"]:  # the uniform first generation fills the empty archive
            asked, _ = self.ask(state)
            archive, _, _ = self._scheduler(state, space)
            archive.add(asked, fitness, descriptors)
        else:  # the same objects, from the same seeds, as this generation's ask: pyribs tells after its own ask
            archive, scheduler, emitters = self._scheduler(state, state["space"])
            asked = self._asked(scheduler)
            scheduler.tell(fitness, descriptors)
            adapted = self.emitter_state(emitters)
        elites = archive.data(["solution", "objective", "measures"])
        best = int(np.argmax(fitness))
        return state | adapted | {"told": int(state["told"]) + 1, "space": space,
                                  "solutions": np.asarray(elites["solution"], dtype=np.float64),
                                  "fitness": np.asarray(elites["objective"], dtype=np.float64),
                                  "descriptors": np.asarray(elites["measures"], dtype=np.float64),
                                  "best_params": asked[best], "best_fitness": float(fitness[best])}

    def archive(self, state: dict) -> dict:
        """The filled cells: their elites' fitness and descriptors, and the grid they lie on."""
        return {"names": [name for name, _, _ in state["space"]], "bounds": [[lo, hi] for _, lo, hi in state["space"]],
                "cells": self.cfg.cells, "fitness": np.round(state["fitness"], 6).tolist(),
                "descriptors": np.round(state["descriptors"], 6).tolist()}

    def elites(self, state: dict) -> np.ndarray:
        return state["solutions"]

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
