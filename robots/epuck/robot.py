"""The e-puck as a farsa robot component (dimensions: README.md)."""

from __future__ import annotations

import dataclasses

from farsa.registry import register

from .._wheeled import WheeledBody, WheeledConfig, WheeledRobot

EPUCK = WheeledBody(
    radius=0.0375, height=0.050, mass=0.150,
    wheel_radius=0.0205, wheel_base=0.053, wheel_width=0.004,
    # IR0-IR7 (ccw from the front): front-right, right-front, right, back-right, back-left,
    # left, left-front, front-left
    ir_angles=(-10.0, -45.0, -90.0, -150.0, 150.0, 90.0, 45.0, 10.0),
    ir_height=0.034,
    ground_sensors=((0.030, 0.010), (0.030, 0.0), (0.030, -0.010)),  # left, centre, right
    camera_height=0.040,
    colour=(0.85, 0.85, 0.9, 1.0),
)


@dataclasses.dataclass
class EpuckConfig(WheeledConfig):
    name: str = "epuck"


@register("robot", "epuck")
class Epuck(WheeledRobot):
    Config = EpuckConfig
    body = EPUCK
