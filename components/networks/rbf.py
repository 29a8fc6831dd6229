"""A radial-basis-function network (NNFw's Gaussian units): sensors -> RBF units -> logistic motors.

Unit j answers h_j = exp(-|x - c_j|^2 / (2 w_j^2)) to the sensor vector x (sensors lie in
[0, 1]). Its centre c_j and width w_j are evolved (`centres: evolved`, `widths: evolved`)
or fixed: fixed centres are drawn once, uniform in [0, 1]^n from `seed`; a fixed width is
`width`. An evolved parameter p in [-5, 5] decodes to a centre (p + 5) / 10 and to a width
`width` * (0.05 + 0.95 |p| / 5). The motors are logistic over the units' outputs with
biases, as in the layered network.

The forward pass runs on (P individuals, T trials) at once.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from farsa import registry
from farsa.errors import require
from farsa.interfaces import ComponentConfig, Network

from . import _parameter_blocks as parameter_blocks
from ._neuron_clamps import NeuronClamps
from ..neurons.logistic import logistic
from farsa.ranges import ranged

PARAMETER_RANGE = 5.0


@dataclasses.dataclass
class RbfConfig(ComponentConfig):
    name: str = "rbf"
    units: int = ranged(8, ge=1, le=10000)
    centres: str = "evolved"  # evolved | fixed
    widths: str = "evolved"  # evolved | fixed
    width: float = ranged(0.5, gt=0, le=1e6)  # the fixed width, or the widest an evolved one gets (sensor units)
    seed: int = ranged(0, ge=0, lt=2**63)  # where fixed centres lie
    clamp: Any = None  # lesions and clamps, as the layered network's: {hidden.2: 0}


@registry.register("network", "rbf")
class Rbf(NeuronClamps, Network):
    Config = RbfConfig

    def __init__(self, cfg, inputs: list[str], outputs: list[str], tags: dict | None = None):
        super().__init__(cfg, inputs, outputs, tags)
        for key in ("centres", "widths"):
            require(getattr(cfg, key) in ("evolved", "fixed"), f"network.{key}", "'evolved' or 'fixed'", getattr(cfg, key))
        u = self.n_hidden = cfg.units
        blocks = ([("centres", (u, self.n_in))] if cfg.centres == "evolved" else []) + \
                 ([("widths", (u,))] if cfg.widths == "evolved" else []) + [("w_out", (u, self.n_out)), ("b_out", (self.n_out,))]
        self.blocks, self.num_parameters = parameter_blocks.layout(blocks)
        self.fixed_centres = np.random.default_rng(cfg.seed).uniform(0.0, 1.0, (u, self.n_in))
        self.set_clamp(cfg.clamp or {})

    def load(self, genomes: np.ndarray, copies: int) -> None:
        genomes = np.atleast_2d(genomes)
        self.P, self.T = len(genomes), copies

        def block(name):
            return parameter_blocks.view(genomes, self.blocks, name)

        u = self.n_hidden
        self.centres = ((block("centres") + PARAMETER_RANGE) / (2 * PARAMETER_RANGE) if "centres" in self.blocks
                        else np.broadcast_to(self.fixed_centres, (self.P, u, self.n_in)))
        self.widths = (self.cfg.width * (0.05 + 0.95 * np.minimum(np.abs(block("widths")) / PARAMETER_RANGE, 1.0))
                       if "widths" in self.blocks else np.full((self.P, u), self.cfg.width))
        self.w_out, self.b_out = block("w_out"), block("b_out")[:, None, :]
        self.hidden = np.zeros((self.P, self.T, u))

    def step(self, sensors: np.ndarray) -> np.ndarray:
        x = sensors.reshape(self.P, self.T, self.n_in)
        if any(layer == "sensor" for layer, _, _ in self._clamp):
            x = x.copy()
            self._apply_clamp("sensor", x)
        squared = np.square(x[:, :, None, :] - self.centres[:, None]).sum(axis=-1)  # (P, T, units)
        self.hidden = np.exp(-squared / (2.0 * np.square(self.widths[:, None, :])))
        self._apply_clamp("hidden", self.hidden)
        motor = logistic(np.matmul(self.hidden, self.w_out) + self.b_out)
        self._apply_clamp("motor", motor)
        return motor.reshape(self.P * self.T, self.n_out)

    def connections(self, row: int = 0) -> list[tuple[str, str, float | None]]:
        units = range(self.n_hidden)
        return ([(f"sensor.{i}", f"hidden.{j}", None) for i in range(self.n_in) for j in units]  # a centre, not a weight
                + [(f"hidden.{j}", f"motor.{k}", float(self.w_out[row, j, k])) for j in units for k in range(self.n_out)])

    def neuron_parameters(self, row: int = 0) -> dict[str, dict[str, float]]:
        found = {f"hidden.{j}": {"width": float(self.widths[row, j])} | {
            f"centre[{i}]": float(self.centres[row, j, i]) for i in range(self.n_in)} for j in range(self.n_hidden)}
        return found | {f"motor.{k}": {"bias": float(self.b_out[row, 0, k])} for k in range(self.n_out)}

    def hidden_state(self, row: int) -> np.ndarray:
        return np.array(self.hidden[row // self.T, row % self.T], dtype=float)

    def describe(self) -> dict:
        return {"name": self.name,
                "layers": [{"layer": "sensors", "size": self.n_in, "neuron": "input"},
                           {"layer": "hidden", "size": self.n_hidden,
                            "neuron": f"gaussian RBF (centres {self.cfg.centres}, widths {self.cfg.widths})"},
                           {"layer": "motors", "size": self.n_out, "neuron": "logistic"}],
                "parameters": {block: int(np.prod(shape)) for block, (_, shape) in self.blocks.items()},
                "num_parameters": self.num_parameters}
