"""MAP-Elites (Mouret & Clune 2015) through pyribs: a grid archive over the task's behaviour
descriptors, filled by Gaussian emitters around its elites (what it shares with cma_me:
_ribs_archive.py). Its emitters adapt nothing, so its state is the archive alone."""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.registry import register

from ._ribs_archive import RibsArchive, RibsArchiveConfig, ribs


@dataclasses.dataclass
class MapElitesConfig(RibsArchiveConfig):
    name: str = "map_elites"


@register("algorithm", "map_elites")
class MapElites(RibsArchive):
    Config = MapElitesConfig

    def make_emitters(self, archive, state: dict, seeds: list[int]) -> list:
        _, emitters, _ = ribs()
        return [emitters.GaussianEmitter(archive, sigma=self.cfg.sigma, x0=np.zeros(self.num_parameters),
                                         bounds=self.bounds(), batch_size=self.cfg.batch_size, seed=seed) for seed in seeds]
