"""Where a point is, relative to an origin, per axis, normalised to [0, 1].

The paper's reaching sensors: the target's offset from the centre of the body
(steady encoding) or from the centre of the left palm (unsteady encoding).
"""

from __future__ import annotations

import dataclasses
from typing import List, Optional

import numpy as np

from farsa.interfaces import DeviceConfig, Kernel, Sensor, kernel_function
from farsa.errors import FarsaError
from farsa.registry import register
from farsa.ranges import ranged

AXES = ("x", "y", "z")


@dataclasses.dataclass
class RelativePositionConfig(DeviceConfig):
    name: str = "relative_position"
    point: str = "target"  # the site sensed
    origin: str = "base"  # a site, or "base": the robot's root frame
    # [[x, y, z] low, [x, y, z] high] offsets in metres that map to 0 and 1 (clipped);
    # null: the bounding box of the task's reachable targets, seen from the origin
    bounds: Optional[List[List[float]]] = ranged(None, length=2, rows=3)


@register("sensor", "relative_position")
class RelativePosition(Sensor):
    Config = RelativePositionConfig

    def __init__(self, cfg):
        super().__init__(cfg)
        self.size = 3
        self.labels = [f"{cfg.point}-{cfg.origin}.{axis}" for axis in AXES]

    def required_sites(self) -> list[str]:
        return [s for s in (self.cfg.point, self.cfg.origin) if s != "base"]

    def bind(self, world) -> None:
        model = world.model
        self.point_id = model.site(world.qualified(self.cfg.point)).id
        if self.cfg.origin == "base":
            self.origin_id = None
            self.base = np.array(world.robot_base_pos, dtype=float)
        else:
            self.origin_id = model.site(world.qualified(self.cfg.origin)).id
        if self.cfg.bounds is not None:
            low, high = np.array(self.cfg.bounds, dtype=float)
        else:
            if self.origin_id is not None:
                raise FarsaError(f"sensor {self.name}: bounds: null needs origin: base; give explicit bounds for origin {self.cfg.origin}")
            targets = world.reading("reachable_targets", f"sensor {self.name} with bounds: null",
                                    "; give explicit bounds")(None)
            offsets = targets - self.base
            low, high = offsets.min(axis=0), offsets.max(axis=0)
        self.low, self.scale = low, 1.0 / np.maximum(high - low, 1e-9)

    def read(self, sim, out) -> None:
        origin = self.base if self.origin_id is None else sim.site_xpos[:, self.origin_id]
        np.subtract(sim.site_xpos[:, self.point_id], origin, out=out)
        out -= self.low
        out *= self.scale
        np.clip(out, 0.0, 1.0, out=out)

    def kernel(self) -> Kernel:
        origin = -1 if self.origin_id is None else self.origin_id
        base = np.zeros(3) if self.origin_id is not None else self.base
        return Kernel(_read_lanes, (self.point_id, origin, base, self.low, self.scale),
                      sites=(self.point_id,) if origin < 0 else (self.point_id, origin))

    def describe(self) -> dict:
        return super().describe() | {"origin": self.cfg.origin, "low_m": self.low.round(4).tolist(),
                                     "high_m": (self.low + 1 / self.scale).round(4).tolist()}


@kernel_function
def _read_lanes(lo, hi, site_xpos, out, args):  # pragma: no cover - compiled
    point, origin, base, low, scale = args
    for axis in range(3):
        if origin < 0:
            for b in range(lo, hi):
                value = (site_xpos[point, axis, b] - base[axis] - low[axis]) * scale[axis]
                out[axis, b] = min(max(value, 0.0), 1.0)
        else:
            for b in range(lo, hi):
                value = (site_xpos[point, axis, b] - site_xpos[origin, axis, b] - low[axis]) * scale[axis]
                out[axis, b] = min(max(value, 0.0), 1.0)
