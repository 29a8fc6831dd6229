"""Wheel speeds (encoders): each wheel's rim speed, -max_speed..max_speed mapped to [0, 1]."""

from __future__ import annotations

import dataclasses
from typing import List

import numpy as np

from farsa.interfaces import PerJoint
from farsa.registry import register

from ..actuators.wheels import wheel_radius
from ._planar import PlanarSensor, PlanarSensorConfig
from farsa.ranges import ranged


@dataclasses.dataclass
class WheelSpeedConfig(PlanarSensorConfig):
    name: str = "wheel_speed"
    joints: List[str] = dataclasses.field(default_factory=lambda: ["left_wheel", "right_wheel"])
    max_speed: float = ranged(0.1, gt=0, le=1e6)  # m/s


@register("sensor", "wheel_speed")
class WheelSpeed(PerJoint, PlanarSensor):
    Config = WheelSpeedConfig

    def bind(self, world) -> None:
        super().bind(world)
        model = world.model
        self.dof = np.array([[model.joint(p + j).dofadr[0] for j in self.cfg.joints] for p in world.prefixes])
        self.scale = wheel_radius(world, self.name) / self.cfg.max_speed

    def measure(self, sim, out) -> None:
        out[:] = np.clip(0.5 + 0.5 * sim.qvel[:, self.dof] * self.scale, 0.0, 1.0)
