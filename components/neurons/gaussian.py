"""NNFw's Gaussian output function with its defaults (centre 0, variance 1, max 1):
o = exp(-net^2). A unit answers to a band of net input, not a half-line."""

import numpy as np

from farsa import lane_math
from farsa.interfaces import Neuron, kernel_function
from farsa.registry import register


@register("neuron", "gaussian")
class Gaussian(Neuron):
    def activate(self, net, previous, params):
        return np.exp(-np.square(net))

    def kernel(self):
        return _activate_one


@kernel_function
def _activate_one(net, previous, params, p, j):  # pragma: no cover - compiled
    return lane_math.exp(-net * net)
