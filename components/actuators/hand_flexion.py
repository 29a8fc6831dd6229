"""One motor neuron flexes every finger joint together; abduction stays fixed.

A command c in [0, 1] sets each flexion joint's target to c times its full-closure angle,
on force-limited position servos: a finger that meets the object stops and presses with
a bounded torque while the others keep closing.
"""

from __future__ import annotations

import dataclasses
from typing import Dict

import numpy as np

from farsa.interfaces import Actuator, DeviceConfig
from farsa.registry import register
from farsa.ranges import ranged


@dataclasses.dataclass
class HandFlexionConfig(DeviceConfig):
    name: str = "hand_flexion"
    closure: Dict[str, float] = ranged(factory=dict, ge=0, le=360)  # joint -> full flexion, degrees
    kp: float = ranged(1.0, gt=0, le=1e6)  # N·m/rad
    force_limit: float = ranged(0.1, gt=0, le=1e6)  # N·m per joint


@register("actuator", "hand_flexion")
class HandFlexion(Actuator):
    Config = HandFlexionConfig

    def __init__(self, cfg):
        super().__init__(cfg)
        self.size, self.labels = 1, ["hand"]
        self.joints = list(cfg.closure)

    def required_joints(self) -> list[str]:
        return self.joints

    def build(self, world) -> None:
        for joint in self.joints:
            world.robot.actuator.add("position", name=f"{self.name}_{joint}", joint=joint, kp=self.cfg.kp,
                                     forcelimited=True, forcerange=[-self.cfg.force_limit, self.cfg.force_limit])

    def bind(self, world) -> None:
        model = world.model
        self.ctrl_ids = np.array([model.actuator(world.qualified(f"{self.name}_{j}")).id for j in self.joints])
        self.qpos_ids = np.array([model.joint(world.qualified(j)).qposadr[0] for j in self.joints])
        self.closure = np.radians([self.cfg.closure[j] for j in self.joints])

    def write(self, sim, command) -> None:
        sim.ctrl[:, self.ctrl_ids] = command * self.closure

    provides = ("hand_extension",)  # how open the hand is, (B,): 1 fully extended, 0 fully flexed (measured)

    def output(self, name: str, sim) -> np.ndarray:
        return 1.0 - np.clip(sim.qpos[:, self.qpos_ids] / self.closure, 0.0, 1.0).mean(axis=1)
