"""RGB LEDs around the robot: colour signalling that the other robots' cameras see."""

from __future__ import annotations

import dataclasses
from typing import List

import numpy as np

from farsa.errors import FarsaError
from farsa.registry import register

from ._emitter import Emitter, EmitterConfig

COLOURS = ("red", "green", "blue")  # what the linear camera sees


@dataclasses.dataclass
class LedsConfig(EmitterConfig):
    name: str = "leds"
    channels: List[str] = dataclasses.field(default_factory=lambda: ["red", "green", "blue"])


@register("actuator", "leds")
class Leds(Emitter):
    Config = LedsConfig

    def __init__(self, cfg):
        super().__init__(cfg)
        wrong = [c for c in cfg.channels if c not in COLOURS]
        if wrong or not cfg.channels:
            raise FarsaError(f"actuator leds: channels must be some of {', '.join(COLOURS)}, got {list(cfg.channels)}")
        self.channel_ids = [COLOURS.index(c) for c in cfg.channels]

    provides = ("led_rgb",)  # each robot's colour, (nsim, N, 3), dark in the channels it lacks

    def output(self, name: str, sim) -> np.ndarray:
        rgb = np.zeros((*self.state.shape[:2], len(COLOURS)))
        rgb[..., self.channel_ids] = self.state
        return rgb
