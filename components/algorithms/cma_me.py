"""CMA-ME (Fontaine, Togelius, Nikolaidis & Hoover 2020) through pyribs: the grid archive of
map_elites, filled by improvement emitters, each a CMA-ES (pyribs's cma_es) whose solutions
are ranked by what they did to the archive: new cells first, then the largest improvements.
An emitter restarts from a random elite when none of its batch entered the archive.

Each emitter's CMA-ES state (mean, step size, paths, covariance with its lazily updated
eigendecomposition, evaluation and restart counts) is kept as stacked arrays, `es_*`,
and set back on pyribs's objects each generation (_ribs_archive.py says why)."""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.errors import FarsaError
from farsa.ranges import ranged
from farsa.registry import register

from ._ribs_archive import RibsArchive, RibsArchiveConfig, ribs

# where each kept field lives on a pyribs EvolutionStrategyEmitter: the emitter, its CMA-ES, or its covariance
ES_FIELDS = {"restarts": ("emitter", "_restarts"), "itrs": ("emitter", "_itrs"),
             "mean": ("opt", "mean"), "sigma": ("opt", "sigma"), "pc": ("opt", "pc"), "ps": ("opt", "ps"),
             "current_eval": ("opt", "current_eval"),
             "cov": ("cov", "cov"), "eigenbasis": ("cov", "eigenbasis"), "eigenvalues": ("cov", "eigenvalues"),
             "invsqrt": ("cov", "invsqrt"), "condition_number": ("cov", "condition_number"),
             "updated_eval": ("cov", "updated_eval")}


@dataclasses.dataclass
class CmaMeConfig(RibsArchiveConfig):
    name: str = "cma_me"
    sigma: float = ranged(1.5, gt=0, le=1e6)  # each CMA-ES's initial step size


def _holders(emitter) -> dict:
    try:
        return {"emitter": emitter, "opt": emitter._opt, "cov": emitter._opt.cov}
    except AttributeError:
        import ribs
        raise FarsaError(f"algorithm=cma_me keeps pyribs's CMA-ES state as arrays; pyribs {ribs.__version__} lays it out "
                         "differently: install the pyribs release pyproject.toml names") from None


@register("algorithm", "cma_me")
class CmaMe(RibsArchive):
    Config = CmaMeConfig

    def make_emitters(self, archive, state: dict, seeds: list[int]) -> list:
        _, emitters, _ = ribs()
        made = [emitters.EvolutionStrategyEmitter(archive, x0=np.zeros(self.num_parameters), sigma0=self.cfg.sigma,
                                                  ranker="2imp", es="cma_es", selection_rule="filter",
                                                  restart_rule="no_improvement", bounds=None,
                                                  batch_size=self.cfg.batch_size, seed=seed) for seed in seeds]
        if "es_mean" in state:  # adapted by earlier generations: set back on the fresh emitters
            for k, emitter in enumerate(made):
                holders = _holders(emitter)
                for field, (holder, attribute) in ES_FIELDS.items():
                    value = state[f"es_{field}"][k]
                    setattr(holders[holder], attribute, value.copy() if value.ndim else value.item())
        return made

    def emitter_state(self, emitters: list) -> dict:
        kept = {}
        for field, (holder, attribute) in ES_FIELDS.items():
            kept[f"es_{field}"] = np.stack([np.asarray(getattr(_holders(e)[holder], attribute)) for e in emitters])
        return kept

    def logged(self, state: dict) -> dict:
        """The archive's figures, the emitters' restarts so far and their mean step size."""
        adapted = "es_restarts" in state  # not before the first generation the emitters ask
        return super().logged(state) | {"restarts": int(state["es_restarts"].sum()) if adapted else 0,
                                        "sigma": round(float(state["es_sigma"].mean()), 6) if adapted else self.cfg.sigma}

    def describe(self) -> dict:
        return super().describe() | {"emitters": f"{self.cfg.emitters} CMA-ES improvement emitters (pyribs cma_es, 2imp ranker)"}
