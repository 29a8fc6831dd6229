"""Where a point appears in a camera's image, computed from the camera's projection.

Rendering every step would cost far more than the physics, so the pinhole projection of
the point is computed instead. With `reference: centre` this is the offset from the
image centre (the paper's "average offset of red pixels" of a red ball); with a site,
the offset between the two points' images (the paper's dx, dy between ball and hand).
Outputs map [-half_span, half_span] (in units of the half-image: 1 is its edge) onto [0, 1],
clipped; by default 1 (centre: the whole image) or 2 (site: any two points in view).
A narrower span makes a small hand-ball offset a large input: 1 cm at the ball's depth
is about 0.01 of the input at span 2 and 0.08 at 0.25.
"""

from __future__ import annotations

import dataclasses
from typing import Optional

import numpy as np

from farsa.interfaces import DeviceConfig, Sensor
from farsa.registry import register
from farsa.ranges import ranged


@dataclasses.dataclass
class ImageOffsetConfig(DeviceConfig):
    name: str = "image_offset"
    camera: str = "eye"
    point: str = "ball"  # a site
    reference: str = "centre"  # "centre", or a site whose image the offset is taken from
    half_span: Optional[float] = ranged(None, gt=0, le=1e6)  # the offset mapped onto [0, 1] is +-half_span; None: 1 (centre) or 2 (site)


@register("sensor", "image_offset")
class ImageOffset(Sensor):
    fields = ("cam_xpos", "cam_xmat")
    Config = ImageOffsetConfig

    def __init__(self, cfg):
        super().__init__(cfg)
        self.size = 2
        self.labels = [f"{cfg.point}-{cfg.reference}.{axis}" for axis in ("horizontal", "vertical")]

    def required_sites(self) -> list[str]:
        return [self.cfg.point] + ([] if self.cfg.reference == "centre" else [self.cfg.reference])

    def bind(self, world) -> None:
        model = world.model
        camera = model.camera(world.qualified(self.cfg.camera))
        self.camera_id = camera.id
        self.focal = 1.0 / np.tan(np.radians(camera.fovy[0]) / 2)
        self.point_id = model.site(world.qualified(self.cfg.point)).id
        self.reference_id = None if self.cfg.reference == "centre" else model.site(world.qualified(self.cfg.reference)).id
        self.half_span = self.cfg.half_span or (1.0 if self.reference_id is None else 2.0)

    def _project(self, sim, site_id) -> np.ndarray:
        position = sim.field("cam_xpos")[:, self.camera_id]
        rotation = sim.field("cam_xmat")[:, self.camera_id].reshape(-1, 3, 3)
        local = np.einsum("bji,bj->bi", rotation, sim.site_xpos[:, site_id] - position)
        depth = np.maximum(-local[:, 2:3], 1e-3)  # MuJoCo cameras look along -z
        return self.focal * local[:, :2] / depth

    def read(self, sim, out) -> None:
        offset = self._project(sim, self.point_id)
        if self.reference_id is not None:
            offset -= self._project(sim, self.reference_id)
        np.clip(0.5 + 0.5 * offset / self.half_span, 0.0, 1.0, out=out)
