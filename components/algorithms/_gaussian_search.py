"""What the Gaussian-search strategies (xnes, openai_es) share: a centre in the state, a
PCG64 stream kept as JSON, samples clipped to the genome's range for evaluation."""

from __future__ import annotations

import numpy as np

from farsa.interfaces import Algorithm

from ._bit_genome import generator


class GaussianSearch(Algorithm):
    """Subclasses draw `samples` in ask and update `centre` in tell."""

    def fresh_state(self, seed: np.random.SeedSequence, **extra) -> dict:
        rng = np.random.default_rng(seed)
        return {"centre": np.zeros(self.num_parameters), "told": 0, "rng": rng.bit_generator.state,
                "best_params": None, "best_fitness": -np.inf} | extra

    def draw(self, state: dict, shape: tuple) -> tuple[np.ndarray, dict]:
        """Standard normal draws from the state's stream, and the state advanced past them."""
        rng = generator(state["rng"])
        z = rng.standard_normal(shape)
        return z, state | {"rng": rng.bit_generator.state}

    def clipped(self, x: np.ndarray) -> np.ndarray:
        return np.clip(x, -self.cfg.weight_range, self.cfg.weight_range)

    def best_of(self, points: np.ndarray, fitness: np.ndarray) -> dict:
        best = int(np.argmax(fitness))
        return {"best_params": self.clipped(points[best]), "best_fitness": float(fitness[best])}

    def candidates(self, state: dict) -> np.ndarray:
        """The last generation's best sample and the centre it was drawn around."""
        return np.stack([state["best_params"], self.clipped(state["centre"])])
