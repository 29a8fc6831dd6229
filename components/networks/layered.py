"""A layered network: sensors -> hidden -> motors, fully connected layer to layer.

The input and output layers come from the experiment's sensors and actuators. Every
weight and bias is a parameter in [-5, 5]; so is each hidden neuron's own parameter
(a leaky integrator's time constant). Parameters listed in `frozen` are set by hand
and never evolved: they are not in the genome.

`circuits` are hand-set sub-networks that are never evolved (the paper's neck reflex):
a sensor's values feed an actuator's motor neurons directly, through fixed weights and
biases. The devices a circuit uses stay out of the evolved layers.

The forward pass runs on (P individuals, T trials) at once.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Any, Dict, List

import numba
import numpy as np

from farsa import registry
from farsa.interfaces import KERNEL_OPTIONS, ComponentConfig, Kernel, Network, WithGradient
from farsa.errors import FarsaError, closest, require
from ..neurons.logistic import logistic, logistic_one
from . import _hebbian as hebbian
from . import _parameter_blocks as parameter_blocks
from ._neuron_clamps import NeuronClamps
from farsa.ranges import ranged


@dataclasses.dataclass
class CircuitConfig:
    sensor: str = "???"  # the tag of the sensor that feeds it
    actuator: str = "???"  # the tag of the actuator it drives
    weights: List[List[float]] = dataclasses.field(default_factory=list)  # (sensor size, actuator size)
    biases: List[float] = dataclasses.field(default_factory=list)  # (actuator size,)


@dataclasses.dataclass
class LayeredConfig(ComponentConfig):
    name: str = "layered"
    hidden: int = ranged(4, ge=0, le=10000)  # hidden neurons; 0: sensors drive the motors directly
    neuron: str = "logistic"  # the hidden neurons' type, from the neuron registry
    motor_neuron: str = "logistic"  # the evolved motors' type (a circuit's motors stay logistic)
    # Evonet's connection options: hidden -> hidden and motor -> motor from the previous step,
    # sensors -> motors beside the hidden layer, and a bias per layer
    recurrent_hidden: bool = False
    recurrent_motors: bool = False
    input_to_motors: bool = False
    hidden_bias: bool = True
    motor_bias: bool = True
    # Hebbian plasticity of the sensor -> hidden and hidden -> motor weights during a trial
    # (components/networks/_hebbian.py): none | hebbian, by the rule hebb | oja | abcd
    plasticity: str = "none"
    hebbian_rule: str = "abcd"
    max_learning_rate: float = ranged(0.1, gt=0, le=100)
    # hand-set parameters, by label: "w_in_hidden[i,j]", "b_hidden[j]", "w_hidden_out[j,k]",
    # "b_out[k]" or "alpha_hidden[j]" (indices count the evolved inputs and outputs)
    frozen: Dict[str, float] = ranged(factory=dict, ge=-1e6, le=1e6)
    circuits: List[CircuitConfig] = dataclasses.field(default_factory=list)
    # lesions and clamps: neuron label ("sensor.0", "hidden.2", "motor.1") -> its output, fixed
    clamp: Any = None  # Any: OmegaConf cannot merge a dict into a None typed dict


@registry.register("network", "layered")
class Layered(NeuronClamps, Network, WithGradient):
    Config = LayeredConfig

    def __init__(self, cfg, inputs: list[str], outputs: list[str], tags: dict[str, tuple[str, list[int]]] | None = None):
        super().__init__(cfg, inputs, outputs, tags)
        require(cfg.plasticity in ("none", "hebbian"), "network.plasticity", "'none' or 'hebbian'", cfg.plasticity)
        require(cfg.hebbian_rule in hebbian.RULES, "network.hebbian_rule", " | ".join(hebbian.RULES), cfg.hebbian_rule)
        self.neuron = registry.lookup("neuron", cfg.neuron)(None)
        self.motor_neuron = registry.lookup("neuron", cfg.motor_neuron)(None)
        self.circuits = [self._circuit(c, tags or {}) for c in cfg.circuits]
        fixed_in = {i for c in self.circuits for i in c["inputs"]}
        fixed_out = {k for c in self.circuits for k in c["outputs"]}
        self.evolved_in = np.array([i for i in range(len(inputs)) if i not in fixed_in], dtype=int)
        self.evolved_out = np.array([k for k in range(len(outputs)) if k not in fixed_out], dtype=int)
        self.n_hidden = cfg.hidden
        k = self.neuron.params_per_neuron
        n_in, h, n_out = len(self.evolved_in), self.n_hidden, len(self.evolved_out)
        # the defaults' blocks first, in their order: a genome of the classic network keeps its layout
        blocks = [("w_in_hidden", (n_in, h))] + ([("b_hidden", (h,))] if cfg.hidden_bias else [])
        if k:
            blocks.append(("alpha_hidden" if k == 1 else "params_hidden", (h, k) if k > 1 else (h,)))
        if cfg.recurrent_hidden and h:
            blocks.append(("w_hidden_hidden", (h, h)))
        blocks += [("w_hidden_out", (h, n_out)) if h else ("w_in_out", (n_in, n_out))]
        blocks += [("b_out", (n_out,))] if cfg.motor_bias else []
        if cfg.input_to_motors and h:
            blocks.append(("w_in_out", (n_in, n_out)))
        if cfg.recurrent_motors:
            blocks.append(("w_out_out", (n_out, n_out)))
        m = self.motor_neuron.params_per_neuron
        if m:
            blocks.append(("alpha_out" if m == 1 else "params_out", (n_out, m) if m > 1 else (n_out,)))
        self.plastic = ["hidden", "out"] if h and cfg.plasticity == "hebbian" else \
            ["out"] if cfg.plasticity == "hebbian" else []  # the layers whose incoming weights learn
        blocks += hebbian.coefficient_blocks(cfg.hebbian_rule, self.plastic)
        # the classic network (the presets') runs the compiled kernel; Evonet's options the numpy step
        self.extended = (cfg.recurrent_hidden or cfg.recurrent_motors or cfg.input_to_motors or not cfg.hidden_bias
                         or not cfg.motor_bias or cfg.motor_neuron != "logistic" or bool(self.plastic))
        self.blocks, self.num_total = parameter_blocks.layout(blocks)
        self.labels = self._labels()
        self.free = np.ones(self.num_total, dtype=bool)
        self.frozen_values = np.zeros(self.num_total)
        for label, value in cfg.frozen.items():
            if label not in self.labels:
                raise FarsaError(f"network.frozen: no parameter '{label}'{closest(label, self.labels)}")
            index = self.labels.index(label)
            self.free[index] = False
            self.frozen_values[index] = value
        self.num_parameters = int(self.free.sum())
        self.set_clamp(cfg.clamp or {})

    def _labels(self) -> list[str]:
        return [f"{block}[{','.join(map(str, idx))}]" for block, (_, shape) in self.blocks.items()
                for idx in np.ndindex(*shape)]

    def _circuit(self, circuit, tags: dict) -> dict:
        found = {}
        for end, kind in (("sensor", "sensor"), ("actuator", "actuator")):
            tag = circuit[end]
            if tag not in tags or tags[tag][0] != kind:
                known = [t for t, (k, _) in tags.items() if k == kind]
                raise FarsaError(f"network.circuits: no {kind} tagged '{tag}'{closest(tag, known)}; tagged {kind}s: {', '.join(known) or 'none'}")
            found[end] = tags[tag][1]
        weights, biases = np.array(circuit.weights, dtype=float), np.array(circuit.biases, dtype=float)
        shape = (len(found["sensor"]), len(found["actuator"]))
        if weights.shape != shape or biases.shape != shape[1:]:
            raise FarsaError(f"network.circuits {circuit.sensor}->{circuit.actuator}: weights must be {shape[0]}x{shape[1]} "
                             f"and biases {shape[1]}, got {weights.shape} and {biases.shape}")
        return {"inputs": found["sensor"], "outputs": found["actuator"], "weights": weights, "biases": biases,
                "name": f"{circuit.sensor}->{circuit.actuator}"}

    def full_parameters(self, genomes: np.ndarray) -> np.ndarray:
        """(P, num_parameters) free parameters -> (P, num_total) with the frozen ones."""
        genomes = np.atleast_2d(genomes)
        full = np.broadcast_to(self.frozen_values, (len(genomes), self.num_total)).copy()
        full[:, self.free] = genomes
        return full

    def load(self, genomes: np.ndarray, copies: int) -> None:
        """Set the weights of P networks, each run on `copies` rows."""
        full = self.full_parameters(genomes)
        self.P, self.T = len(full), copies

        def block(name):
            return parameter_blocks.view(full, self.blocks, name)

        def optional(name, shape):  # a block the config leaves out: zeros
            return block(name) if name in self.blocks else np.zeros((len(full),) + shape)

        h, n_in, n_out = self.n_hidden, len(self.evolved_in), len(self.evolved_out)
        self.w_in_hidden, self.b_hidden = block("w_in_hidden"), optional("b_hidden", (h,))[:, None, :]
        self.hidden_params = None
        if self.neuron.params_per_neuron:
            name = "alpha_hidden" if self.neuron.params_per_neuron == 1 else "params_hidden"
            self.hidden_params = block(name).reshape(len(full), 1, self.n_hidden, -1)
        self.w_out = block("w_hidden_out") if self.n_hidden else block("w_in_out")
        self.b_out = optional("b_out", (n_out,))[:, None, :]
        self.w_hidden_hidden = block("w_hidden_hidden") if "w_hidden_hidden" in self.blocks else None
        self.w_in_motors = block("w_in_out") if h and "w_in_out" in self.blocks else None
        self.w_out_out = block("w_out_out") if "w_out_out" in self.blocks else None
        self.motor_params = None
        if self.motor_neuron.params_per_neuron:
            name = "alpha_out" if self.motor_neuron.params_per_neuron == 1 else "params_out"
            self.motor_params = block(name).reshape(len(full), 1, n_out, -1)
        self.rule = {layer: (hebbian.learning_rate(block(f"eta_{layer}"), self.cfg.max_learning_rate),
                             hebbian.abcd_coefficients(block(f"abcd_{layer}")) if f"abcd_{layer}" in self.blocks else None)
                     for layer in self.plastic}
        self.reset()

    def reset(self) -> None:
        self.hidden = np.zeros((self.P, self.T, self.n_hidden))
        self.motor = np.zeros((self.P, self.T, self.n_out))
        if self.plastic:  # each row's weights start the trial at the genome's
            self.learning = {"hidden": hebbian.per_row(self.w_in_hidden, self.T) if "hidden" in self.plastic else None,
                             "out": hebbian.per_row(self.w_out, self.T)}

    def _learn(self, layer: str, pre: np.ndarray, post: np.ndarray) -> None:
        eta, abcd = self.rule[layer]
        hebbian.update(self.learning[layer], pre, post, eta, abcd, self.cfg.hebbian_rule, hebbian.PARAMETER_RANGE)

    def step(self, sensors: np.ndarray) -> np.ndarray:
        """sensors (P*T, n_in) -> motor outputs (P*T, n_out), all in [0, 1]."""
        x = sensors.reshape(self.P, self.T, self.n_in)
        if any(layer == "sensor" for layer, _, _ in self._clamp):
            x = x.copy()
            self._apply_clamp("sensor", x)
        evolved = x if not self.circuits else x[..., self.evolved_in]
        previous = self.motor[..., self.evolved_out] if self.extended else None  # the motors' last output
        learning = self.learning if self.plastic else {}
        if self.n_hidden:
            w_in = learning.get("hidden")
            net = (np.matmul(evolved, self.w_in_hidden) if w_in is None else hebbian.forward(evolved, w_in)) + self.b_hidden
            if self.w_hidden_hidden is not None:
                net = net + np.matmul(self.hidden, self.w_hidden_hidden)
            self.hidden = self.neuron.activate(net, self.hidden, self.hidden_params)
            self._apply_clamp("hidden", self.hidden)
            feeding = self.hidden
        else:
            feeding = evolved
        w_out = learning.get("out")
        net_out = (np.matmul(feeding, self.w_out) if w_out is None else hebbian.forward(feeding, w_out)) + self.b_out
        if self.n_hidden and self.w_in_motors is not None:
            net_out = net_out + np.matmul(evolved, self.w_in_motors)
        if self.w_out_out is not None:
            net_out = net_out + np.matmul(previous, self.w_out_out)
        motors = logistic(net_out) if not self.extended else self.motor_neuron.activate(net_out, previous, self.motor_params)
        if self.plastic:  # the weights learn from this step's pre- and postsynaptic outputs
            if "hidden" in self.plastic:
                self._learn("hidden", evolved, self.hidden)
            self._learn("out", feeding, motors)
        if self.circuits:
            self.motor[..., self.evolved_out] = motors
            for circuit in self.circuits:
                self.motor[..., circuit["outputs"]] = logistic(x[..., circuit["inputs"]] @ circuit["weights"] + circuit["biases"])
        else:
            self.motor = motors
        self._apply_clamp("motor", self.motor)
        return self.motor.reshape(self.P * self.T, self.n_out)

    def kernel(self) -> Kernel | None:
        """`step` for one row, where no circuit or clamp is in play and the hidden neuron has a kernel."""
        activate = self.neuron.kernel()
        if self.circuits or self._clamp or activate is None or self.extended:
            return None
        P, h = self.P, self.n_hidden
        params = np.zeros((P, h, 0)) if self.hidden_params is None else self.hidden_params.reshape(P, h, -1)
        w_in = self.w_in_hidden if h else np.zeros((P, self.n_in, 0))
        hidden = np.ascontiguousarray(self.hidden.reshape(P * self.T, h).T)  # lane-major copies of the state
        motor = np.ascontiguousarray(self.motor.reshape(P * self.T, self.n_out).T)
        return Kernel(_step_kernel(activate, self.n_in, h, self.n_out), (self.T, w_in, self.b_hidden.reshape(P, h), params,
                                                                         self.w_out, self.b_out.reshape(P, self.n_out), hidden,
                                                                         motor), group=self.T)

    def connections(self, row: int = 0) -> list[tuple[str, str, float | None]]:
        found = []

        def add(weights, sources, targets):
            if weights is None:
                return
            for a, source in enumerate(sources):
                for b, target in enumerate(targets):
                    found.append((source, target, float(weights[row, a, b])))

        hidden = [f"hidden.{j}" for j in range(self.n_hidden)]
        evolved_in = [f"sensor.{i}" for i in self.evolved_in]
        motors = [f"motor.{k}" for k in self.evolved_out]
        add(self.w_in_hidden if self.n_hidden else None, evolved_in, hidden)
        add(self.w_hidden_hidden, hidden, hidden)
        add(self.w_out, hidden if self.n_hidden else evolved_in, motors)
        add(self.w_in_motors, evolved_in, motors)
        add(self.w_out_out, motors, motors)
        for circuit in self.circuits:  # hand-set: the same for every genome
            weights = np.asarray(circuit["weights"])
            found += [(f"sensor.{i}", f"motor.{k}", float(weights[a, b])) for a, i in enumerate(circuit["inputs"])
                      for b, k in enumerate(circuit["outputs"])]
        return found

    def neuron_parameters(self, row: int = 0) -> dict[str, dict[str, float]]:
        found = {}
        for j in range(self.n_hidden):
            found[f"hidden.{j}"] = {"bias": float(self.b_hidden[row, 0, j])} | (
                self.neuron.decoded(self.hidden_params[row, 0, j]) if self.hidden_params is not None else {})
        for b, k in enumerate(self.evolved_out):
            found[f"motor.{k}"] = {"bias": float(self.b_out[row, 0, b])} | (
                self.motor_neuron.decoded(self.motor_params[row, 0, b]) if self.motor_params is not None else {})
        for circuit in self.circuits:
            for b, k in enumerate(circuit["outputs"]):
                found[f"motor.{k}"] = {"bias": float(np.asarray(circuit["biases"])[b])}
        return found

    def hidden_state(self, row: int) -> np.ndarray:
        return np.array(self.hidden[row // self.T, row % self.T], dtype=float) if self.n_hidden else np.zeros(0)

    def squared_error_gradient(self, genome: np.ndarray, inputs: np.ndarray, targets: np.ndarray) -> tuple[float, np.ndarray]:
        """Backpropagation through the classic feed-forward network: logistic hidden and motor layers.

        The error is summed over the motors and averaged over the rows. Rows are independent (no
        state carries over); a circuit's motors are not trained, and frozen parameters get no gradient."""
        if self.cfg.neuron != "logistic" or self.extended:
            raise FarsaError(f"algorithm=backprop trains a feed-forward network of logistic neurons; this one has "
                             f"network.neuron={self.cfg.neuron}" + (" and Evonet options or plasticity" if self.extended else "")
                             + ": set network.neuron=logistic and leave the options at their defaults")
        full = self.full_parameters(genome)

        def block(name):
            return parameter_blocks.view(full, self.blocks, name)[0]

        x, t = inputs[:, self.evolved_in], targets[:, self.evolved_out]
        gradient = np.zeros(self.num_total)

        def put(name, value):
            gradient[self.blocks[name][0]] = value.ravel()

        if self.n_hidden:
            hidden = logistic(x @ block("w_in_hidden") + block("b_hidden"))
            feeding, w_out = hidden, block("w_hidden_out")
        else:
            feeding, w_out = x, block("w_in_out")
        motors = logistic(feeding @ w_out + block("b_out"))
        error = motors - t
        delta_out = 2.0 * error * motors * (1.0 - motors) / len(error)  # d(error)/d(net_out)
        put("w_hidden_out" if self.n_hidden else "w_in_out", feeding.T @ delta_out)
        put("b_out", delta_out.sum(axis=0))
        if self.n_hidden:
            delta_hidden = (delta_out @ w_out.T) * hidden * (1.0 - hidden)
            put("w_in_hidden", x.T @ delta_hidden)
            put("b_hidden", delta_hidden.sum(axis=0))
        return float(np.square(error).sum(axis=1).mean()), gradient[self.free]

    def describe(self) -> dict:
        return {
            "name": self.name,
            "layers": [
                {"layer": "sensors", "size": len(self.evolved_in), "neuron": "input"},
                {"layer": "hidden", "size": self.n_hidden, "neuron": self.cfg.neuron},
                {"layer": "motors", "size": len(self.evolved_out), "neuron": self.cfg.motor_neuron},
            ],
            "connections": [name for name, on in (("hidden -> hidden (recurrent)", "w_hidden_hidden" in self.blocks),
                                                  ("sensors -> motors", self.n_hidden and "w_in_out" in self.blocks),
                                                  ("motors -> motors (recurrent)", "w_out_out" in self.blocks)) if on],
            "plasticity": f"hebbian ({self.cfg.hebbian_rule}) on {', '.join(self.plastic)}" if self.plastic else "none",
            "circuits": [{"circuit": c["name"], "inputs": len(c["inputs"]), "outputs": len(c["outputs"]),
                          "frozen_weights": int(c["weights"].size), "frozen_biases": int(c["biases"].size)}
                         for c in self.circuits],
            "parameters": {
                block: int(self.free[sl].sum()) for block, (sl, _) in self.blocks.items()
            } | {"frozen": int((~self.free).sum())},
            "num_parameters": self.num_parameters,
        }


@functools.lru_cache(maxsize=None)
def _step_kernel(activate, inputs: int, hidden_size: int, outputs: int):
    """Layered.step for the rows lo..hi of one genome (the engine's blocks never straddle two), with
    this hidden neuron and these layer sizes (one compiled function each: constant sizes let the
    compiler unroll the sums, measured 1.1x the network)."""

    @numba.njit(**KERNEL_OPTIONS)  # as kernel_function, uncached: one per neuron and sizes
    def step(lo, hi, x, out, args):  # pragma: no cover - compiled
        copies, w_in, b_hidden, params, w_out, b_out, hidden, motor = args
        p = np.int64(lo) // copies
        for j in range(hidden_size):
            for b in range(lo, hi):
                net = 0.0
                for i in range(inputs):
                    net += x[i, b] * w_in[p, i, j]
                hidden[j, b] = activate(net + b_hidden[p, j], hidden[j, b], params, p, j)
        for k in range(outputs):
            for b in range(lo, hi):
                net = 0.0
                if hidden_size:  # a constant: the compiler keeps one of the two sums
                    for j in range(hidden_size):
                        net += hidden[j, b] * w_out[p, j, k]
                else:
                    for i in range(inputs):
                        net += x[i, b] * w_out[p, i, k]
                out[k, b] = logistic_one(net + b_out[p, k])
                motor[k, b] = out[k, b]

    return step
