"""Traction (the marXbot's): the horizontal force the wheels exert on the body, forward and left.

A MuJoCo force sensor at each wheel's axle measures what passes between wheel and body;
summed over the wheels and turned into the body's frame it is the traction, which
shows a robot being pushed, pulled or held (by a wall, or another robot's gripper).
-max_force..max_force maps to [0, 1]. Force sensors need engine=dynamic.
"""

from __future__ import annotations

import dataclasses
from typing import List

import numpy as np

from farsa.registry import register

from ._planar import PlanarSensor, PlanarSensorConfig
from farsa.ranges import ranged


@dataclasses.dataclass
class TractionConfig(PlanarSensorConfig):
    name: str = "traction"
    joints: List[str] = dataclasses.field(default_factory=lambda: ["left_wheel", "right_wheel"])
    max_force: float = ranged(5.0, gt=0, le=1e6)  # N


@register("sensor", "traction")
class Traction(PlanarSensor):
    Config = TractionConfig
    fields = ("sensordata",)

    def __init__(self, cfg):
        super().__init__(cfg)
        self.size, self.labels = 2, ["forward", "left"]
        self.scale = 0.5 / float(cfg.max_force)

    def required_joints(self) -> list[str]:
        return list(self.cfg.joints)

    def build(self, world) -> None:
        for joint in self.cfg.joints:
            wheel = world.robot.find("joint", joint).parent
            wheel.add("site", name=f"{self.name}_{joint}", size=[0.001], group=4)  # at the axle
            world.robot.sensor.add("force", name=f"{self.name}_{joint}", site=f"{self.name}_{joint}")

    def bind(self, world) -> None:
        super().bind(world)
        model = world.model
        names = [[p + f"{self.name}_{j}" for j in self.cfg.joints] for p in world.prefixes]
        self.adr = np.array([[model.sensor(n).adr[0] for n in row] for row in names])  # (N, wheels)
        self.wheel_qpos = np.array([[model.joint(p + j).qposadr[0] for j in self.cfg.joints] for p in world.prefixes])

    def measure(self, sim, out) -> None:
        data = sim.field("sensordata")
        fx, fy, fz = (data[:, self.adr + k] for k in range(3))  # (nsim, N, wheels), in each wheel's turning frame
        angle = sim.qpos[:, self.wheel_qpos]
        # MuJoCo gives the force on the wheel from the body; the body feels its opposite. The
        # wheel's frame is the body's turned by the wheel angle about the axle (y)
        forward = -(np.cos(angle) * fx + np.sin(angle) * fz).sum(axis=-1)
        left = -fy.sum(axis=-1)
        out[..., 0] = np.clip(0.5 + forward * self.scale, 0.0, 1.0)
        out[..., 1] = np.clip(0.5 + left * self.scale, 0.0, 1.0)
