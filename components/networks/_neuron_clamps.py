"""Lesions and clamps by neuron label ("sensor.0", "hidden.2", "motor.1"), shared by the networks
that have those three layers (`n_in`, `n_hidden`, `n_out`): parse once, then fix a layer's
outputs every step."""

from __future__ import annotations

import re

import numpy as np

from farsa.errors import FarsaError


def labels(sizes: dict[str, int]) -> list[str]:
    """Every neuron a lesion or clamp can name, layer by layer (sizes: sensor, hidden, motor)."""
    return [f"{layer}.{i}" for layer, size in sizes.items() for i in range(size)]


def parse(clamp: dict, sizes: dict[str, int]) -> list[tuple[str, int, float]]:
    """(layer, index, value) for each clamped label; a label that names no neuron is refused."""
    parsed = []
    for label, value in clamp.items():
        match = re.fullmatch(r"(sensor|hidden|motor)\.(\d+)", str(label))
        size = sizes.get(match.group(1)) if match else 0
        if not match or int(match.group(2)) >= size:
            raise FarsaError(f"cannot clamp '{label}': use sensor.<0..{sizes['sensor'] - 1}>, "
                             f"hidden.<0..{sizes['hidden'] - 1}> or motor.<0..{sizes['motor'] - 1}>")
        parsed.append((match.group(1), int(match.group(2)), float(value)))
    return parsed


def apply(parsed: list, layer: str, values: np.ndarray) -> None:
    for which, index, value in parsed:
        if which == layer:
            values[..., index] = value


class NeuronClamps:
    """A network's lesions and clamps: mixed in before `Network`."""

    n_in: int
    n_hidden: int
    n_out: int

    def _layer_sizes(self) -> dict[str, int]:
        return {"sensor": self.n_in, "hidden": self.n_hidden, "motor": self.n_out}

    def neuron_labels(self) -> list[str]:
        """Every neuron a lesion or clamp can name."""
        return labels(self._layer_sizes())

    def set_clamp(self, clamp: dict) -> None:
        """Fix these neurons' outputs from now on (label -> value); {} lifts every clamp."""
        self._clamp = parse(clamp, self._layer_sizes())

    def _apply_clamp(self, layer: str, values: np.ndarray) -> None:
        apply(self._clamp, layer, values)
