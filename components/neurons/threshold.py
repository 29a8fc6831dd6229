"""The binary threshold neuron: 1 when the net input is positive, else 0."""


from farsa.interfaces import Neuron, kernel_function
from farsa.registry import register


@register("neuron", "threshold")
class Threshold(Neuron):
    def activate(self, net, previous, params):
        return (net > 0.0).astype(net.dtype)

    def kernel(self):
        return _activate_one


@kernel_function
def _activate_one(net, previous, params, p, j):  # pragma: no cover - compiled
    return 1.0 if net > 0.0 else 0.0
