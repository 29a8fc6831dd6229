"""The logistic neuron of paper eq. 1: o = 1 / (1 + e^-net)."""

from farsa.neuron import Neuron
from farsa.registry import register


@register("neuron", "logistic")
class Logistic(Neuron):
    pass
