"""A linear camera: the colour of the nearest object in each of `sectors` slices of its view.

As FARSA's linear camera, one image line: the field of view (`fov` degrees, centred ahead;
360 for an omnidirectional camera) splits into equal sectors, sector 0 at the left, and
each reports the red, green and blue of the nearest object that covers any of it, 0 if
none within `range`. Objects are the task's upright cylinders (static or mocap) in their
colours and the other robots, in their LEDs' colours if they have LEDs. It is computed
from positions, batched, the same on every engine; walls neither show nor occlude.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from farsa.registry import register

from ..actuators.leds import COLOURS as CHANNELS
from ._planar import PlanarSensor, PlanarSensorConfig, poses, wrap
from farsa.ranges import ranged



@dataclasses.dataclass
class LinearCameraConfig(PlanarSensorConfig):
    name: str = "linear_camera"
    site: str = "camera"
    sectors: int = ranged(8, ge=1, le=10000)
    fov: float = ranged(56.0, gt=0, le=360)  # degrees
    range: float = ranged(1.0, gt=0, le=1000)  # m


def cylinders(model: mujoco.MjModel) -> list[tuple[int, int, float, np.ndarray]]:
    """The world's upright cylinders outside the robots: (geom, mocap id or -1, radius, rgb)."""
    found = []
    for g in range(model.ngeom):
        body = model.geom_bodyid[g]
        mocap = model.body_mocapid[body]
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CYLINDER and (body == 0 or mocap >= 0) \
                and not model.geom(g).name.startswith(("floor", "patch")):
            found.append((g, int(mocap), float(model.geom_size[g, 0]), model.geom_rgba[g, :3].copy()))
    return found


@register("sensor", "linear_camera")
class LinearCamera(PlanarSensor):
    Config = LinearCameraConfig

    def __init__(self, cfg):
        super().__init__(cfg)
        self.size = 3 * cfg.sectors
        self.labels = [f"s{k}.{c}" for k in range(cfg.sectors) for c in CHANNELS]
        width = np.radians(cfg.fov) / cfg.sectors
        self.centres = np.radians(cfg.fov) / 2 - width * (np.arange(cfg.sectors) + 0.5)  # left to right
        self.half_width = width / 2
        self.range = float(cfg.range)  # a plain float for the step loop

    def required_sites(self) -> list[str]:
        return [self.cfg.site]

    def bind(self, world) -> None:
        super().bind(world)
        model = world.model
        self.site_ids = np.array([model.site(name).id for name in world.qualified_all(self.cfg.site)])
        props = cylinders(model)
        self.static_xy = np.array([model.geom_pos[g, :2] for g, _, _, _ in props]).reshape(-1, 2)
        self.prop_mocap = np.array([m for _, m, _, _ in props], dtype=int)
        robot_radius = world.robot_constants["radius"]
        self.radius = np.concatenate([np.full(self.robots, robot_radius), [r for _, _, r, _ in props]])
        self.prop_rgb = np.array([c for _, _, _, c in props]).reshape(-1, 3)
        self.robot_rgb = np.array(model.geom_rgba[model.geom(world.qualified("chassis")).id, :3])
        leds = world.readings("led_rgb")
        self.led_rgb = leds[0] if leds else None

    def objects(self, sim, x, y) -> tuple[np.ndarray, np.ndarray]:
        """Every object's xy (nsim, M, 2) and rgb (nsim, M, 3): the robots first, then the props."""
        nsim = len(x)
        prop_xy = np.broadcast_to(self.static_xy, (nsim, *self.static_xy.shape)).copy()
        moving = self.prop_mocap >= 0
        if moving.any():
            prop_xy[:, moving] = sim.mocap_pos[:, self.prop_mocap[moving], :2] + self.static_xy[moving]
        xy = np.concatenate([np.stack([x, y], axis=-1), prop_xy], axis=1)
        if self.led_rgb is not None:  # a robot with LEDs shows their colour, dark when they are off
            robot_rgb = self.led_rgb(sim)
        else:
            robot_rgb = np.broadcast_to(self.robot_rgb, (nsim, self.robots, 3))
        rgb = np.concatenate([robot_rgb, np.broadcast_to(self.prop_rgb, (nsim, *self.prop_rgb.shape))], axis=1)
        return xy, rgb

    def measure(self, sim, out) -> None:
        x, y, yaw = poses(sim.qpos, self.root_adr)
        xy, rgb = self.objects(sim, x, y)
        eye = sim.site_xpos[:, self.site_ids, :2]  # (nsim, N, 2)
        offset = xy[:, None, :, :] - eye[:, :, None, :]  # (nsim, N viewers, M objects, 2)
        distance = np.hypot(offset[..., 0], offset[..., 1])
        bearing = wrap(np.arctan2(offset[..., 1], offset[..., 0]) - yaw[..., None])
        half = np.arcsin(np.clip(self.radius / np.maximum(distance, 1e-9), 0.0, 1.0))
        seen = distance < self.range
        seen[:, np.arange(self.robots), np.arange(self.robots)] = False  # not itself
        # (nsim, N, M, sectors): the object covers part of the sector
        covers = np.abs(wrap(bearing[..., None] - self.centres)) < half[..., None] + self.half_width
        depth = np.where(covers & seen[..., None], distance[..., None], np.inf)
        nearest = depth.argmin(axis=2)  # (nsim, N, sectors)
        colour = np.take_along_axis(rgb[:, None, :, :], nearest[..., None], axis=2)  # (nsim, N, sectors, 3)
        colour = np.where(np.isfinite(depth.min(axis=2))[..., None], colour, 0.0)
        out[:] = colour.reshape(out.shape)

    def describe(self) -> dict:
        return super().describe() | {"sectors": self.cfg.sectors, "fov_deg": self.cfg.fov, "range_m": self.cfg.range}
