"""What the signalling actuators share: they set a robot's visible state, not its physics.

The values the network sets, (rows, size) in [0, 1], stay in `state`; each emitter
declares them as an output for the sensors of the other robots (the camera sees LEDs,
the signal receiver hears signals).
"""

from __future__ import annotations

import dataclasses
from typing import List

import numpy as np

from farsa.interfaces import Actuator, DeviceConfig


@dataclasses.dataclass
class EmitterConfig(DeviceConfig):
    channels: List[str] = dataclasses.field(default_factory=list)


class Emitter(Actuator):
    def __init__(self, cfg):
        super().__init__(cfg)
        self.size, self.labels = len(cfg.channels), list(cfg.channels)

    def bind(self, world) -> None:
        self.robots = world.robot_count

    def reset(self, sim) -> None:
        self.state = np.zeros((len(sim.qpos), self.robots, self.size))

    def write(self, sim, command) -> None:
        self.state[:] = command.reshape(-1, self.robots, self.size)

