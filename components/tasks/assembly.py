"""Self-assembly: marXbots find one another and grip on (after the swarm-bots' experiments).

`robots` marXbots (clones of one genome) start apart in a walled arena. Each step scores
the fraction of them that hold another robot: the gripper is on and its jaw touches
another robot (a MuJoCo contact sensor per ordered pair; gripping a wall does not count).
A trial's fitness is the mean over its steps, in [0, 1]. Gripping is contact physics, so
the task runs on engine=dynamic.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from farsa.registry import register

from ._arena import ArenaTask, ArenaTaskConfig
from farsa.ranges import ranged


@dataclasses.dataclass
class AssemblyConfig(ArenaTaskConfig):
    name: str = "assembly"
    robots: int = ranged(2, ge=2, le=64)  # a robot grips another
    jaw_body: str = "gripper"  # the robot's body that grips
    robot_body: str = "base"  # the robot's root body: what another robot grips


@register("task", "assembly")
class Assembly(ArenaTask):
    Config = AssemblyConfig
    fields = ("sensordata",)

    def __init__(self, cfg):
        super().__init__(cfg)

    def build(self, world) -> None:
        super().build(world)
        self.prefixes = [f"{copy.model}/" for copy in world.robots]

    def _pair(self, i: int, j: int) -> str:
        return f"grip_{i}_{j}"

    def build_spec(self, spec: mujoco.MjSpec, qualified) -> None:
        """A contact sensor for each robot's jaw against each other robot (dm_control's MJCF has none)."""
        found = [1, 0, 1]  # data "found", no reduction, one slot: the number of contacts
        for i, jaw in enumerate(self.prefixes):
            for j, other in enumerate(self.prefixes):
                if i != j:
                    spec.add_sensor(name=self._pair(i, j), type=mujoco.mjtSensor.mjSENS_CONTACT,
                                    objtype=mujoco.mjtObj.mjOBJ_BODY, objname=jaw + self.cfg.jaw_body,
                                    reftype=mujoco.mjtObj.mjOBJ_XBODY, refname=other + self.cfg.robot_body, intprm=found)

    def bind(self, world) -> None:
        super().bind(world)
        self.gripping = world.reading("gripping", f"task '{self.name}'", ": add a gripper actuator")
        model, n = world.model, self.robots
        self.pair_adr = np.array([[model.sensor(self._pair(i, j)).adr[0] for j in range(n) if j != i] for i in range(n)])

    def reset(self, sim, trials, individuals) -> None:
        super().reset(sim, trials, individuals)
        self.total = np.zeros(len(self.alive))
        self.held = np.zeros(len(self.alive))

    def step(self, sim, step: int) -> None:
        touching = (sim.field("sensordata")[:, self.pair_adr] > 0).any(axis=2)  # (nsim, N)
        holding = (touching & self.gripping(sim)).mean(axis=1)
        self.total += holding
        self.held = holding

    def score(self, sim, trials, curriculum) -> tuple[np.ndarray, dict]:
        fitness = self.total / self.trial_steps
        return fitness, {"holding_fraction": fitness.copy(), "holding_at_end": self.held.copy(), **self.end_position(sim)}

    headline = "mean_holding_fraction"

    def report(self, details: dict) -> dict:
        return {"trials": int(len(details["holding_fraction"])), "mean_holding_fraction": float(np.mean(details["holding_fraction"])),
                "holding_at_end_percent": float(100.0 * np.mean(details["holding_at_end"] > 0))}
