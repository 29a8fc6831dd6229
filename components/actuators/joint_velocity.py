"""Motor neurons set joint velocities: (o - 0.5) * 2 * max_speed (unsteady encoding)."""

from __future__ import annotations

import dataclasses


from farsa.interfaces import kernel_function

from farsa.registry import register

from ._joint_servo import JointServo, JointServoConfig, apply_one


@dataclasses.dataclass
class JointVelocityConfig(JointServoConfig):
    name: str = "joint_velocity"


@register("actuator", "joint_velocity")
class JointVelocity(JointServo):
    Config = JointVelocityConfig

    def write(self, sim, command) -> None:
        self.apply(sim, 2.0 * command - 1.0)

    def kernel(self):
        return self.servo_kernel(_write_lanes)


@kernel_function
def _write_lanes(lo, hi, command, ctrl, args):  # pragma: no cover - compiled
    target, ctrl_ids, low, high, max_step = args
    for j in range(command.shape[0]):
        for b in range(lo, hi):
            apply_one(b, j, 2.0 * command[j, b] - 1.0, ctrl, target, ctrl_ids, low, high, max_step)
