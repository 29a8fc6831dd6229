"""A signal emitter: values the other robots' signal sensors receive within their range."""

from __future__ import annotations

import dataclasses
from typing import List

import numpy as np

from farsa.registry import register

from ._emitter import Emitter, EmitterConfig


@dataclasses.dataclass
class SignalConfig(EmitterConfig):
    name: str = "signal"
    channels: List[str] = dataclasses.field(default_factory=lambda: ["signal"])


@register("actuator", "signal")
class Signal(Emitter):
    Config = SignalConfig
    provides = ("signal",)  # what each robot emits on its first channel, (nsim, N)

    def output(self, name: str, sim) -> np.ndarray:
        return self.state[..., 0]
