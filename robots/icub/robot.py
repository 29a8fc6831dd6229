"""The iCub upper body as a farsa robot component."""

from __future__ import annotations

import dataclasses
from typing import List

import mujoco
import numpy as np
from dm_control import mjcf

from farsa.errors import RULES, FarsaError, closest
from farsa.interfaces import Robot, RobotConfig
from farsa.registry import register

from . import constants, hand, model_builder
from farsa.ranges import ranged


@dataclasses.dataclass
class IcubConfig(RobotConfig):
    name: str = "icub"
    urdf_model: str = constants.URDF_MODEL  # which icub-models robot to derive from
    right_hand: bool = True  # the five-finger hand of robots/icub/hand.py
    eye_camera: bool = True  # camera "eye" on the head, between the eyes
    # links that collide as their mesh's convex hull instead of a fitted capsule ([]: capsules only)
    hull_links: List[str] = dataclasses.field(default_factory=lambda: ["r_forearm", "r_wrist_1"])
    # sliding, torsional, rolling friction; the hand's geoms have priority, so theirs rules their contacts
    hand_friction: List[float] = ranged(factory=lambda: [1.5, 0.02, 0.0001], ge=0, le=10, length=3)
    link_friction: List[float] = ranged(factory=lambda: [1.0, 0.005, 0.0001], ge=0, le=10, length=3)


def add_eye_camera(robot: mjcf.RootElement, xml: str) -> None:
    """Put camera `eye` on the head, looking straight ahead, from the head's pose at rest."""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    head = data.body("head")
    rotation = head.xmat.reshape(3, 3)
    position = rotation.T @ (np.array(constants.EYE_POSITION) - head.xpos)
    # at rest the robot faces -x: image right is its right (+y); the eyes tilt down
    tilt = np.radians(constants.EYE_TILT_DEG)
    x_axis = rotation.T @ np.array([0.0, 1.0, 0.0])
    y_axis = rotation.T @ np.array([-np.sin(tilt), 0.0, np.cos(tilt)])
    robot.find("body", "head").add("camera", name="eye", pos=position.round(6).tolist(),
                                    xyaxes=np.concatenate([x_axis, y_axis]).round(6).tolist(), fovy=constants.EYE_FOVY)


@register("robot", "icub")
class Icub(Robot):
    Config = IcubConfig
    gravity_compensation = True  # the servos hold posture instead of fighting gravity

    def __init__(self, cfg):
        super().__init__(cfg)
        RULES["robot.hull_links"] = f"some of {', '.join(constants.HULL_LINKS)}"
        for link in cfg.hull_links:
            if link not in constants.HULL_LINKS:
                raise FarsaError(f"robot.hull_links: '{link}' has no hull{closest(link, constants.HULL_LINKS)}; "
                                 f"available: {', '.join(constants.HULL_LINKS)}")

    def build(self) -> mjcf.RootElement:
        """A fresh MJCF tree of the derived model (the XML itself is cached)."""
        robot = mjcf.from_xml_string(model_builder.cached_xml(self.cfg.urdf_model), model_dir="")
        for link in constants.HULL_LINKS:  # one collision shape per link: its hull or its capsule
            robot.find("geom", f"{link}_capsule" if link in self.cfg.hull_links else f"{link}_hull").remove()
            if link not in self.cfg.hull_links:
                robot.find("mesh", f"{link}_hull").remove()  # an unused mesh would still be compiled and logged
        for geom in robot.find_all("geom"):
            geom.friction = list(self.cfg.link_friction)
        if self.cfg.right_hand:
            hand.add_right_hand(robot, list(self.cfg.hand_friction))
        if self.cfg.eye_camera:
            add_eye_camera(robot, model_builder.cached_xml(self.cfg.urdf_model))
        for geom in robot.find_all("geom"):
            # the links touch the world, not each other (see README.md)
            geom.contype, geom.conaffinity = 2, 1
        return robot

    def visual_meshes(self) -> dict:
        meshes = dict(model_builder.link_meshes(self.cfg.urdf_model))
        if self.cfg.right_hand:
            meshes.pop("r_hand")  # the five-finger hand replaces the official hand, mesh and all
        return meshes

    def describe(self) -> dict:
        return {"name": self.name, "model": f"icub-models {self.cfg.urdf_model} (CC BY-SA 4.0)"}
