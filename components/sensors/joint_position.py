"""Joint angles, each normalised over its range to [0, 1] (proprioception); a joint pressed past a
limit (MuJoCo's are soft) reads a little beyond, as an encoder would, up to a tenth of its range."""

from __future__ import annotations

import dataclasses
from typing import List

import numpy as np

from farsa.interfaces import DeviceConfig, PerJoint, Sensor
from farsa.registry import register


@dataclasses.dataclass
class JointPositionConfig(DeviceConfig):
    name: str = "joint_position"
    joints: List[str] = dataclasses.field(default_factory=list)


@register("sensor", "joint_position")
class JointPosition(PerJoint, Sensor):
    Config = JointPositionConfig
    bounds = (-0.1, 1.1)

    def bind(self, world) -> None:
        joints = [world.model.joint(world.qualified(j)) for j in self.cfg.joints]
        self.qpos_ids = np.array([j.qposadr[0] for j in joints])
        limits = np.array([j.range for j in joints])
        self.low, self.scale = limits[:, 0], 1.0 / (limits[:, 1] - limits[:, 0])

    def read(self, sim, out) -> None:
        np.multiply(sim.qpos[:, self.qpos_ids] - self.low, self.scale, out=out)
        np.clip(out, *self.bounds, out=out)
