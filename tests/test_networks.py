"""The RBF network: what a unit answers, what is evolved, and its lesions and clamps."""

import numpy as np
import pytest

from farsa.components.networks.rbf import Rbf, RbfConfig
from farsa.errors import FarsaError


def test_rbf_units_answer_by_distance_from_their_evolved_centres():
    network = Rbf(RbfConfig(units=2), ["s:a", "s:b"], ["m:x"])
    assert network.num_parameters == 2 * 2 + 2 + 2 * 1 + 1  # centres, widths, weights to the motor, its bias
    # centres (0.5, 0.5) and (1, 0) (p = 0 and p = 5, -5), the widest widths (|p| = 5: 0.5)
    genome = np.array([[0.0, 0.0, 5.0, -5.0, 5.0, -5.0, 1.0, 0.0, 0.0]])
    network.load(genome, 1)
    out = network.step(np.array([[0.5, 0.5]]))
    np.testing.assert_allclose(network.hidden_state(0), [1.0, np.exp(-0.5 / (2 * 0.25))])
    np.testing.assert_allclose(out, 1 / (1 + np.exp(-1.0)))  # weight 1 from the unit on target, 0 from the other


def test_rbf_with_fixed_centres_and_widths_evolves_only_the_motors():
    network = Rbf(RbfConfig(units=5, centres="fixed", widths="fixed", width=0.2, seed=3), ["s:a", "s:b", "s:c"], ["m:x", "m:y"])
    assert network.num_parameters == 5 * 2 + 2
    network.load(np.zeros((1, network.num_parameters)), 1)
    x = network.fixed_centres[2]
    network.step(x[None])
    assert network.hidden_state(0)[2] == pytest.approx(1.0)
    assert np.all(network.fixed_centres >= 0) and np.all(network.fixed_centres <= 1)


def test_rbf_lesions_and_clamps_by_label():
    network = Rbf(RbfConfig(units=3, clamp={"hidden.1": 0.0, "motor.0": 0.25}), ["s:a"], ["m:x", "m:y"])
    network.load(np.random.default_rng(0).uniform(-5, 5, (2, network.num_parameters)), 3)
    out = network.step(np.full((6, 1), 0.4)).reshape(2, 3, 2)
    assert np.all(network.hidden[..., 1] == 0.0) and np.all(out[..., 0] == 0.25)
    assert "hidden.2" in network.neuron_labels()
    with pytest.raises(FarsaError, match="cannot clamp 'hidden.3'"):
        network.set_clamp({"hidden.3": 1.0})
