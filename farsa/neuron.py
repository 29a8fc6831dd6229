"""The interface of a neuron type: how net input (and state) become an output."""

from __future__ import annotations

import numpy as np

from .component import Component, ComponentConfig


class Neuron(Component):
    Config = ComponentConfig
    params_per_neuron = 0  # evolvable parameters each neuron adds (e.g. a time constant)
    param_names: tuple[str, ...] = ()

    def __init__(self, cfg=None):
        super().__init__(cfg)

    def activate(self, net: np.ndarray, previous: np.ndarray, params: np.ndarray | None) -> np.ndarray:
        """Output from net input (P, T, n), the previous output and per-neuron params (P, 1, n, k)."""
        return logistic(net)


def logistic(z: np.ndarray) -> np.ndarray:
    # exp of -z overflows for very negative z; clip keeps it finite and silent
    return 1.0 / (1.0 + np.exp(-np.clip(z, -60.0, 60.0)))
