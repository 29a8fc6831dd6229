"""CMA-ES (Hansen & Ostermeier 2001) through pycma, on real genomes in [-range, range].

The best individual is the best sample of a generation, not the distribution mean: on
the reach task the mean post-evaluates far worse than the samples.

State: pycma's evolving state (`es`, exported by _pycma_state: mean, step size, paths,
covariance, counters, NumPy's global random state), the asked `samples` between ask and
tell, and `best_params`, `best_fitness`. The live pycma object stays inside this
component; a state that is not the one it last produced (a resume) is loaded into a fresh one.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np

from farsa.interfaces import Algorithm, AlgorithmConfig
from farsa.registry import register

from farsa.ranges import ranged

from . import _pycma_state


def _cma():
    """pycma, imported on first use: it pulls in scipy.stats and matplotlib (4 s of every farsa start)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pycma warns that matplotlib is absent; plots are not ours
        import cma
    return cma


@dataclasses.dataclass
class CmaesConfig(AlgorithmConfig):
    name: str = "cmaes"
    population: int = ranged(40, ge=2, le=100000)
    sigma0: float = ranged(1.0, gt=0, le=1e6)
    diagonal: bool = False  # separable CMA-ES (Ros & Hansen 2008): pycma's CMA_diagonal, a diagonal covariance


@register("algorithm", "cmaes")
class Cmaes(Algorithm):
    Config = CmaesConfig

    @staticmethod
    def validate(cfg) -> None:
        Algorithm.validate(cfg)

    def __init__(self, cfg, num_parameters):
        super().__init__(cfg, num_parameters)
        self._live = None  # (pycma strategy, the state it stands for)

    def _fresh(self, cma_seed: int):
        r = self.cfg.weight_range
        return _cma().CMAEvolutionStrategy(np.zeros(self.num_parameters), self.cfg.sigma0,
                                        {"popsize": self.cfg.population, "bounds": [-r, r], "seed": cma_seed, "verbose": -9,
                                         "CMA_diagonal": bool(self.cfg.diagonal)})

    def _snapshot(self, es, state: dict) -> dict:
        """The state after a tell: pycma's, exported."""
        new = state | {"es": _pycma_state.export(es), "np_random": _pycma_state.global_random_state()}
        self._live = (es, new)
        return new

    def _restored(self, state: dict):
        es = self._fresh(state["cma_seed"])
        _pycma_state.load(es, state["es"])
        if es.countiter > 0:  # the wall-clock timer pycma starts at its first ask (not state)
            es.timer = _cma().utilities.utils.ElapsedWCTime()
        _pycma_state.set_global_random_state(state["np_random"])
        return es

    def init(self, seed: np.random.SeedSequence) -> dict:
        cma_seed = int(seed.generate_state(1)[0] % (2**31 - 2)) + 1  # pycma: 0 means "from the clock"
        es = self._fresh(cma_seed)
        return self._snapshot(es, {"cma_seed": cma_seed, "best_params": None, "best_fitness": -np.inf})

    def ask(self, state: dict) -> tuple[np.ndarray, dict]:
        live = self._live is not None and self._live[1] is state
        es = self._live[0] if live else self._restored(state)
        if live:  # NumPy's global stream is pycma's: continue it from the state, whatever ran since
            _pycma_state.set_global_random_state(state["np_random"])
        samples = np.array(es.ask())
        asked = state | {"samples": samples}  # pycma's part stays as before the ask: it draws the samples again
        self._live = (es, asked)
        return np.clip(samples, -self.cfg.weight_range, self.cfg.weight_range), asked

    def tell(self, state: dict, fitness: np.ndarray) -> dict:
        if self._live is not None and self._live[1] is state:
            es = self._live[0]
        else:
            es = self._restored(state)
            np.testing.assert_array_equal(np.array(es.ask()), state["samples"], err_msg="pycma drew other samples")
        fitness = np.asarray(fitness, dtype=float)
        samples = state["samples"]
        es.tell(list(samples), list(-fitness))  # pycma minimises
        best = int(np.argmax(fitness))
        told = {k: v for k, v in state.items() if k != "samples"}
        return self._snapshot(es, told | {"best_params": np.clip(samples[best], -self.cfg.weight_range, self.cfg.weight_range),
                                          "best_fitness": float(fitness[best])})

    def describe(self) -> dict:
        return super().describe() | {"population": self.cfg.population, "sigma0": self.cfg.sigma0,
                                     "covariance": "diagonal (separable)" if self.cfg.diagonal else "full",
                                     "genes": f"real, bounded to [-{self.cfg.weight_range}, {self.cfg.weight_range}]"}
