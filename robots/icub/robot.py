"""The iCub upper body as a farsa robot component."""

from __future__ import annotations

import dataclasses
from typing import Dict, List

from dm_control import mjcf

from farsa.component import Component, ComponentConfig
from farsa.registry import register

from . import constants, model_builder


@dataclasses.dataclass
class IcubConfig(ComponentConfig):
    name: str = "icub"
    urdf_model: str = constants.URDF_MODEL  # which icub-models robot to derive from
    base_pos: List[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.0])
    # start posture in degrees; joints not listed start (and, if undriven, stay) at 0
    posture: Dict[str, float] = dataclasses.field(default_factory=dict)


@register("robot", "icub")
class Icub(Component):
    Config = IcubConfig
    prefix = "icub/"

    def build(self) -> mjcf.RootElement:
        """A fresh MJCF tree of the derived model (the XML itself is cached)."""
        return mjcf.from_xml_string(model_builder.cached_xml(self.cfg.urdf_model), model_dir="")

    def describe(self) -> dict:
        return {"name": self.name, "model": f"icub-models {self.cfg.urdf_model} (CC BY-SA 4.0)"}
