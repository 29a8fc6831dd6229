"""The leaky integrator of paper eq. 3: o_t = a o_(t-1) + (1 - a) sigma(net).

The time constant a is evolved per neuron; as in FARSA it is decoded from a parameter p
in [-5, 5] as |p| / 5, so a lies in [0, 1].
"""

import numpy as np

from farsa.interfaces import Neuron, kernel_function
from .logistic import logistic, logistic_one
from farsa.registry import register

PARAMETER_RANGE = 5.0


@register("neuron", "leaky_integrator")
class LeakyIntegrator(Neuron):
    params_per_neuron = 1
    param_names = ("alpha",)

    def activate(self, net, previous, params):
        alpha = np.minimum(np.abs(params[..., 0]) / PARAMETER_RANGE, 1.0)
        return alpha * previous + (1.0 - alpha) * logistic(net)

    def decoded(self, params):
        return {"alpha": float(min(abs(params[0]) / PARAMETER_RANGE, 1.0))}

    def kernel(self):
        return _activate_one


@kernel_function
def _activate_one(net, previous, params, p, j):  # pragma: no cover - compiled
    alpha = min(abs(params[p, j, 0]) / PARAMETER_RANGE, 1.0)
    return alpha * previous + (1.0 - alpha) * logistic_one(net)
