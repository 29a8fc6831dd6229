"""NNFw's winner-take-all over a layer: the neuron with the largest net input outputs 1,
the others 0 (ties: the first). It needs the whole layer, so it has no one-neuron kernel
and a network with it runs the batched numpy step."""

import numpy as np

from farsa.interfaces import Neuron
from farsa.registry import register


@register("neuron", "winner_take_all")
class WinnerTakeAll(Neuron):
    def activate(self, net, previous, params):
        out = np.zeros_like(net)
        np.put_along_axis(out, np.argmax(net, axis=-1)[..., None], 1.0, axis=-1)
        return out
