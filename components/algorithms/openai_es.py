"""OpenAI-ES (Salimans, Ho, Chen, Sidor & Sutskever 2017) as evorobotpy2 runs it
(snolfi/evorobotpy2, bin/openaies.py), the default algorithm of FARSA's Python successor.

Each generation draws `samples` directions eps ~ N(0, I) and evaluates the mirrored pairs
centre +- noise_std * eps (interleaved: +eps_0, -eps_0, +eps_1, ...). Fitness becomes
centred ranks in [-0.5, 0.5]; a pair's weight is the difference of its two ranks, the
gradient sum(weight * eps) / (2 * samples). With `weight_decay` the centre is pulled to 0
by weight_decay * centre (evorobotpy2's wdecay=1 uses 0.005). Adam (beta1 0.9, beta2
0.999, eps 1e-8, bias-corrected step size) moves the centre. evorobotpy2 post-evaluates
the best sample of each generation; here that is the run's end-of-run selection, which
re-tests each generation's champion (`best_params`, the best sample) and the final centre.

State: `centre`, Adam's `m` and `v`, the asked `eps` between ask and tell, `told` (Adam's
step count), the PCG64 state `rng`, and `best_params`, `best_fitness`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from farsa.interfaces import AlgorithmConfig
from farsa.registry import register

from ._gaussian_search import GaussianSearch
from farsa.ranges import ranged

BETA1, BETA2, ADAM_EPSILON = 0.9, 0.999, 1e-8


@dataclasses.dataclass
class OpenaiEsConfig(AlgorithmConfig):
    name: str = "openai_es"
    generations: int = ranged(1000, ge=1, le=10**8)
    samples: int = ranged(20, ge=1, le=100000)  # mirrored pairs: 2 x samples evaluations per generation (evorobotpy2's sampleSize)
    noise_std: float = ranged(0.02, gt=0, le=1e6)
    step_size: float = ranged(0.01, gt=0, le=1e6)  # Adam's
    weight_decay: float = ranged(0.0, ge=0, le=1e6)


def centred_ranks(fitness: np.ndarray) -> np.ndarray:
    ranks = np.empty(len(fitness))
    ranks[np.argsort(fitness, kind="stable")] = np.arange(len(fitness))
    return ranks / (len(fitness) - 1) - 0.5


@register("algorithm", "openai_es")
class OpenaiEs(GaussianSearch):
    Config = OpenaiEsConfig

    @staticmethod
    def validate(cfg) -> None:
        GaussianSearch.validate(cfg)

    def init(self, seed: np.random.SeedSequence) -> dict:
        n = self.num_parameters
        return self.fresh_state(seed, m=np.zeros(n), v=np.zeros(n))

    def points(self, state: dict) -> np.ndarray:
        """The mirrored samples around the centre, interleaved."""
        eps = state["eps"]
        steps = np.stack([eps, -eps], axis=1).reshape(-1, self.num_parameters)
        return state["centre"] + self.cfg.noise_std * steps

    def ask(self, state: dict) -> tuple[np.ndarray, dict]:
        eps, state = self.draw(state, (self.cfg.samples, self.num_parameters))
        asked = state | {"eps": eps}
        return self.clipped(self.points(asked)), asked

    def tell(self, state: dict, fitness: np.ndarray) -> dict:
        fitness = np.asarray(fitness, dtype=np.float64)
        ranks = centred_ranks(fitness)
        weights = ranks[0::2] - ranks[1::2]
        gradient = weights @ state["eps"] / len(fitness)
        ascent = -gradient + self.cfg.weight_decay * state["centre"]  # Adam minimises
        t = int(state["told"]) + 1
        m = BETA1 * state["m"] + (1 - BETA1) * ascent
        v = BETA2 * state["v"] + (1 - BETA2) * ascent * ascent
        a = self.cfg.step_size * math.sqrt(1 - BETA2 ** t) / (1 - BETA1 ** t)
        best = self.best_of(self.points(state), fitness)
        told = {k: val for k, val in state.items() if k != "eps"}
        return told | best | {"centre": state["centre"] - a * m / (np.sqrt(v) + ADAM_EPSILON), "m": m, "v": v, "told": t}

    def logged(self, state: dict) -> dict:
        return {"centre_mean_abs": round(float(np.abs(state["centre"]).mean()), 6)}

    def describe(self) -> dict:
        return super().describe() | {"evaluated_per_generation": 2 * self.cfg.samples, "noise_std": self.cfg.noise_std,
                                     "step_size": self.cfg.step_size, "weight_decay": self.cfg.weight_decay,
                                     "genes": f"real, clipped to [-{self.cfg.weight_range}, {self.cfg.weight_range}]"}
