"""The networks beyond the classic layered one: RBF, Evonet's options, Hebbian plasticity, backprop's gradient."""

import numpy as np
import pytest

from farsa.components.networks.layered import Layered, LayeredConfig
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


# -- Evonet's options on the layered network -------------------------------------------


def _layered(**options):
    from farsa.components.networks.layered import Layered, LayeredConfig

    return Layered(LayeredConfig(hidden=2, **options), ["s:a", "s:b", "s:c"], ["m:x", "m:y"])


def test_the_classic_layered_network_keeps_its_genome_layout_and_its_kernel():
    network = _layered()
    assert list(network.blocks) == ["w_in_hidden", "b_hidden", "w_hidden_out", "b_out"] and network.num_parameters == 3 * 2 + 2 + 2 * 2 + 2
    network.load(np.zeros((1, network.num_parameters)), 1)
    assert network.kernel() is not None


def test_evonets_connection_options_add_their_blocks_and_shape_the_step():
    network = _layered(recurrent_hidden=True, recurrent_motors=True, input_to_motors=True, hidden_bias=False)
    assert list(network.blocks) == ["w_in_hidden", "w_hidden_hidden", "w_hidden_out", "b_out", "w_in_out", "w_out_out"]
    assert network.num_parameters == 3 * 2 + 2 * 2 + 2 * 2 + 2 + 3 * 2 + 2 * 2
    network.load(np.zeros((1, network.num_parameters)), 1)
    assert network.kernel() is None  # Evonet's options run the numpy step
    # only sensors -> motors: motor k = logistic(sum_i x_i w_ik + b_k)
    genome = np.zeros(network.num_parameters)
    sl, _ = network.blocks["w_in_out"]
    genome[sl] = np.arange(6) / 6
    network.load(genome[None], 1)
    x = np.array([[0.2, 0.4, 0.6]])
    expected = 1 / (1 + np.exp(-(x @ (np.arange(6) / 6).reshape(3, 2))))
    np.testing.assert_allclose(network.step(x), expected)
    # recurrent motors: the previous output feeds back
    genome[network.blocks["w_out_out"][0]] = [1.0, 0.0, 0.0, 0.0]  # motor 0 -> motor 0
    network.load(genome[None], 1)
    first = network.step(x)
    second = network.step(x)
    net = (x @ (np.arange(6) / 6).reshape(3, 2))[0, 0]
    np.testing.assert_allclose(second[0, 0], 1 / (1 + np.exp(-(net + first[0, 0]))))
    assert second[0, 1] == pytest.approx(first[0, 1])


def test_a_motor_neuron_type_with_its_own_parameter():
    network = _layered(motor_neuron="leaky_integrator")
    assert "alpha_out" in network.blocks and network.describe()["layers"][2]["neuron"] == "leaky_integrator"


# -- Hebbian plasticity -----------------------------------------------------------------


def _plastic(rule, hidden=0):
    from farsa.components.networks.layered import Layered, LayeredConfig

    return Layered(LayeredConfig(hidden=hidden, plasticity="hebbian", hebbian_rule=rule, max_learning_rate=0.1),
                   ["s:a", "s:b"], ["m:x"])


def _genome(network, **blocks):
    genome = np.zeros(network.num_parameters)
    for name, value in blocks.items():
        genome[network.blocks[name][0]] = value
    return genome[None]


@pytest.mark.parametrize("rule", ["hebb", "oja", "abcd"])
def test_hebbian_weights_change_by_the_rule_during_a_trial_and_restart_with_it(rule):
    network = _plastic(rule)
    coefficients = {"abcd_out": [2.5, -5.0, 0.0, 5.0]} if rule == "abcd" else {}  # A 0.5, B -1, C 0, D 1
    network.load(_genome(network, w_in_out=[1.0, -2.0], eta_out=5.0, **coefficients), 3)  # eta 0.1
    x = np.array([[0.5, 0.25]] * 3)
    post = network.step(x)[0, 0]
    assert post == pytest.approx(1 / (1 + np.exp(-(0.5 - 0.5))))
    pre, w = np.array([0.5, 0.25]), np.array([1.0, -2.0])
    change = {"hebb": pre * post, "oja": post * (pre - post * w), "abcd": 0.5 * pre * post - pre + 1.0}[rule]
    np.testing.assert_allclose(network.learning["out"][:, :, :, 0], np.broadcast_to(w + 0.1 * change, (1, 3, 2)))
    network.reset()  # a new trial starts from the genome's weights
    np.testing.assert_array_equal(network.learning["out"][0, 0, :, 0], w)


def test_oja_keeps_the_weights_bounded_where_plain_hebb_grows_them():
    grown = {}
    for rule in ("hebb", "oja"):
        network = _plastic(rule, hidden=2)
        network.load(_genome(network, eta_hidden=5.0, eta_out=5.0, w_in_hidden=[0.5] * 4, w_hidden_out=[0.5, 0.5]), 1)
        for _ in range(500):
            network.step(np.array([[1.0, 1.0]]))
        grown[rule] = np.abs(network.learning["hidden"]).max()
    assert grown["hebb"] == 5.0 and grown["oja"] < 1.5  # hebb runs into the weight bound


def test_a_plastic_network_is_evolvable_and_says_so():
    network = _plastic("abcd", hidden=3)
    assert {"eta_hidden", "abcd_hidden", "eta_out", "abcd_out"} <= set(network.blocks)
    assert network.describe()["plasticity"] == "hebbian (abcd) on hidden, out"
    network.load(np.zeros((1, network.num_parameters)), 1)
    assert network.kernel() is None


# -- backprop's gradient -------------------------------------------------------------------
def test_the_layered_networks_squared_error_gradient_is_its_steps_and_matches_finite_differences():
    network = Layered(LayeredConfig(hidden=4, frozen={"b_out[1]": 0.3}), ["s:a", "s:b", "s:c"], ["m:x", "m:y"])
    rng = np.random.default_rng(2)
    genome = rng.uniform(-2, 2, network.num_parameters)
    inputs, targets = rng.random((7, 3)), rng.random((7, 2))
    network.load(genome[None], 7)
    motors = network.step(inputs)  # the network's own step: one row per pair, no state between them
    loss, gradient = network.squared_error_gradient(genome, inputs, targets)
    assert loss == pytest.approx(np.square(motors - targets).sum(axis=1).mean(), rel=1e-12)
    assert gradient.shape == (network.num_parameters,)  # the frozen bias has none
    h = 1e-6
    numeric = [(network.squared_error_gradient(genome + h * e, inputs, targets)[0]
                - network.squared_error_gradient(genome - h * e, inputs, targets)[0]) / (2 * h)
               for e in np.eye(network.num_parameters)]
    np.testing.assert_allclose(gradient, numeric, rtol=1e-5, atol=1e-9)


@pytest.mark.parametrize("option, message", [({"neuron": "leaky_integrator"}, "network.neuron=leaky_integrator"),
                                             ({"recurrent_hidden": True}, "Evonet options")])
def test_backprop_refuses_a_network_with_state_by_name(option, message):
    network = Layered(LayeredConfig(hidden=2, **option), ["s:a"], ["m:x"])
    with pytest.raises(FarsaError, match=message):
        network.squared_error_gradient(np.zeros(network.num_parameters), np.zeros((1, 1)), np.zeros((1, 1)))


@pytest.mark.parametrize("options", [{}, {"recurrent_hidden": True, "recurrent_motors": True, "input_to_motors": True},
                                     {"neuron": "leaky_integrator", "motor_neuron": "leaky_integrator"}])
def test_a_layered_network_declares_every_parameter_as_a_connection_or_a_neurons_own(options):
    """What the workbench draws and shows on hover: each gene once, decoded as the network uses it."""
    from farsa.gui import network_view

    network = _layered(**options)
    genome = np.random.default_rng(3).uniform(-5, 5, (2, network.num_parameters))
    network.load(genome, 1)
    weights = network.connections(1)
    own = network.neuron_parameters(1)
    shown = [w for *_, w in weights] + [v for values in own.values() for v in values.values()]
    assert len(shown) == network.num_parameters
    decoded = np.abs(genome[1]) / 5 if "leaky_integrator" in options.values() else genome[1]
    for value in shown:  # every one is a gene of row 1 (or a leaky neuron's decoded time constant)
        assert np.isclose(genome[1], value).any() or np.isclose(decoded, value).any(), value
    if options.get("recurrent_hidden"):
        assert ("hidden.0", "hidden.1", float(network.w_hidden_hidden[1, 0, 1])) in weights
    drawing = network_view.svg(network, np.zeros(3), np.zeros(2), np.zeros(2), {})
    assert drawing.count("weight ") == len(weights) and "bias" in drawing


def test_an_rbf_network_is_drawn_from_its_declared_connections():
    from farsa.components.networks.rbf import Rbf, RbfConfig
    from farsa.gui import network_view

    network = Rbf(RbfConfig(units=4), ["s:a", "s:b", "s:c"], ["m:x", "m:y"])
    network.load(np.random.default_rng(0).uniform(-5, 5, (1, network.num_parameters)), 1)
    weights = network.connections()
    assert len(weights) == 3 * 4 + 4 * 2 and sum(w is None for *_, w in weights) == 3 * 4  # inputs: centres, no weights
    assert set(network.neuron_parameters()["hidden.2"]) == {"width", "centre[0]", "centre[1]", "centre[2]"}
    drawing = network_view.svg(network, np.zeros(3), np.zeros(4), np.zeros(2), {})
    assert drawing.count("<line") >= len(weights) and drawing.count("weight ") == 4 * 2 and "centre[1]" in drawing
