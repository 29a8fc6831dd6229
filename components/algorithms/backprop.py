"""Supervised learning by back-propagation (FARSA's learning library): the network learns the
sensor -> motor pairs a teacher produces on the task's trials (Task.scripted_controller: for
reaching the Jacobian-transpose servo, for the grasp the scripted grasp).

Each generation the teacher drives the generation's trials while every step's sensor values
and commands are recorded (Experiment.demonstrations); the network's squared error on them
falls by `epochs` passes of mini-batch gradient descent with momentum (the network computes
its own gradient: Network.squared_error_gradient). Then the network is evaluated on the same
trials like any individual, so the run's log, candidate selection and post-evaluation are those
of an evolutionary run.

State: `params`, `velocity` (momentum), `loss` (the last generation's mean error), `told`,
the PCG64 state `rng` (initial weights, mini-batch order), `best_params`, `best_fitness`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.interfaces import Algorithm, AlgorithmConfig, Learns
from farsa.registry import register

from ._bit_genome import generator
from farsa.ranges import ranged


@dataclasses.dataclass
class BackpropConfig(AlgorithmConfig):
    name: str = "backprop"
    generations: int = ranged(100, ge=1, le=10**8)  # each: new demonstrations on the generation's trials, then `epochs` passes
    epochs: int = ranged(2, ge=1, le=10**6)
    batch_size: int = ranged(256, ge=1, le=10**8)  # rows (sensor -> motor pairs) per gradient step
    learning_rate: float = ranged(2.0, gt=0, le=1e6)
    momentum: float = ranged(0.9, ge=0, lt=1)
    initial_std: float = ranged(0.5, ge=0, le=1e6)  # initial parameters ~ N(0, initial_std)


@register("algorithm", "backprop")
class Backprop(Algorithm, Learns):
    Config = BackpropConfig

    @staticmethod
    def validate(cfg) -> None:
        Algorithm.validate(cfg)

    def init(self, seed: np.random.SeedSequence) -> dict:
        rng = np.random.default_rng(seed)
        bound = self.cfg.weight_range
        params = np.clip(rng.normal(0.0, self.cfg.initial_std, self.num_parameters), -bound, bound)
        return {"params": params, "velocity": np.zeros(self.num_parameters), "loss": float("nan"), "told": 0,
                "rng": rng.bit_generator.state, "best_params": None, "best_fitness": -np.inf}

    def learn(self, state: dict, network, inputs: np.ndarray, targets: np.ndarray) -> dict:
        """`epochs` passes of mini-batch gradient descent with momentum over (inputs, targets)."""
        rng = generator(state["rng"])
        params, velocity = state["params"].copy(), state["velocity"].copy()
        bound, size, losses = self.cfg.weight_range, self.cfg.batch_size, []
        for _ in range(self.cfg.epochs):
            order = rng.permutation(len(inputs))
            for start in range(0, len(order), size):
                rows = order[start:start + size]
                loss, gradient = network.squared_error_gradient(params, inputs[rows], targets[rows])
                velocity = self.cfg.momentum * velocity - self.cfg.learning_rate * gradient
                params = np.clip(params + velocity, -bound, bound)
                losses.append(loss)
        return state | {"params": params, "velocity": velocity, "loss": float(np.mean(losses)),
                        "rng": rng.bit_generator.state}

    def ask(self, state: dict) -> tuple[np.ndarray, dict]:
        return state["params"][None], state

    def tell(self, state: dict, fitness: np.ndarray) -> dict:
        return state | {"told": int(state["told"]) + 1, "best_params": state["params"].copy(),
                        "best_fitness": float(np.asarray(fitness, dtype=np.float64)[0])}

    def logged(self, state: dict) -> dict:
        return {"loss": round(float(state["loss"]), 8)}

    def describe(self) -> dict:
        return super().describe() | {"epochs": self.cfg.epochs, "batch_size": self.cfg.batch_size,
                                     "learning_rate": self.cfg.learning_rate, "momentum": self.cfg.momentum,
                                     "teacher": "the task's scripted controller",
                                     "genes": f"real, in [-{self.cfg.weight_range}, {self.cfg.weight_range}]"}
