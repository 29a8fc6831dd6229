"""Find the cylinder and stay near it, avoiding the walls (FARSA's Khepera example).

After Nolfi (1996), "Adaptation as a more powerful tool than decomposition and
integration": a Khepera with its 8 IR sensors in a square arena that holds one small
cylinder, placed at random each trial, as is the robot. The robot scores +1 for every
step its body is within `near` of the cylinder's; a trial ends (scores nothing more)
when the robot touches a wall or the cylinder. The fitness of a trial is its score over
the trial's steps, in [0, 1]; an individual's is the sum over its trials.
"""

from __future__ import annotations

import dataclasses
from typing import List

import numpy as np

from farsa.registry import register

from ._arena import ArenaTask, ArenaTaskConfig
from farsa.ranges import ranged


@dataclasses.dataclass
class DiscriminationConfig(ArenaTaskConfig):
    name: str = "discrimination"
    cylinder_radius: float = ranged(0.0125, gt=0, le=10)  # m
    cylinder_rgba: List[float] = ranged(factory=lambda: [0.9, 0.9, 0.2, 1.0], ge=0, le=1, length=4)  # its colour, red green blue alpha in [0, 1]
    near: float = ranged(0.05, ge=0, le=100)  # m between the robot's body and the cylinder's


@register("task", "discrimination")
class Discrimination(ArenaTask):
    Config = DiscriminationConfig

    def __init__(self, cfg):
        super().__init__(cfg)
        self.near = float(cfg.near)

    def prop_geoms(self):
        return [("cylinder", self.cfg.cylinder_radius, list(self.cfg.cylinder_rgba))]

    def reset(self, sim, trials, individuals) -> None:
        super().reset(sim, trials, individuals)
        self.near_steps = np.zeros(len(self.alive))

    def step(self, sim, step: int) -> None:
        clearances = self.clearances(sim)
        self.alive &= ~self.collided(sim, clearances)
        self.near_steps += self.alive & (clearances[1][:, 0, 0] < self.near)

    def score(self, sim, trials, curriculum) -> tuple[np.ndarray, dict]:
        fitness = self.near_steps / self.trial_steps
        return fitness, {"near_steps": self.near_steps.copy(), "collided": ~self.alive, **self.end_position(sim)}

    headline = "mean_near_fraction"

    def report(self, details: dict) -> dict:
        return {"trials": int(len(details["near_steps"])), "mean_near_fraction": float(np.mean(details["near_steps"]) / self.trial_steps),
                "collided_percent": float(100.0 * np.mean(details["collided"]))}
