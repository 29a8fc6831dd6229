"""The iCub upper body as a farsa robot component."""

from __future__ import annotations

import dataclasses
import mujoco
import numpy as np
from dm_control import mjcf

from farsa.interfaces import Robot, RobotConfig
from farsa.registry import register

from . import constants, hand, model_builder


@dataclasses.dataclass
class IcubConfig(RobotConfig):
    name: str = "icub"
    urdf_model: str = constants.URDF_MODEL  # which icub-models robot to derive from
    right_hand: bool = True  # the five-finger hand of robots/icub/hand.py
    eye_camera: bool = True  # camera "eye" on the head, between the eyes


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

    def build(self) -> mjcf.RootElement:
        """A fresh MJCF tree of the derived model (the XML itself is cached)."""
        robot = mjcf.from_xml_string(model_builder.cached_xml(self.cfg.urdf_model), model_dir="")
        if self.cfg.right_hand:
            hand.add_right_hand(robot)
        if self.cfg.eye_camera:
            add_eye_camera(robot, model_builder.cached_xml(self.cfg.urdf_model))
        for geom in robot.find_all("geom"):
            # the links touch the world, not each other (see README.md)
            geom.contype, geom.conaffinity = 2, 1
        return robot

    def describe(self) -> dict:
        return {"name": self.name, "model": f"icub-models {self.cfg.urdf_model} (CC BY-SA 4.0)"}
