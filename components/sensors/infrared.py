"""IR proximity: reflected light from the nearest surface, through a realistic response curve.

Each IR site casts `rays` MuJoCo rangefinders spread over `aperture` (the emitter's cone);
the sensor takes the nearest hit d (metres from the sensor). Reflected intensity falls
as the square of the distance, so the reading is

    a(d) = (g(d) - g(range)) / (g(saturation) - g(range)),  g(d) = 1 / (d + offset)^2,

clipped to [0, 1]: 1 (saturated) closer than `saturation`, 0 beyond `range`. The curve
has the shape of the Khepera's and e-puck's measured responses (steep near, long tail).
"""

from __future__ import annotations

import dataclasses
from typing import List

import numba
import numpy as np

from farsa.errors import require
from farsa.registry import register

from ._planar import PlanarSensorConfig, SiteSensor
from farsa.ranges import ranged


@dataclasses.dataclass
class InfraredConfig(PlanarSensorConfig):
    name: str = "infrared"
    sites: List[str] = dataclasses.field(default_factory=list)  # IR sites of the robot (ir0, ir1, ...)
    range: float = ranged(0.05, gt=0, le=100)  # m: no response beyond
    saturation: float = ranged(0.005, ge=0, le=100)  # m: full response closer than this
    offset: float = ranged(0.005, ge=0, le=100)  # m: softens the inverse square near the sensor
    rays: int = ranged(3, ge=1, le=1000)
    aperture: float = ranged(40.0, ge=0, le=360)  # degrees, the cone the rays span


@numba.njit(cache=True)
def activation(distance, range_, saturation, offset):  # pragma: no cover - compiled
    """The IR reading for one distance (m; negative: nothing hit)."""
    if distance < 0 or distance >= range_:
        return 0.0
    far, near = 1.0 / (range_ + offset) ** 2, 1.0 / (saturation + offset) ** 2
    return min(max((1.0 / (distance + offset) ** 2 - far) / (near - far), 0.0), 1.0)


response = numba.vectorize(["float64(float64, float64, float64, float64)"], cache=True)(activation.py_func)


@numba.njit(cache=True)
def _readings(sensordata, adr, out, range_, saturation, offset):  # pragma: no cover - compiled
    """out (nsim, N, sites): each sensor's reading from the nearest hit of its rays."""
    for b in range(out.shape[0]):
        for n in range(adr.shape[0]):
            for s in range(adr.shape[1]):
                nearest = -1.0
                for r in range(adr.shape[2]):
                    d = sensordata[b, adr[n, s, r]]
                    if d >= 0 and (nearest < 0 or d < nearest):
                        nearest = d
                out[b, n, s] = activation(nearest, range_, saturation, offset)


def ray_directions(axis, rays: int, aperture_deg: float) -> list[np.ndarray]:
    """`rays` horizontal unit vectors spread over the aperture about axis (a site's z)."""
    heading = np.arctan2(axis[1], axis[0])
    spread = np.radians(aperture_deg) * (np.linspace(-0.5, 0.5, rays) if rays > 1 else np.zeros(1))
    return [np.array([np.cos(heading + s), np.sin(heading + s), 0.0]) for s in spread]


@register("sensor", "infrared")
class Infrared(SiteSensor):
    Config = InfraredConfig
    fields = ("sensordata",)

    def __init__(self, cfg):
        super().__init__(cfg)
        require(cfg.range > cfg.saturation >= 0, f"sensor {self.name}: range", "above saturation (>= 0)", cfg.range)
        self.curve = (float(cfg.range), float(cfg.saturation), float(cfg.offset))

    def _ray_name(self, site: str, ray: int) -> str:
        return f"{self.name}_{site}_{ray}"

    def build(self, world) -> None:
        for site_name in self.cfg.sites:
            site = world.robot.find("site", site_name)
            if site is None:
                return  # the compiler names the missing site
            for ray, direction in enumerate(ray_directions(site.zaxis, self.cfg.rays, self.cfg.aperture)):
                name = self._ray_name(site_name, ray)
                site.parent.add("site", name=name, pos=site.pos, zaxis=direction.round(6).tolist(), size=[0.001],
                                group=4)
                # hits beyond the range read as nothing anyway: MuJoCo clamps them to the cutoff,
                # and the kinematic2d engine skips what lies beyond it
                world.robot.sensor.add("rangefinder", name=name, site=name, cutoff=self.cfg.range)

    def bind(self, world) -> None:
        super().bind(world)
        model = world.model
        # (N, sites, rays) addresses in sensordata
        self.adr = np.array([[[model.sensor(p + self._ray_name(s, r)).adr[0] for r in range(self.cfg.rays)]
                              for s in self.cfg.sites] for p in world.prefixes])

    provides = ("infrared",)  # this step's readings, (rows, sites): PlanarSensor.output

    def measure(self, sim, out) -> None:
        _readings(sim.field("sensordata"), self.adr, out, *self.curve)

    def describe(self) -> dict:
        return super().describe() | {"range_m": self.cfg.range, "saturation_m": self.cfg.saturation, "rays": self.cfg.rays}
