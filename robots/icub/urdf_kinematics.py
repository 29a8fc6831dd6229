"""Forward kinematics straight from the URDF, independent of MuJoCo.

Used to check that the derived model places every frame where the official model does.
"""

from __future__ import annotations

import pathlib
import xml.etree.ElementTree as ET

import numpy as np

from .model_builder import _floats, _rpy_matrix


def _axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    axis = axis / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


class UrdfChain:
    def __init__(self, urdf: pathlib.Path):
        root = ET.parse(urdf).getroot()
        self.parent_joint = {}
        for joint in root.findall("joint"):
            origin = joint.find("origin")
            axis = joint.find("axis")
            self.parent_joint[joint.find("child").get("link")] = {
                "name": joint.get("name"),
                "type": joint.get("type"),
                "parent": joint.find("parent").get("link"),
                "xyz": _floats(origin.get("xyz") if origin is not None else None, "0 0 0"),
                "rotation": _rpy_matrix(_floats(origin.get("rpy") if origin is not None else None, "0 0 0")),
                "axis": _floats(axis.get("xyz") if axis is not None else None, "1 0 0"),
            }

    def frame(self, link: str, angles: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
        """(position, rotation) of `link` in the root link's frame, angles in radians."""
        chain = []
        while link in self.parent_joint:
            chain.append(self.parent_joint[link])
            link = self.parent_joint[link]["parent"]
        position, rotation = np.zeros(3), np.eye(3)
        for joint in reversed(chain):
            position = position + rotation @ joint["xyz"]
            rotation = rotation @ joint["rotation"]
            if joint["type"] in ("revolute", "continuous"):
                rotation = rotation @ _axis_rotation(joint["axis"], angles.get(joint["name"], 0.0))
        return position, rotation
