"""Motor neurons set desired joint angles, mapped linearly onto each joint's range.

A proportional controller on the angle error sets the joint velocity, bounded by
max_speed (the paper's steady encoding).
"""

from __future__ import annotations

import dataclasses


from farsa.interfaces import kernel_function
import numpy as np

from farsa.registry import register

from ._joint_servo import JointServo, JointServoConfig, apply_one
from farsa.ranges import ranged


@dataclasses.dataclass
class JointAngleConfig(JointServoConfig):
    name: str = "joint_angle"
    gain: float = ranged(5.0, gt=0, le=1e6)  # 1/s: velocity per unit angle error


@register("actuator", "joint_angle")
class JointAngle(JointServo):
    Config = JointAngleConfig

    def bind(self, world) -> None:
        super().bind(world)
        self.gain = float(self.cfg.gain)  # read every step: a config lookup costs more than the arithmetic

    def write(self, sim, command) -> None:
        desired = self.low + command * (self.high - self.low)
        speed = self.gain * (desired - self.target) * self.control_dt / self.max_step
        self.apply(sim, np.clip(speed, -1.0, 1.0))

    def kernel(self):
        return self.servo_kernel(_write_lanes, self.gain, self.control_dt)


@kernel_function
def _write_lanes(lo, hi, command, ctrl, args):  # pragma: no cover - compiled
    target, ctrl_ids, low, high, max_step, gain, control_dt = args
    for j in range(command.shape[0]):
        for b in range(lo, hi):
            desired = low[j] + command[j, b] * (high[j] - low[j])
            speed = np.divide(gain * (desired - target[j, b]) * control_dt, max_step)
            apply_one(b, j, min(max(speed, -1.0), 1.0), ctrl, target, ctrl_ids, low, high, max_step)
