"""NNFw's ramp output function onto [0, 1]: linear from (-1, 0) to (1, 1), flat outside
(NNFw's RampFunction with minX -1, maxX 1, minY 0, maxY 1): the linear unit, bounded."""

import numpy as np

from farsa.interfaces import Neuron, kernel_function
from farsa.registry import register


@register("neuron", "ramp")
class Ramp(Neuron):
    def activate(self, net, previous, params):
        return np.clip((net + 1.0) * 0.5, 0.0, 1.0)

    def kernel(self):
        return _activate_one


@kernel_function
def _activate_one(net, previous, params, p, j):  # pragma: no cover - compiled
    return min(max((net + 1.0) * 0.5, 0.0), 1.0)
