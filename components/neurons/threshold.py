"""The binary threshold neuron: 1 when the net input is positive, else 0."""


from farsa.interfaces import Neuron
from farsa.registry import register


@register("neuron", "threshold")
class Threshold(Neuron):
    def activate(self, net, previous, params):
        return (net > 0.0).astype(net.dtype)
