"""NNFw's periodic output function that stays in [0, 1] (its PseudoGaussFunction, phase 0,
span 1, amplitude 1): o = (sin(2 pi (net + 1/4)) + 1) / 2, a peak at every integer net."""

import numpy as np

from farsa.interfaces import Neuron, kernel_function
from farsa.registry import register


@register("neuron", "periodic")
class Periodic(Neuron):
    def activate(self, net, previous, params):
        return 0.5 * (np.sin(2.0 * np.pi * (net + 0.25)) + 1.0)

    def kernel(self):
        return _activate_one


@kernel_function
def _activate_one(net, previous, params, p, j):  # pragma: no cover - compiled
    return 0.5 * (np.sin(2.0 * np.pi * (net + 0.25)) + 1.0)
