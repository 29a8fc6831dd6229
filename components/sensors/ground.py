"""Ground IR: the reflectance of the floor under each ground site, 1 white .. 0 black.

The floor is the task's: a `floor` geom (its colour everywhere) and, drawn on it, flat
geoms named `patch*` (discs or boxes) of other colours. A reflectance is the colour's
luminance; the sensor reads the topmost patch under it, from geometry, on any engine.
"""

from __future__ import annotations

import dataclasses
from typing import List

import mujoco
import numpy as np

from farsa.errors import FarsaError
from farsa.registry import register

from ._planar import PlanarSensorConfig, SiteSensor

LUMINANCE = np.array([0.2126, 0.7152, 0.0722])


@dataclasses.dataclass
class GroundConfig(PlanarSensorConfig):
    name: str = "ground"
    sites: List[str] = dataclasses.field(default_factory=list)  # the robot's ground sites (ground0, ...)


def floor_patches(model: mujoco.MjModel) -> tuple[float, list]:
    """The floor's reflectance and its patches: (kind, centre xy, size, reflectance)."""
    floors = [g for g in range(model.ngeom) if model.geom(g).name == "floor"]
    if not floors:
        raise FarsaError("the ground sensor needs a geom named 'floor' in the task's arena")
    floor = float(model.geom_rgba[floors[0], :3] @ LUMINANCE)
    patches = []
    for g in range(model.ngeom):
        if model.geom(g).name.startswith("patch") and model.geom_bodyid[g] == 0:
            kind = "disc" if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CYLINDER else "box"
            patches.append((kind, model.geom_pos[g, :2].copy(), model.geom_size[g, :2].copy(), float(model.geom_rgba[g, :3] @ LUMINANCE)))
    return floor, patches


@register("sensor", "ground")
class Ground(SiteSensor):
    Config = GroundConfig

    def bind(self, world) -> None:
        super().bind(world)
        model = world.model
        self.site_ids = np.array([[model.site(p + s).id for s in self.cfg.sites] for p in world.prefixes])
        self.floor, self.patches = floor_patches(model)

    def measure(self, sim, out) -> None:
        xy = sim.site_xpos[:, self.site_ids, :2]  # (nsim, N, sites, 2)
        out[:] = self.floor
        for kind, centre, size, reflectance in self.patches:
            offset = xy - centre
            inside = (np.einsum("...i,...i", offset, offset) <= size[0] ** 2) if kind == "disc" \
                else np.all(np.abs(offset) <= size, axis=-1)
            out[inside] = reflectance
