"""Motor neurons set joint velocities: (o - 0.5) * 2 * max_speed (unsteady encoding)."""

from __future__ import annotations

import dataclasses

from farsa.registry import register

from ._joint_servo import JointServo, JointServoConfig


@dataclasses.dataclass
class JointVelocityConfig(JointServoConfig):
    name: str = "joint_velocity"


@register("actuator", "joint_velocity")
class JointVelocity(JointServo):
    Config = JointVelocityConfig

    def write(self, sim, command) -> None:
        self.apply(sim, 2.0 * command - 1.0)
