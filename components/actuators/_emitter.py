"""What the signalling actuators share: they set a robot's visible state, not its physics.

The values the network sets, (rows, size) in [0, 1], stay in `state` for the sensors of
the other robots to read (the camera sees LEDs, the signal sensor hears signals).
"""

from __future__ import annotations

import dataclasses
from typing import List

import numpy as np

from farsa.component import Actuator, DeviceConfig


@dataclasses.dataclass
class EmitterConfig(DeviceConfig):
    channels: List[str] = dataclasses.field(default_factory=list)


class Emitter(Actuator):
    def __init__(self, cfg):
        super().__init__(cfg)
        self.size, self.labels = len(cfg.channels), list(cfg.channels)

    def bind(self, experiment) -> None:
        self.robots = experiment.robot_count

    def reset(self, sim) -> None:
        self.state = np.zeros((len(sim.qpos), self.robots, self.size))

    def write(self, sim, command) -> None:
        self.state[:] = command.reshape(-1, self.robots, self.size)


def find_emitter(experiment, cls):
    """The experiment's actuator of type cls, or None."""
    return next((a for a in experiment.actuators if isinstance(a, cls)), None)
