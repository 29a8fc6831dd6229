"""What the joint actuators share: a position servo per joint, and its target."""

from __future__ import annotations

import dataclasses
from typing import Dict, List

import numpy as np

from farsa.errors import FarsaError
from farsa.interfaces import Actuator, DeviceConfig, Kernel, PerJoint, kernel_function
from farsa.ranges import ranged


@dataclasses.dataclass
class JointServoConfig(DeviceConfig):
    joints: List[str] = dataclasses.field(default_factory=list)
    # clamp per joint, degrees; a joint not listed uses its URDF limits
    ranges: Dict[str, List[float]] = ranged(factory=dict, ge=-360, le=360, length=2)
    max_speed: float = ranged(45.0, gt=0, le=1e6)  # deg/s
    kp: float = ranged(200.0, gt=0, le=1e6)  # N·m/rad
    kv: float = ranged(5.0, ge=0, le=1e6)  # N·m·s/rad
    # the most torque each listed joint's servo gives, N·m (a joint not listed: no limit); without
    # one a servo whose target has run past a blocked joint pushes with kp times the gap
    torque_limits: Dict[str, float] = ranged(factory=dict, gt=0, le=1e6)


class JointServo(PerJoint, Actuator):
    """Drives each joint's position servo toward a target that moves at bounded speed.

    The target, not the measured angle, is integrated, so the servo's lag under load
    never feeds back into the command.
    """

    def build(self, world) -> None:
        unknown = sorted(set(self.cfg.torque_limits) - set(self.cfg.joints))
        if unknown:
            raise FarsaError(f"actuator {self.name}: torque_limits names {', '.join(unknown)}, not among its joints "
                             f"({', '.join(self.cfg.joints)})")
        for joint in self.cfg.joints:
            limit = self.cfg.torque_limits.get(joint)
            world.robot.actuator.add(
                "position", name=f"{self.name}_{joint}", joint=joint, kp=self.cfg.kp, kv=self.cfg.kv,
                **({"forcelimited": True, "forcerange": [-limit, limit]} if limit else {}))

    def bind(self, world) -> None:
        model = world.model
        self.ctrl_ids = np.array([model.actuator(world.qualified(f"{self.name}_{j}")).id for j in self.cfg.joints])
        joints = [model.joint(world.qualified(j)) for j in self.cfg.joints]
        self.qpos_ids = np.array([j.qposadr[0] for j in joints])
        limits = np.array([j.range for j in joints])
        for i, name in enumerate(self.cfg.joints):
            if name in self.cfg.ranges:
                limits[i] = np.radians(self.cfg.ranges[name])
        self.low, self.high = limits[:, 0], limits[:, 1]
        self.control_dt = world.control_dt
        self.max_step = np.radians(self.cfg.max_speed) * self.control_dt

    def reset(self, sim) -> None:
        self.target = sim.qpos[:, self.qpos_ids].copy()

    def apply(self, sim, velocity_fraction: np.ndarray) -> None:
        """Move the targets by velocity_fraction in [-1, 1] of max_speed, then clamp."""
        self.target += velocity_fraction * self.max_step
        np.clip(self.target, self.low, self.high, out=self.target)
        sim.ctrl[:, self.ctrl_ids] = self.target

    def servo_kernel(self, function, *extra) -> Kernel:
        """A kernel of `function`(lo, hi, command, ctrl, args) whose args are the servo's (its targets
        lane-major, (joints, nsim)) and then `extra`."""
        return Kernel(function, (np.ascontiguousarray(self.target.T), self.ctrl_ids, self.low, self.high, self.max_step,
                                 *extra))


@kernel_function
def apply_one(b, j, velocity_fraction, ctrl, target, ctrl_ids, low, high, max_step):  # pragma: no cover - compiled
    """JointServo.apply for joint j of simulation b (lane-major target and ctrl)."""
    moved = target[j, b] + velocity_fraction * max_step
    target[j, b] = min(max(moved, low[j]), high[j])
    ctrl[ctrl_ids[j], b] = target[j, b]
