"""Collective aggregation: N robots, one genome, gather into a group.

The world holds `robots` marXbots (clones of the evaluated genome) at random places. Each
step scores 1 - s / s0, clipped to [0, 1], with s the mean distance of the robots to
their centroid and s0 its value at the start: 0 for a group no tighter than it began, 1
for robots all at one point. A trial's fitness is the mean over its last
`scored_fraction` of steps. The robots can find each other with the camera (seeing the others' LEDs), the
signal receiver (hearing their signals) and IR up close; a dark nest at the arena's
centre, which the ground sensors see, is a place to meet.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.registry import register

from ..sensors._planar import poses
from ._arena import ArenaTask, ArenaTaskConfig
from farsa.ranges import ranged


@dataclasses.dataclass
class AggregationConfig(ArenaTaskConfig):
    name: str = "aggregation"
    robots: int = ranged(4, ge=2, le=64)  # aggregation is collective
    scored_fraction: float = ranged(0.25, gt=0, le=1)  # a trial's fitness: the mean score over this last fraction of its steps
    nest_radius: float = ranged(0.3, ge=0, le=10)  # m: a dark disc at the centre, a cue the ground sensors see; 0: none


@register("task", "aggregation")
class Aggregation(ArenaTask):
    Config = AggregationConfig

    def __init__(self, cfg):
        super().__init__(cfg)
        self.first_scored = int(self.trial_steps * (1 - cfg.scored_fraction))

    def patch_geoms(self):
        return [("patch_nest", self.cfg.nest_radius, [0.1, 0.1, 0.1, 1])] if self.cfg.nest_radius > 0 else []

    def reset(self, sim, trials, individuals) -> None:
        super().reset(sim, trials, individuals)
        self.total = np.zeros(len(self.alive))
        self.start_spread = np.maximum(self.measure_spread(sim), 1e-9)  # from the trial's placement
        self.spread = self.start_spread.copy()

    def measure_spread(self, sim) -> np.ndarray:
        x, y, _ = poses(sim.qpos, self.root_adr)
        return np.hypot(x - x.mean(axis=1, keepdims=True), y - y.mean(axis=1, keepdims=True)).mean(axis=1)

    def step(self, sim, step: int) -> None:
        self.spread = self.measure_spread(sim)
        if step >= self.first_scored:
            self.total += np.clip(1.0 - self.spread / self.start_spread, 0.0, 1.0)

    def score(self, sim, trials, curriculum) -> tuple[np.ndarray, dict]:
        fitness = self.total / (self.trial_steps - self.first_scored)
        return fitness, {"final_spread_m": self.spread.copy(), "start_spread_m": self.start_spread.copy(), **self.end_position(sim)}

    headline = "mean_final_spread_m"
    headline_higher_is_better = False

    def report(self, details: dict) -> dict:
        return {"trials": int(len(details["final_spread_m"])), "mean_start_spread_m": float(np.mean(details["start_spread_m"])),
                "mean_final_spread_m": float(np.mean(details["final_spread_m"]))}
