"""The marXbot's attachment gripper: a motor neuron above 0.5 grips whatever the jaw touches.

The jaw's body gets a MuJoCo adhesion actuator: while on, each of its contacts pulls with
up to `force` newtons, so a robot it touches stays attached until it lets go. Adhesion is
contact physics: it needs engine=dynamic.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.interfaces import Actuator, DeviceConfig
from farsa.registry import register
from farsa.ranges import ranged


@dataclasses.dataclass
class GripperConfig(DeviceConfig):
    name: str = "gripper"
    site: str = "gripper"  # a site on the jaw's body
    force: float = ranged(20.0, gt=0, le=1e6)  # N of adhesion per contact


@register("actuator", "gripper")
class Gripper(Actuator):
    Config = GripperConfig

    def __init__(self, cfg):
        super().__init__(cfg)
        self.size, self.labels = 1, ["grip"]

    def required_sites(self) -> list[str]:
        return [self.cfg.site]

    def build(self, world) -> None:
        site = world.robot.find("site", self.cfg.site)
        if site is not None:  # else the compiler names the missing site
            world.robot.actuator.add("adhesion", name=self.name, body=site.parent.name, gain=self.cfg.force, ctrlrange=[0, 1])

    def bind(self, world) -> None:
        model = world.model
        self.robots = world.robot_count
        self.ctrl_ids = np.array([model.actuator(p + self.name).id for p in world.prefixes])

    def reset(self, sim) -> None:
        self.gripping = np.zeros((len(sim.qpos), self.robots), dtype=bool)

    def write(self, sim, command) -> None:
        self.gripping[:] = command.reshape(-1, self.robots) > 0.5
        sim.ctrl[:, self.ctrl_ids] = self.gripping

    provides = ("gripping",)  # whether each robot's gripper is on, (nsim, N) bool

    def output(self, name: str, sim) -> np.ndarray:
        return self.gripping
