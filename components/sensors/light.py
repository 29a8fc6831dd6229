"""Ambient light: how much of the arena's lamps each sensor sees, as the Khepera's IR
receivers did in passive mode.

Each sensor sits at a robot site and faces that site's z axis (in the floor's plane). A
lamp at distance d and at angle theta off the sensor's axis contributes

    cos(theta)^+ / (1 + (d / half_distance)^2)

(Lambert's cosine times the inverse square, softened near the lamp), and the reading is
the sum over lamps, clipped to [0, 1]. Lamps are the world's lights named `lamp*` (tasks
place them with `task.lamps`); bodies do not cast shadows on the sensors.
"""

from __future__ import annotations

import dataclasses
from typing import List

import mujoco
import numpy as np

from farsa.errors import FarsaError
from farsa.registry import register

from ._planar import PlanarSensorConfig, SiteSensor, poses
from farsa.ranges import ranged


@dataclasses.dataclass
class LightConfig(PlanarSensorConfig):
    name: str = "light"
    sites: List[str] = dataclasses.field(default_factory=list)  # sensor sites of the robot (ir0, ir1, ...)
    half_distance: float = ranged(0.3, gt=0, le=1000)  # m: a lamp straight ahead this far away reads 0.5


def sensor_frames(world, sites: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """Each site's (x, y) and heading in its robot's frame, read from the compiled world."""
    model = world.model
    data = mujoco.MjData(model)
    data.qpos[:] = world.qpos0
    mujoco.mj_kinematics(model, data)
    root = model.joint(world.qualified_all("root")[0]).bodyid[0]
    rotation, origin = data.xmat[root].reshape(3, 3), data.xpos[root]
    local, heading = [], []
    for site in sites:
        sid = model.site(world.qualified_all(site)[0]).id
        local.append((rotation.T @ (data.site_xpos[sid] - origin))[:2])
        axis = rotation.T @ data.site_xmat[sid].reshape(3, 3)[:, 2]
        heading.append(np.arctan2(axis[1], axis[0]))
    return np.array(local).reshape(-1, 2), np.array(heading)


@register("sensor", "light")
class Light(SiteSensor):
    Config = LightConfig

    def __init__(self, cfg):
        super().__init__(cfg)

    def bind(self, world) -> None:
        super().bind(world)
        model = world.model
        lamps = [i for i in range(model.nlight) if model.light(i).name.startswith("lamp")]
        if not lamps:
            raise FarsaError(f"sensor {self.name}: the world has no lamps; give the task some, e.g. task.lamps=[[0.2, 0.0, 0.05]]")
        self.lamps = model.light_pos[lamps, :2].copy()  # lamps hang from the world body: fixed positions
        self.local, self.heading = sensor_frames(world, self.cfg.sites)

    def measure(self, sim, out: np.ndarray) -> None:
        x, y, yaw = poses(sim.qpos, self.root_adr)  # (nsim, N)
        cos, sin = np.cos(yaw)[..., None], np.sin(yaw)[..., None]
        sx = x[..., None] + cos * self.local[:, 0] - sin * self.local[:, 1]  # (nsim, N, sensors)
        sy = y[..., None] + sin * self.local[:, 0] + cos * self.local[:, 1]
        facing = yaw[..., None] + self.heading
        total = np.zeros_like(sx)
        for lx, ly in self.lamps:
            dx, dy = lx - sx, ly - sy
            distance = np.hypot(dx, dy)
            cosine = (dx * np.cos(facing) + dy * np.sin(facing)) / np.maximum(distance, 1e-9)
            total += np.maximum(cosine, 0.0) / (1.0 + (distance / self.cfg.half_distance) ** 2)
        np.clip(total, 0.0, 1.0, out=out)
