"""The Khepera II as a farsa robot component (dimensions: README.md)."""

from __future__ import annotations

import dataclasses

from farsa.registry import register

from .._wheeled import WheeledBody, WheeledConfig, WheeledRobot

KHEPERA = WheeledBody(
    radius=0.035, height=0.030, mass=0.080,
    wheel_radius=0.0078, wheel_base=0.053, wheel_width=0.003,
    # sensors 0-7, counter-clockwise from the front: left side, front-left, front, front-right,
    # right side, and two at the back
    ir_angles=(90.0, 45.0, 10.0, -10.0, -45.0, -90.0, -170.0, 170.0),
    ir_height=0.015,
    colour=(0.3, 0.6, 0.3, 1.0),
)


@dataclasses.dataclass
class KheperaConfig(WheeledConfig):
    name: str = "khepera"


@register("robot", "khepera")
class Khepera(WheeledRobot):
    Config = KheperaConfig
    body = KHEPERA
