"""Go fast, straight, and clear of obstacles (Floreano & Mondada 1994, on an e-puck).

Each step scores Floreano & Mondada's

    phi = V (1 - sqrt(dv)) (1 - i),

with V the mean forward wheel speed (backward counts as 0), dv the wheels' speed
difference, both as fractions of the wheels' top speed, and i the largest IR reading.
Speeds are the measured wheel speeds, so they read the same on every engine. A trial's
fitness is the mean of phi over its steps, in [0, 1]; the arena holds cylinders to
avoid, placed at random each trial.
"""

from __future__ import annotations

import dataclasses
from typing import List

import numpy as np

from farsa.registry import register

from ._arena import ArenaTask, ArenaTaskConfig
from farsa.ranges import ranged


@dataclasses.dataclass
class ObstacleAvoidanceConfig(ArenaTaskConfig):
    name: str = "obstacle_avoidance"
    obstacles: int = ranged(4, ge=0, le=1000)  # cylinders placed at random each trial
    obstacle_radius: float = ranged(0.04, gt=0, le=10)  # m
    obstacle_rgba: List[float] = ranged(factory=lambda: [0.8, 0.3, 0.2, 1.0], ge=0, le=1, length=4)  # their colour, red green blue alpha in [0, 1]


@register("task", "obstacle_avoidance")
class ObstacleAvoidance(ArenaTask):
    Config = ObstacleAvoidanceConfig

    def prop_geoms(self):
        return [(f"obstacle{i}", self.cfg.obstacle_radius, list(self.cfg.obstacle_rgba)) for i in range(self.cfg.obstacles)]

    def bind(self, world) -> None:
        super().bind(world)
        self.wheel_speed = world.reading("wheel_speed", f"task '{self.name}'", ": add a wheels actuator")
        self.ir = world.readings("infrared")
        if not self.ir:
            world.reading("infrared", f"task '{self.name}'", ": add an infrared sensor")

    def reset(self, sim, trials, individuals) -> None:
        super().reset(sim, trials, individuals)
        self.total = np.zeros(len(self.alive))

    def step(self, sim, step: int) -> None:
        speed = np.clip(self.wheel_speed(sim), -1.0, 1.0)  # (nsim, N, 2)
        forward = np.clip(speed.mean(axis=-1), 0.0, 1.0)
        turn = np.abs(speed[..., 0] - speed[..., 1]) / 2.0
        ir = np.max([read(sim).reshape(len(sim.qpos), self.robots, -1).max(axis=-1) for read in self.ir], axis=0)
        self.total += (forward * (1.0 - np.sqrt(turn)) * (1.0 - ir)).mean(axis=1)

    def score(self, sim, trials, curriculum) -> tuple[np.ndarray, dict]:
        fitness = self.total / self.trial_steps
        return fitness, {"phi": fitness.copy(), "collided": self.collided(sim), **self.end_position(sim)}

    headline = "mean_phi"

    def report(self, details: dict) -> dict:
        return {"trials": int(len(details["phi"])), "mean_phi": float(np.mean(details["phi"]))}
