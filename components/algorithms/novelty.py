"""Novelty search (Lehman & Stanley 2011): individuals are selected for behaving unlike the
others, not for their fitness, which a deceptive task's gradient leads astray.

An individual's novelty is its mean distance, in the task's behaviour descriptors (each
scaled to [0, 1] by its bounds), to its `neighbours` nearest among the parents, the children
and the archive of behaviours. Each generation `population` children are bred from the
parents by binary tournaments (the earlier in the kept order wins) and Gaussian mutation;
parents and children together are cut back to `population`: by novelty, or with
`objectives: novelty_fitness` by pymoo's non-dominated sorting and crowding over novelty and
fitness (Mouret 2011's multi-objective novelty). `archive_add` children drawn at random join
the archive each generation (Gomes, Mariano & Christensen 2015: random addition works as
well as a novelty threshold, with nothing to tune).

No maintained library does novelty search over an external evaluation (pyribs, pymoo and
evosax do not), hence this file. State: `parents` with their `parent_fitness`,
`parent_descriptors` (kept order: best first), the asked `children`, the archive
(`archive_genomes`, `archive_fitness`, `archive_descriptors`), `space`, `told`, the PCG64
state `rng`, `best_params` and `best_fitness` (the generation's best child by fitness).
The run log's /farsa/archive is a grid view of all it keeps: each cell's fittest.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.errors import FarsaError
from farsa.grid import best_per_cell, coverage_and_qd_score
from farsa.interfaces import Algorithm, AlgorithmConfig, QualityDiversity
from farsa.ranges import ranged
from farsa.registry import register

from ._bit_genome import generator

OBJECTIVES = ("novelty", "novelty_fitness")


@dataclasses.dataclass
class NoveltyConfig(AlgorithmConfig):
    name: str = "novelty"
    generations: int = ranged(1000, ge=1, le=10**8)
    population: int = ranged(40, ge=2, le=100000)  # parents, and children per generation
    neighbours: int = ranged(15, ge=1, le=10000)  # novelty: mean distance to this many nearest behaviours
    archive_add: int = ranged(4, ge=0, le=100000)  # children added to the archive of behaviours each generation
    sigma: float = ranged(0.5, gt=0, le=1e6)  # Gaussian mutation's standard deviation, per gene
    objectives: str = "novelty"  # novelty | novelty_fitness (both, Pareto-ranked)
    cells: int = ranged(10, ge=1, le=10000)  # the grid (cells per descriptor) of the logged archive view and its coverage
    candidates: int = ranged(20, ge=1, le=100000)  # the fittest kept individuals re-tested at the end of a run


@register("algorithm", "novelty")
class Novelty(Algorithm, QualityDiversity):
    Config = NoveltyConfig

    @staticmethod
    def validate(cfg) -> None:
        if cfg.objectives not in OBJECTIVES:
            raise FarsaError(f"algorithm.objectives={cfg.objectives}: give one of {', '.join(OBJECTIVES)}")

    def init(self, seed: np.random.SeedSequence) -> dict:
        rng = np.random.default_rng(seed)
        bound, n = self.cfg.weight_range, self.num_parameters
        return {"parents": np.zeros((0, n)), "parent_fitness": np.zeros(0), "parent_descriptors": np.zeros((0, 0)),
                "children": rng.uniform(-bound, bound, (self.cfg.population, n)), "archive_genomes": np.zeros((0, n)),
                "archive_fitness": np.zeros(0), "archive_descriptors": np.zeros((0, 0)), "space": [], "told": 0,
                "rng": rng.bit_generator.state, "best_params": None, "best_fitness": -np.inf}

    def ask(self, state: dict) -> tuple[np.ndarray, dict]:
        if not len(state["parents"]):  # the first generation: the uniform children drawn at init
            return state["children"], state
        rng = generator(state["rng"])
        n = self.cfg.population
        winners = rng.integers(0, len(state["parents"]), size=(n, 2)).min(axis=1)  # kept order: the lower index wins
        children = state["parents"][winners] + self.cfg.sigma * rng.standard_normal((n, self.num_parameters))
        children = np.clip(children, -self.cfg.weight_range, self.cfg.weight_range)
        return children, state | {"children": children, "rng": rng.bit_generator.state}

    def tell(self, state: dict, fitness: np.ndarray) -> dict:
        raise FarsaError("algorithm=novelty is told behaviour descriptors too (tell_descriptors)")

    def novelty(self, points: np.ndarray, others: np.ndarray, space: list) -> np.ndarray:
        """Each point's mean scaled distance to its nearest `neighbours` among `others` (points
        first in others: each is left out of its own neighbours)."""
        scale = np.array([high - low for _, low, high in space], dtype=np.float64)
        gaps = np.linalg.norm((points[:, None, :] - others[None, :, :]) / scale, axis=-1)
        gaps[np.arange(len(points)), np.arange(len(points))] = np.inf
        k = min(self.cfg.neighbours, len(others) - 1)
        if k < 1:
            return np.zeros(len(points))
        return np.sort(gaps, axis=1)[:, :k].mean(axis=1)

    def tell_descriptors(self, state: dict, fitness: np.ndarray, descriptors: np.ndarray, space: list) -> dict:
        fitness, descriptors = np.asarray(fitness, dtype=np.float64), np.asarray(descriptors, dtype=np.float64)
        space = [list(s) for s in space]
        rng = generator(state["rng"])
        first = not len(state["parents"])
        genomes = state["children"] if first else np.concatenate([state["parents"], state["children"]])
        pool_fitness = fitness if first else np.concatenate([state["parent_fitness"], fitness])
        pool_descriptors = descriptors if first else np.concatenate([state["parent_descriptors"], descriptors])
        archived = state["archive_descriptors"].reshape(-1, descriptors.shape[1])
        novelty = self.novelty(pool_descriptors, np.concatenate([pool_descriptors, archived]), space)
        kept = self._survivors(novelty, pool_fitness, rng)
        added = rng.choice(len(fitness), size=min(self.cfg.archive_add, len(fitness)), replace=False)
        best = int(np.argmax(fitness))
        return state | {"parents": genomes[kept], "parent_fitness": pool_fitness[kept], "parent_descriptors": pool_descriptors[kept],
                        "archive_genomes": np.concatenate([state["archive_genomes"], state["children"][added]]),
                        "archive_fitness": np.concatenate([state["archive_fitness"], fitness[added]]),
                        "archive_descriptors": np.concatenate([archived, descriptors[added]]),
                        "space": space, "told": int(state["told"]) + 1, "rng": rng.bit_generator.state,
                        "best_params": state["children"][best], "best_fitness": float(fitness[best])}

    def _survivors(self, novelty: np.ndarray, fitness: np.ndarray, rng) -> np.ndarray:
        """The pool's indices kept as parents, best first: by novelty, or Pareto rank then crowding."""
        n = self.cfg.population
        if self.cfg.objectives == "novelty":
            return np.argsort(-novelty, kind="stable")[:n]
        from pymoo.core.population import Population
        from pymoo.core.problem import Problem
        from pymoo.operators.survival.rank_and_crowding import RankAndCrowding

        pool = Population.new(F=-np.stack([novelty, fitness], axis=1), index=np.arange(len(novelty)))  # pymoo minimises
        survived = RankAndCrowding().do(Problem(n_var=1, n_obj=2), pool, n_survive=n, random_state=rng)
        order = np.lexsort((-survived.get("crowding"), survived.get("rank")))
        return survived.get("index")[order].astype(np.int64)

    def _kept(self, state: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Everything it keeps (the archive and the parents): genomes, fitness, descriptors."""
        dims = len(state["space"])
        return (np.concatenate([state["archive_genomes"], state["parents"]]),
                np.concatenate([state["archive_fitness"], state["parent_fitness"]]),
                np.concatenate([state["archive_descriptors"].reshape(-1, dims), state["parent_descriptors"].reshape(-1, dims)]))

    def _view(self, state: dict, fitness: np.ndarray, descriptors: np.ndarray) -> np.ndarray:
        """Each filled grid cell's fittest of what it keeps."""
        return best_per_cell(descriptors, fitness, [s[1:] for s in state["space"]], self.cfg.cells)

    def archive(self, state: dict) -> dict:
        """A grid over the descriptors, each filled cell's fittest of the archive and the parents."""
        _, fitness, descriptors = self._kept(state)
        shown = self._view(state, fitness, descriptors)
        return {"names": [name for name, _, _ in state["space"]], "bounds": [[lo, hi] for _, lo, hi in state["space"]],
                "cells": self.cfg.cells, "fitness": np.round(fitness[shown], 6).tolist(),
                "descriptors": np.round(descriptors[shown], 6).tolist()}

    def elites(self, state: dict) -> np.ndarray:
        genomes, fitness, descriptors = self._kept(state)
        return genomes[self._view(state, fitness, descriptors)]

    def candidates(self, state: dict) -> np.ndarray:
        genomes, fitness, _ = self._kept(state)
        return genomes[np.argsort(-fitness, kind="stable")[:self.cfg.candidates]] if len(fitness) else super().candidates(state)

    def logged(self, state: dict) -> dict:
        _, fitness, descriptors = self._kept(state)
        coverage, qd_score = coverage_and_qd_score(descriptors, fitness, [s[1:] for s in state["space"]], self.cfg.cells)
        return {"archive_size": int(len(state["archive_fitness"])), "coverage": coverage, "qd_score": qd_score}

    def describe(self) -> dict:
        return super().describe() | {"population": self.cfg.population, "objectives": self.cfg.objectives,
                                     "novelty": f"mean distance to the {self.cfg.neighbours} nearest behaviours",
                                     "archive": f"{self.cfg.archive_add} random children a generation",
                                     "mutation": f"Gaussian, sigma {self.cfg.sigma}"}
