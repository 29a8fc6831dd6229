"""Binary touch: 1 while the contact force inside a site exceeds a threshold.

Each site gets a MuJoCo touch sensor, which sums the normal forces of the contacts
inside the site's volume, whatever the robot touches.
"""

from __future__ import annotations

import dataclasses
from typing import List

import numpy as np

from farsa.interfaces import DeviceConfig, PerSite, Sensor
from farsa.registry import register
from farsa.ranges import ranged


@dataclasses.dataclass
class TouchConfig(DeviceConfig):
    name: str = "touch"
    sites: List[str] = dataclasses.field(default_factory=list)
    threshold: float = ranged(0.01, ge=0, le=1e6)  # N


@register("sensor", "touch")
class Touch(PerSite, Sensor):
    fields = ("sensordata",)
    Config = TouchConfig

    def build(self, world) -> None:
        for site in self.cfg.sites:
            world.robot.sensor.add("touch", name=f"touch_{site}", site=site)

    def bind(self, world) -> None:
        model = world.model
        self.adr = np.array([model.sensor(world.qualified(f"touch_{s}")).adr[0] for s in self.cfg.sites])
        self.threshold = float(self.cfg.threshold)  # read every step: a config lookup costs more than the comparison

    def read(self, sim, out) -> None:
        np.greater(sim.field("sensordata")[:, self.adr], self.threshold, out=out)
