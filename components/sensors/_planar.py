"""What the wheeled robots' sensors share: noise, one row per robot, and robot poses.

A world holds N robots (task.robots), so a sensor fills (nsim * N, size) rows, a world's
robots consecutive; `measure` gets them as (nsim, N, size). Poses come from each robot's
free joint (x, y and the yaw of a robot that stays flat), the same on every engine.
"""

from __future__ import annotations

import abc
import dataclasses
import zlib

import numpy as np

from farsa.interfaces import DeviceConfig, PerSite, Sensor
from farsa.errors import FarsaError
from farsa.noise import Noise, NoiseConfig


@dataclasses.dataclass
class PlanarSensorConfig(DeviceConfig):
    noise: NoiseConfig = dataclasses.field(default_factory=NoiseConfig)


def free_joint_adr(world) -> np.ndarray:
    """qpos address of each robot's free joint (N,)."""
    try:
        return np.array([world.model.joint(name).qposadr[0] for name in world.qualified_all("root")])
    except KeyError:
        raise FarsaError(f"robot '{world.robot_name}' has no free joint 'root': it is not a mobile robot") from None


def poses(qpos: np.ndarray, adr: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x, y and yaw (nsim, N) of the robots whose free joints start at adr."""
    x, y = qpos[:, adr], qpos[:, adr + 1]
    yaw = 2.0 * np.arctan2(qpos[:, adr + 6], qpos[:, adr + 3])
    return x, y, yaw


def wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


class PlanarSensor(Sensor):
    """A sensor of the wheeled robots: `measure` fills (nsim, N, size), then noise is added."""

    def __init__(self, cfg):
        super().__init__(cfg)
        self.noise = Noise(cfg.noise, f"sensor {self.name}", salt=zlib.crc32(f"{self.name}:{cfg.tag}".encode()))

    def bind(self, world) -> None:
        self.robots = world.robot_count
        self.root_adr = free_joint_adr(world)

    def reset(self, sim) -> None:
        self.noise.reset(sim.qpos, len(sim.qpos) * self.robots)

    def read(self, sim, out) -> None:
        self.measure(sim, out.reshape(-1, self.robots, self.size))  # splits the rows: a view, no copy
        self.noise.apply(out)
        self.last = out

    def output(self, name: str, sim) -> np.ndarray:
        """This step's reading, noise and all, (rows, size): what the sensor's `provides` name gives."""
        return self.last

    @abc.abstractmethod
    def measure(self, sim, out: np.ndarray) -> None:
        """Fill out (nsim, N robots, size) with this sensor's readings, before noise."""

    def describe(self) -> dict:
        return super().describe() | {"noise": {"kind": self.noise.kind, "amount": self.noise.amount}}


class SiteSensor(PerSite, PlanarSensor):
    """A planar sensor with one reading per robot site in `cfg.sites` (IR, ground, light)."""
