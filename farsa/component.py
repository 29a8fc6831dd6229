"""The interfaces components implement.

Everything runtime works on a batch of B = individuals x trials simulations: sensors
read (B, size) arrays, actuators write (B, size) arrays, the engine steps all B at
once. A component names the joints and sites it needs; the compiler checks that the
robot has them before anything is built.
"""

from __future__ import annotations

import abc
import dataclasses
from typing import ClassVar

import numpy as np


@dataclasses.dataclass
class ComponentConfig:
    name: str = "???"


@dataclasses.dataclass
class DeviceConfig(ComponentConfig):
    tag: str = ""  # a name for this device, for network circuits that refer to it


class Component:
    Config: ClassVar[type] = ComponentConfig
    kind: ClassVar[str]
    name: ClassVar[str]

    def __init__(self, cfg):
        self.cfg = cfg


class Device(Component):
    """A sensor or an actuator: `size` values per simulation, each with a label."""

    size: int = 0
    labels: list[str]
    fields: tuple[str, ...] = ()  # MjData fields read besides qpos/site_xpos (bound before the first step)

    def required_joints(self) -> list[str]:
        return []

    def required_sites(self) -> list[str]:
        return []

    def build(self, world) -> None:
        """Add what the device needs to the world MJCF (world.arena, world.robot)."""

    def bind(self, experiment) -> None:
        """Look up model indices once, so read/write do no name lookups."""

    def reset(self, sim) -> None:
        """Called after the engine reset each simulation to its start state."""

    def describe(self) -> dict:
        return {"name": self.name, "size": self.size, "labels": list(self.labels)}


class Sensor(Device, abc.ABC):
    @abc.abstractmethod
    def read(self, sim, out: np.ndarray) -> None:
        """Write this sensor's (B, size) values, in [0, 1], into out."""


class Actuator(Device, abc.ABC):
    @abc.abstractmethod
    def write(self, sim, command: np.ndarray) -> None:
        """Apply motor-neuron outputs, (B, size) in [0, 1], to the simulations."""


class Robot(Component):
    """A robot: `build` returns a fresh MJCF tree; the compiler attaches one copy per robot.

    Its elements are named in the world under the tree's model name ("icub/l_palm"; with
    several robots "khepera0/", "khepera1/", ...). A free joint in the tree makes the
    robot mobile; every other joint no actuator drives is welded at its posture.
    """

    gravity_compensation: ClassVar[bool] = False  # true: the bodies float, so servos need not hold them up
    spacing: ClassVar[float] = 1.0  # m between copies as compiled, before a task places them

    @abc.abstractmethod
    def build(self):
        """A fresh dm_control.mjcf RootElement of the robot."""

    def describe(self) -> dict:
        return {"name": self.name}
