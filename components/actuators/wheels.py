"""Differential drive: two motor neurons set the wheels' speeds, (o - 0.5) * 2 * max_speed.

Each wheel hinge gets a MuJoCo velocity actuator whose torque, kv (target - speed), is
capped at what the robot's motors give (`torque`, N·m); kv is chosen so the wheel
reaches its target in about `time_constant` seconds with the robot on it.
"""

from __future__ import annotations

import dataclasses
from typing import List

import numpy as np

from farsa.interfaces import Actuator, DeviceConfig, PerJoint
from farsa.errors import FarsaError
from farsa.registry import register
from farsa.ranges import ranged


@dataclasses.dataclass
class WheelsConfig(DeviceConfig):
    name: str = "wheels"
    joints: List[str] = dataclasses.field(default_factory=lambda: ["left_wheel", "right_wheel"])
    max_speed: float = ranged(0.1, gt=0, le=1e6)  # m/s at the wheel rim
    time_constant: float = ranged(0.02, gt=0, le=1e6)  # s
    torque: float = ranged(0.05, gt=0, le=1e6)  # N·m per wheel, at most


def wheel_radius(world, device) -> float:
    if "wheel_radius" not in world.robot_constants:
        raise FarsaError(f"{device} needs a wheeled robot; robot '{world.robot_name}' has no wheels")
    return world.robot_constants["wheel_radius"]


@register("actuator", "wheels")
class Wheels(PerJoint, Actuator):
    Config = WheelsConfig

    def __init__(self, cfg):
        super().__init__(cfg)

    def build(self, world) -> None:
        # the inertia a wheel drives: its share of the robot's mass at the wheel's rim
        mass = sum(g.mass or 0.0 for g in world.robot.find_all("geom"))
        radius = world.robot.find("geom", self.cfg.joints[0]).size[0]
        kv = mass / len(self.cfg.joints) * radius ** 2 / self.cfg.time_constant
        for joint in self.cfg.joints:
            world.robot.actuator.add("velocity", name=f"{self.name}_{joint}", joint=joint, kv=kv,
                                     forcelimited=True, forcerange=[-self.cfg.torque, self.cfg.torque])

    def bind(self, world) -> None:
        model = world.model
        self.robots = world.robot_count
        self.ctrl_ids = np.array([[model.actuator(f"{p}{self.name}_{j}").id for j in self.cfg.joints] for p in world.prefixes])
        self.max_omega = self.cfg.max_speed / wheel_radius(world, self.name)
        self.dof = np.array([[model.joint(p + j).dofadr[0] for j in self.cfg.joints] for p in world.prefixes])

    provides = ("wheel_speed",)  # each robot's wheel speeds as fractions of max_speed, (nsim, N, 2)

    def output(self, name: str, sim) -> np.ndarray:
        return sim.qvel[:, self.dof] / self.max_omega

    def write(self, sim, command) -> None:
        omega = (2.0 * command - 1.0) * self.max_omega
        sim.ctrl[:, self.ctrl_ids] = omega.reshape(-1, self.robots, self.size)

    def describe(self) -> dict:
        return super().describe() | {"max_speed_m_s": self.cfg.max_speed, "max_wheel_speed_rad_s": round(float(self.max_omega), 4)}
