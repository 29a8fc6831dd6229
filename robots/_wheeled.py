"""What the wheeled robots share: a differential-drive MJCF built from a robot's dimensions.

The body is a vertical cylinder on a free joint; two wheels on hinges about the robot's
y axis (left at +y) drive it, and two frictionless casters, front and back, keep it
level. Sensors are sites on the chassis: an IR site's z axis points where it looks
(MuJoCo rangefinders cast along it), a ground site looks down. The frame: x forward,
y left, z up; angles are counter-clockwise from the front, in degrees.
"""

from __future__ import annotations

import dataclasses
import pathlib
import sys
from typing import List, Optional, Tuple

import numpy as np
from dm_control import mjcf

from farsa.interfaces import Robot, RobotConfig
from farsa.ranges import ranged

WHEEL_JOINTS = ("left_wheel", "right_wheel")
CHASSIS_GEOM = "chassis"
CENTRE_SITE = "centre"  # on the axle, at the centre of the body: where the robot is
CAMERA_SITE = "camera"


@dataclasses.dataclass(frozen=True)
class WheeledBody:
    """A robot's dimensions (metres, kilograms, degrees); the README beside it gives the sources."""

    radius: float
    height: float
    mass: float
    wheel_radius: float
    wheel_base: float  # between the wheels' contact lines
    wheel_width: float
    ir_angles: Tuple[float, ...]
    ir_height: float  # above the floor
    ground_sensors: Tuple[Tuple[float, float], ...] = ()  # (x, y) under the body
    camera_height: Optional[float] = None
    colour: Tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)


@dataclasses.dataclass
class WheeledConfig(RobotConfig):
    colour: Optional[List[float]] = ranged(None, ge=0, le=1, length=4)  # rgba of the body; null: the robot's own


def ir_site(index: int) -> str:
    return f"ir{index}"


def ground_site(index: int) -> str:
    return f"ground{index}"


def build_wheeled(name: str, body: WheeledBody, colour=None) -> mjcf.RootElement:
    root = mjcf.RootElement(model=name)
    wheel_mass = 0.05 * body.mass  # each; the rest is the chassis
    clearance = 0.2 * body.wheel_radius  # the chassis floats this far above the floor
    base = root.worldbody.add("body", name="base", pos=[0, 0, 0])
    base.add("freejoint", name="root")
    base.add("geom", name=CHASSIS_GEOM, type="cylinder", size=[body.radius, body.height / 2],
             pos=[0, 0, clearance + body.height / 2], mass=body.mass - 2 * wheel_mass,
             rgba=list(colour or body.colour), contype=1, conaffinity=1)
    caster = 0.5 * clearance + 0.5 * body.wheel_radius  # reaches the floor from under the chassis
    for side, x in (("front", 0.7 * body.radius), ("back", -0.7 * body.radius)):
        # condim 1: a frictionless point contact, so only the wheels steer; priority, or the
        # floor's condim 3 would win and the casters would drag
        base.add("geom", name=f"caster_{side}", type="sphere", size=[caster], pos=[x, 0, caster], mass=0.01 * body.mass,
                 condim=1, priority=1, rgba=[0.2, 0.2, 0.2, 1])
    base.add("site", name=CENTRE_SITE, pos=[0, 0, body.wheel_radius], size=[0.002])
    for joint, side in zip(WHEEL_JOINTS, (1, -1)):
        wheel = base.add("body", name=joint, pos=[0, side * body.wheel_base / 2, body.wheel_radius])
        wheel.add("joint", name=joint, type="hinge", axis=[0, 1, 0], damping=0.0)
        wheel.add("geom", name=joint, type="cylinder", size=[body.wheel_radius, body.wheel_width / 2],
                  zaxis=[0, 1, 0], mass=wheel_mass, contype=0, conaffinity=0, rgba=[0.1, 0.1, 0.1, 1])
        # the wheel touches the floor at one point: a cylinder's two rim contacts scrub when
        # the robot turns on the spot and slow the turn by a fifth
        wheel.add("geom", name=f"{joint}_tyre", type="sphere", size=[body.wheel_radius], mass=0, group=3,
                  friction=[1.0, 0.005, 0.0001], rgba=[0.1, 0.1, 0.1, 0])
    for i, angle in enumerate(np.radians(body.ir_angles)):
        direction = [np.cos(angle), np.sin(angle), 0.0]
        base.add("site", name=ir_site(i), pos=(np.array(direction) * body.radius + [0, 0, body.ir_height]).round(6).tolist(),
                 zaxis=np.round(direction, 6).tolist(), size=[0.002], rgba=[1, 0, 0, 1])
    for i, (x, y) in enumerate(body.ground_sensors):
        base.add("site", name=ground_site(i), pos=[x, y, clearance], zaxis=[0, 0, -1], size=[0.002], rgba=[0, 0, 1, 1])
    if body.camera_height is not None:
        base.add("site", name=CAMERA_SITE, pos=[body.radius, 0, body.camera_height], size=[0.002], rgba=[0, 1, 0, 1])
    return root


class WheeledRobot(Robot):
    """A differential-drive robot; subclasses give its `body` (dimensions) and may add parts."""

    body: WheeledBody
    spacing = 0.5

    def build(self) -> mjcf.RootElement:
        return build_wheeled(self.name, self.body, self.cfg.colour)

    def constants(self) -> dict:
        return dataclasses.asdict(self.body)

    def describe(self) -> dict:
        b = self.body
        module = sys.modules[type(self).__module__].__file__
        readme = pathlib.Path(module).with_name("README.md")  # a robot's folder gives its sources there
        where = f"robots/{self.name}/README.md" if readme.is_file() else "robots/" + module.split("robots/")[-1]
        return {"name": self.name, "model": f"dm_control MJCF, dimensions in {where}", "diameter_m": 2 * b.radius, "mass_kg": b.mass, "wheel_radius_m": b.wheel_radius,
                "wheel_base_m": b.wheel_base, "ir_sensors": len(b.ir_angles), "ground_sensors": len(b.ground_sensors)}
