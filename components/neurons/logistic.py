"""The logistic neuron of paper eq. 1: o = 1 / (1 + e^-net)."""

import numpy as np

from farsa import lane_math
from farsa.interfaces import Neuron, kernel_function
from farsa.registry import register


def logistic(z: np.ndarray) -> np.ndarray:
    # exp of -z overflows for very negative z; clip keeps it finite and silent
    return 1.0 / (1.0 + np.exp(-np.clip(z, -60.0, 60.0)))


@kernel_function
def logistic_one(z):  # pragma: no cover - compiled
    return np.divide(1.0, 1.0 + lane_math.exp(-min(max(z, -60.0), 60.0)))  # np.divide: "/" branches on a zero divisor


@kernel_function
def _activate_one(net, previous, params, p, j):  # pragma: no cover - compiled
    return logistic_one(net)


@register("neuron", "logistic")
class Logistic(Neuron):
    def activate(self, net, previous, params):
        return logistic(net)

    def kernel(self):
        return _activate_one
