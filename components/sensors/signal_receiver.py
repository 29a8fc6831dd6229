"""Signals from the other robots: per sector around the robot, the strongest one received
(the emitters' first channel).

A signal fades linearly to 0 at `range`; sector 0 is centred ahead, the others follow
counter-clockwise. The signals are what the other robots' `signal` actuators emit.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from farsa.registry import register

from ._planar import PlanarSensor, PlanarSensorConfig, poses, wrap
from farsa.ranges import ranged


@dataclasses.dataclass
class SignalReceiverConfig(PlanarSensorConfig):
    name: str = "signal_receiver"
    sectors: int = ranged(4, ge=1, le=10000)
    range: float = ranged(1.0, gt=0, le=1000)  # m


@register("sensor", "signal_receiver")
class SignalReceiver(PlanarSensor):
    Config = SignalReceiverConfig

    def __init__(self, cfg):
        super().__init__(cfg)
        self.width = 2 * np.pi / cfg.sectors
        self.size, self.labels = cfg.sectors, [f"sector{k}" for k in range(cfg.sectors)]
        self.sectors, self.range = int(cfg.sectors), float(cfg.range)  # plain numbers for the step loop

    def bind(self, world) -> None:
        super().bind(world)
        self.signal = world.reading("signal", f"sensor {self.name}", ": add a 'signal' actuator to the task's actuators")

    def measure(self, sim, out) -> None:
        x, y, yaw = poses(sim.qpos, self.root_adr)
        dx, dy = x[:, None, :] - x[:, :, None], y[:, None, :] - y[:, :, None]  # (nsim, N listener, N emitter)
        strength = np.clip(1.0 - np.hypot(dx, dy) / self.range, 0.0, 1.0)
        strength[:, np.arange(self.robots), np.arange(self.robots)] = 0.0
        sector = (np.floor(wrap(np.arctan2(dy, dx) - yaw[..., None] + self.width / 2) % (2 * np.pi) / self.width)
                  .astype(int) % self.sectors)
        received = strength * self.signal(sim)[:, None, :]
        out[:] = 0.0
        for k in range(self.sectors):
            out[..., k] = np.where(sector == k, received, 0.0).max(axis=2)
