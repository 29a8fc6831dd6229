"""The marXbot as a farsa robot component (dimensions: README.md).

On top of the differential-drive base sits the rotating turret (joint `turret`, about the
vertical axis) that carries the attachment ring and its gripper; a task that drives it
(e.g. with joint_velocity) turns it, otherwise it is welded. The gripper is the `gripper`
actuator, its RGB LEDs the `leds` actuator.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.registry import register

from .._wheeled import WheeledBody, WheeledConfig, WheeledRobot, build_wheeled

MARXBOT = WheeledBody(
    radius=0.085, height=0.070, mass=1.0,
    wheel_radius=0.015, wheel_base=0.120, wheel_width=0.015,
    ir_angles=tuple(float(a) for a in np.arange(24) * 15.0),  # every 15 deg, sensor 0 straight ahead
    ir_height=0.040,
    ground_sensors=tuple((0.070 * np.cos(a), 0.070 * np.sin(a)) for a in np.radians(np.arange(8) * 45.0)),
    camera_height=0.160,  # the omnidirectional camera on the top mast
    colour=(0.6, 0.6, 0.65, 1.0),
)
TURRET_RADIUS, TURRET_HEIGHT = 0.080, 0.030
GRIPPER_REACH = 0.020  # m beyond the ring: the jaw's tip lies 1.5 cm outside the body


@dataclasses.dataclass
class MarxbotConfig(WheeledConfig):
    name: str = "marxbot"


@register("robot", "marxbot")
class Marxbot(WheeledRobot):
    Config = MarxbotConfig
    body = MARXBOT
    spacing = 0.5

    def build(self):
        root = build_wheeled(self.name, self.body, self.cfg.colour)
        base = root.find("body", "base")
        top = 0.2 * self.body.wheel_radius + self.body.height
        turret = base.add("body", name="turret", pos=[0, 0, top])
        turret.add("joint", name="turret", type="hinge", axis=[0, 0, 1], range=[-np.pi, np.pi], damping=0.01)
        turret.add("geom", name="turret", type="cylinder", size=[TURRET_RADIUS, TURRET_HEIGHT / 2], pos=[0, 0, TURRET_HEIGHT / 2],
                   mass=0.1 * self.body.mass, rgba=[0.3, 0.3, 0.8, 1])
        # the attachment gripper: a jaw ahead of the ring that reaches another marXbot's ring
        # before the bodies touch; the `gripper` actuator makes it grip (MuJoCo adhesion)
        gripper = turret.add("body", name="gripper", pos=[TURRET_RADIUS + GRIPPER_REACH / 2, 0, TURRET_HEIGHT / 2])
        gripper.add("geom", name="gripper", type="box", size=[GRIPPER_REACH / 2, 0.015, 0.008], mass=0.01 * self.body.mass,
                    rgba=[0.9, 0.8, 0.1, 1])
        gripper.add("site", name="gripper", pos=[GRIPPER_REACH / 2, 0, 0], size=[0.005], rgba=[1, 1, 0, 1])
        # the camera sits on the mast, above the turret: it does not turn with it
        root.find("site", "camera").pos = [0, 0, self.body.camera_height]
        return root
