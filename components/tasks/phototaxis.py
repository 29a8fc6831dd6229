"""Go to the light and stay under it, avoiding the walls (FARSA's Khepera phototaxis).

A Khepera in the walled arena senses the lamp (`task.lamps`) with its light sensors and
the walls with its IR. It scores +1 for every step its centre is within `near` of a
lamp's foot; a trial ends (scores nothing more) when it touches a wall. The fitness of a
trial is its score over the trial's steps, in [0, 1]; an individual's is the sum.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.errors import FarsaError
from farsa.registry import register

from ..sensors._planar import poses
from ._arena import ArenaTask, ArenaTaskConfig
from farsa.ranges import ranged


@dataclasses.dataclass
class PhototaxisConfig(ArenaTaskConfig):
    name: str = "phototaxis"
    near: float = ranged(0.1, ge=0, le=100)  # m from the lamp's foot to the robot's centre


@register("task", "phototaxis")
class Phototaxis(ArenaTask):
    Config = PhototaxisConfig

    def __init__(self, cfg):
        super().__init__(cfg)
        if not cfg.lamps:
            raise FarsaError("task phototaxis needs a lamp: task.lamps=[[x, y, z]]")
        self.feet = np.array(cfg.lamps, dtype=float)[:, :2]
        self.near = float(cfg.near)

    def reset(self, sim, trials, individuals) -> None:
        super().reset(sim, trials, individuals)
        self.near_steps = np.zeros(len(self.alive))

    def step(self, sim, step: int) -> None:
        self.alive &= ~self.collided(sim, self.clearances(sim))
        x, y, _ = poses(sim.qpos, self.root_adr)  # (nsim, robots)
        distance = np.min([np.hypot(x[:, 0] - fx, y[:, 0] - fy) for fx, fy in self.feet], axis=0)
        self.near_steps += self.alive & (distance < self.near)

    def score(self, sim, trials, curriculum) -> tuple[np.ndarray, dict]:
        return self.near_steps / self.trial_steps, {"near_steps": self.near_steps.copy(), "collided": ~self.alive,
                                                    **self.end_position(sim)}

    headline = "mean_near_fraction"

    def report(self, details: dict) -> dict:
        return {"trials": int(len(details["near_steps"])),
                "mean_near_fraction": float(np.mean(details["near_steps"]) / self.trial_steps),
                "collided_percent": float(100.0 * np.mean(details["collided"]))}
