"""The contracts: one abstract base per kind of component, and what the core hands them.

Every registered component derives from the base of its kind. The core calls only what is
declared here; a hook with a body is optional (its default is what the core assumes).

Shapes: a batch holds B = individuals x trials simulations (B x robots network rows when
a world holds several robots, a world's robots consecutive). Sensors fill (rows, size)
arrays in [0, 1], actuators read (rows, size) commands in [0, 1].

Order of calls, for one experiment:
- construction: `Component(cfg)` (a network also gets its layer labels);
- compile: `Task.devices`, `Robot.build`, `Engine.configure`, `Task.build`, each device's
  `build` into each robot copy, then `build_spec` of the task and devices on the MjSpec;
- `bind(world)` of the task, then the sensors, then the actuators, with a read-only
  `WorldView` of the compiled world (never the Experiment);
- per evaluation (`farsa.rollout`): `Simulation.reset`, `Task.reset`, `Simulation.forward`,
  each device's `reset`, `Network.load_team`; per control step: sensors `read`, the network
  `step_team`, actuators `write`, `Simulation.step(ids)`, `Task.step`, `Task.still_running`;
  at the end `Task.score`. The `Evaluator` decides where such evaluations run (this
  process, or workers that each compile the experiment from its resolved config). Where every part offers a `kernel` (and nothing observes the
  steps), an engine with `Simulation.run_trials` runs all the control steps of each
  simulation in one compiled loop instead, calling the same work per simulation.
"""

from __future__ import annotations

import abc
import dataclasses
from typing import Any, Callable, ClassVar, Dict, List, Mapping

import numba

import mujoco
import numpy as np

from .errors import FarsaError
from .ranges import ranged

# -- shared ---------------------------------------------------------------------------


@dataclasses.dataclass
class ComponentConfig:
    name: str = "???"  # which registered component (python -m farsa.registry lists them)


# how a kernel's function is compiled: inlined where an engine's loop calls it, since a call copies
# its argument tuple and hides the caller's arrays from the compiler (1.1x the reach's trial loop);
# numpy's error model, since Python's checks every division for a zero to raise on (1.3x): a zero
# divisor gives inf or NaN, and a NaN command ends its trial as unstable
KERNEL_OPTIONS = {"inline": "always", "error_model": "numpy"}
kernel_function = numba.njit(cache=True, **KERNEL_OPTIONS)


@dataclasses.dataclass(frozen=True)
class Kernel:
    """A component's batched work for a block of simulations, compiled: `function` is a numba
    function (@kernel_function) called as function(lo, hi, ..., args) inside an engine's loop,
    for the simulations lo <= b < hi at once (each kind's `kernel` says the other arguments).
    Every array it is given or keeps is lane-major, simulations last ((n, nsim), (nsite, 3, nsim)),
    and its loops run over b innermost, so that the compiler lays simulations across SIMD lanes;
    farsa.lane_math has the exp and sine-cosine that such a loop needs. `args` is a tuple of its
    arrays and numbers. It computes what the numpy method does, in the same order of operations
    (exp and sincos within 2 ulp). A block's simulations may have ended: it computes them
    anyway, the engine keeps their state. `sites`: the site ids it reads, where it reads any (the
    loop keeps only those current). `group`: simulations come in runs of this many that share
    the kernel's parameters (a genome's trials), and no block straddles two; 0: any."""

    function: Any
    args: tuple
    sites: tuple = ()
    group: int = 0


@dataclasses.dataclass
class DeviceConfig(ComponentConfig):
    tag: str = ""  # a name for this device, for network circuits that refer to it


@dataclasses.dataclass(frozen=True)
class WorldView:
    """What a component may know of the compiled world at `bind` time (read-only).

    Other components' per-step values come through declared outputs: a component lists
    the names it `provides` and answers `output(name, sim)`; another asks for them here
    with `reading(name)`, and gets a function of the simulation batch.
    """

    model: mujoco.MjModel
    control_dt: float  # s per control step
    robot_count: int  # robots per world
    prefixes: tuple  # each robot's name prefix in the model ("icub/"; "khepera0/", "khepera1/", ...)
    qpos0: np.ndarray  # the start state (read-only), driven joints at the start posture
    driven_joints: tuple  # the robot's joints an actuator drives, unprefixed
    robot_name: str
    robot_base_pos: tuple  # where robot 0 stands, m
    robot_constants: Mapping[str, Any]  # the robot's own figures (radius, wheel_radius, ...)
    providers: Mapping[str, tuple] = dataclasses.field(default_factory=dict)  # output name -> components

    def qualified(self, name: str) -> str:
        """A model element's full name: robot 0's prefix if robot 0 has it, else the name as given."""
        prefixed = self.prefixes[0] + name
        for kind in (mujoco.mjtObj.mjOBJ_SITE, mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_ACTUATOR, mujoco.mjtObj.mjOBJ_BODY,
                     mujoco.mjtObj.mjOBJ_CAMERA, mujoco.mjtObj.mjOBJ_SENSOR, mujoco.mjtObj.mjOBJ_GEOM):
            if mujoco.mj_name2id(self.model, kind, prefixed) >= 0:
                return prefixed
        return name

    def qualified_all(self, name: str) -> list[str]:
        """The element's full name in every robot of the world, robot by robot."""
        return [prefix + name for prefix in self.prefixes]

    def readings(self, name: str) -> list[Callable]:
        """Every provider's reader of output `name`: functions of the simulation batch."""
        return [lambda sim, p=p: p.output(name, sim) for p in self.providers.get(name, ())]

    def reading(self, name: str, needed_by: str, hint: str = "") -> Callable:
        """The (first) reader of output `name`; a one-line error naming who needs it if none."""
        found = self.readings(name)
        if not found:
            raise FarsaError(f"{needed_by} needs '{name}', which no component of this experiment provides{hint}")
        return found[0]


class Component:
    """A registered component: `Config` is its option schema, `kind` and `name` come from @register."""

    Config: ClassVar[type] = ComponentConfig
    kind: ClassVar[str]
    name: ClassVar[str]
    provides: ClassVar[tuple] = ()  # outputs other components may read, through WorldView.reading

    def __init__(self, cfg):
        self.cfg = cfg

    def output(self, name: str, sim) -> np.ndarray:
        """The current value of output `name` (one of `provides`) for the batch `sim`."""
        raise KeyError(f"{self.kind} {self.name} provides no '{name}'")

    def describe(self) -> dict:
        return {"name": self.name}


class WorldPart(Component):
    """What goes into the world (a task or a device): the robot parts it names, what it
    builds, and its look-ups in the compiled world."""

    fields: ClassVar[tuple] = ()  # MjData fields read besides qpos/site_xpos (the engine must have them)

    def required_joints(self) -> list[str]:
        """Robot joints it needs (checked before anything is built)."""
        return []

    def required_sites(self) -> list[str]:
        return []

    def build(self, world) -> None:
        """Add to the world MJCF: world.arena, world.robot (the copy being built), world.robots (every copy)."""

    def build_spec(self, spec: mujoco.MjSpec, qualified: Callable[[str], str]) -> None:
        """Add what dm_control's MJCF schema cannot say, on the whole world's MjSpec."""

    def bind(self, world: WorldView) -> None:
        """Look up model indices once, so the step loop does no name lookups."""


# -- robot ----------------------------------------------------------------------------


@dataclasses.dataclass
class RobotConfig(ComponentConfig):
    base_pos: List[float] = ranged(factory=lambda: [0.0, 0.0, 0.0], length=3)  # where the robot stands in the world, m
    # start posture in degrees; a joint not listed starts (and, if undriven, stays) at 0
    posture: Dict[str, float] = ranged(factory=dict, ge=-360, le=360)


class Robot(Component, abc.ABC):
    """A robot: `build` returns a fresh MJCF tree; the compiler attaches one copy per robot.

    Its elements are named in the world under the tree's model name ("icub/l_palm"; with
    several robots "khepera0/", "khepera1/", ...). A free joint in the tree makes the
    robot mobile; every other joint no actuator drives is welded at its posture.
    """

    Config = RobotConfig
    gravity_compensation: ClassVar[bool] = False  # true: the bodies float, so servos need not hold them up
    spacing: ClassVar[float] = 1.0  # m between copies as compiled, before a task places them

    @abc.abstractmethod
    def build(self):
        """A fresh dm_control.mjcf RootElement of the robot."""

    def constants(self) -> dict:
        """The robot's own figures that devices and tasks may use (WorldView.robot_constants)."""
        return {}

    def visual_meshes(self) -> dict:
        """Body name (unprefixed) -> its looks as triangles (n, 3, 3) in the body's frame, which a
        viewer draws instead of the body's collision geoms (then an overlay); {}: the geoms are its looks."""
        return {}


# -- devices --------------------------------------------------------------------------


class Device(WorldPart):
    """A sensor or an actuator: `size` values per network row, each with a label. It builds
    into each robot copy in turn."""

    Config = DeviceConfig
    size: int = 0
    labels: list[str]

    def reset(self, sim) -> None:
        """Called after the task reset each simulation to its start state."""

    def describe(self) -> dict:
        return {"name": self.name, "size": self.size, "labels": list(self.labels)}


class _OnePerPart:
    """For a device with one value per robot part its config lists, labelled by the part."""

    def __init__(self, cfg):
        super().__init__(cfg)
        self.labels = self.parts()
        self.size = len(self.labels)


class PerJoint(_OnePerPart):
    """One value per joint of cfg.joints (the robot must have them)."""

    def parts(self) -> list[str]:
        return list(self.cfg.joints)

    required_joints = parts


class PerSite(_OnePerPart):
    """One value per site of cfg.sites (the robot must have them)."""

    def parts(self) -> list[str]:
        return list(self.cfg.sites)

    required_sites = parts


class Sensor(Device, abc.ABC):
    bounds: ClassVar[tuple[float, float]] = (0.0, 1.0)  # what read can give: farsa.gym's observation space

    @abc.abstractmethod
    def read(self, sim, out: np.ndarray) -> None:
        """Write this sensor's (rows, size) values, within `bounds`, into out."""

    def kernel(self) -> Kernel | None:
        """`read` for a block: function(lo, hi, site_xpos (nsite, 3, nsim), out (size, nsim), args) fills
        out[:, lo:hi]; None: none."""
        return None


class Actuator(Device, abc.ABC):
    @abc.abstractmethod
    def write(self, sim, command: np.ndarray) -> None:
        """Apply motor-neuron outputs, (rows, size) in [0, 1], to the simulations."""

    def kernel(self) -> Kernel | None:
        """`write` for a block: function(lo, hi, command (size, nsim), ctrl (nu, nsim), args) applies
        command[:, lo:hi]; None: none."""
        return None


# -- engine ---------------------------------------------------------------------------


class Simulation(abc.ABC):
    """A batch of `nsim` simulations of one model, as one engine runs them.

    Arrays are live (nsim, ...) views that components read and write in place: qpos, qvel,
    ctrl, mocap_pos (nsim, nmocap, 3), site_xpos (nsim, nsite, 3), and failed (nsim,) bool:
    a simulation that went unstable, stopped and scored as its task's worst.
    """

    nsim: int
    threads: int  # the threads this batch steps on
    qpos: np.ndarray
    qvel: np.ndarray
    ctrl: np.ndarray
    mocap_pos: np.ndarray
    site_xpos: np.ndarray
    failed: np.ndarray

    @abc.abstractmethod
    def reset(self, qpos0: np.ndarray) -> None:
        """Every simulation back to qpos0 at rest, none failed."""

    @abc.abstractmethod
    def forward(self) -> None:
        """Recompute positions (site_xpos, ...) from qpos and mocap_pos, for every simulation."""

    @abc.abstractmethod
    def step(self, ids: np.ndarray | None = None) -> None:
        """One control step of the simulations `ids` (None: all); the others stay as they are."""

    @abc.abstractmethod
    def field(self, name: str) -> np.ndarray:
        """A live (nsim, ...) MjData field beyond the standard ones (sensordata, ...)."""

    def contacts(self, sim: int) -> list[tuple[int, int, np.ndarray, np.ndarray, float]]:
        """Simulation sim's contacts now, (geom, geom, position, normal, normal force in N) each: what a
        viewer draws. An engine without contact physics has none."""
        return []

    def run_trials(self, steps: int, sensor: Kernel, network: Kernel, actuator: Kernel, task: Kernel,
                   inputs: np.ndarray, outputs: np.ndarray) -> int | None:
        """Run up to `steps` control steps of every simulation in one compiled loop, each
        simulation on its own (read, network, write, step, then the task's kernel says whether
        it goes on), with the network's rows in inputs and outputs; return the steps run.
        None: this engine cannot (the step loop of farsa.rollout runs instead)."""
        return None


class Engine(Component, abc.ABC):
    """How simulations advance: it sets the world's options, refuses models it cannot run,
    and makes batches."""

    substeps: int = 1  # engine steps per control step (set by configure)
    # an engine that is not bitwise deterministic names the one a run's final candidates are
    # re-tested and post-evaluated on, so that the logged result is exact; None: itself
    exact_engine: ClassVar[str | None] = None

    @abc.abstractmethod
    def configure(self, arena, control_dt: float) -> None:
        """Set the world MJCF's options for this engine (timestep, integrator, ...)."""

    @abc.abstractmethod
    def check(self, model: mujoco.MjModel, fields=()) -> None:
        """Raise a FarsaError, at compile time, for a world (or MjData fields) it cannot run."""

    @abc.abstractmethod
    def start(self, model: mujoco.MjModel, nsim: int, fields=()) -> Simulation:
        """A new batch of nsim simulations, with `fields` available through Simulation.field."""


# -- network and neurons --------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class Team:
    """How many robots share a world, and how many networks one genome holds for them."""

    robots: int = 1
    networks: int = 1  # 1: every robot runs its individual's one network; robots: each its own


class Neuron(Component, abc.ABC):
    """A neuron type: how net input (and state) become an output, in [0, 1]."""

    params_per_neuron: ClassVar[int] = 0  # evolvable parameters each neuron adds (e.g. a time constant)
    param_names: ClassVar[tuple] = ()

    def decoded(self, params: np.ndarray) -> dict[str, float]:
        """One neuron's parameters (params_per_neuron genes) as activate uses them, by name."""
        return {name: float(value) for name, value in zip(self.param_names, params)}

    def __init__(self, cfg=None):
        super().__init__(cfg)

    @abc.abstractmethod
    def activate(self, net: np.ndarray, previous: np.ndarray, params: np.ndarray | None) -> np.ndarray:
        """Output from net input (P, T, n), the previous output and per-neuron params (P, 1, n, k)."""

    def kernel(self):
        """`activate` for one neuron, compiled: a numba function (net, previous, params (P, n, k), p, j) -> output,
        params[p, j] its own; None: none."""
        return None


class Network(Component, abc.ABC):
    """A controller with evolvable parameters: sensor values in, motor commands out.

    `inputs` and `outputs` label the experiment's sensor and motor values; `tags` maps a
    device's tag to (kind, indices), for hand-set circuits. Genomes are (G, num_parameters):
    G networks, each run on `copies` rows.
    """

    n_in: int
    n_out: int
    num_parameters: int  # of one network

    def __init__(self, cfg, inputs: list[str], outputs: list[str], tags: dict | None = None):
        super().__init__(cfg)
        self.inputs, self.outputs = list(inputs), list(outputs)
        self.n_in, self.n_out = len(inputs), len(outputs)

    @abc.abstractmethod
    def load(self, genomes: np.ndarray, copies: int) -> None:
        """Set the parameters of G networks (G, num_parameters), each run on `copies` rows; reset state."""

    @abc.abstractmethod
    def step(self, sensors: np.ndarray) -> np.ndarray:
        """(G * copies, n_in) sensor values, network by network -> (G * copies, n_out) motor commands."""

    def describe(self) -> dict:
        """The layers (sizes and neuron types) and the parameter blocks, as `action=compile` prints them."""
        return {"name": self.name, "layers": [{"layer": "sensors", "size": self.n_in, "neuron": "input"},
                                              {"layer": "motors", "size": self.n_out, "neuron": "?"}],
                "parameters": {"evolved": self.num_parameters}, "num_parameters": self.num_parameters}

    def hidden_state(self, row: int) -> np.ndarray:
        """The internal neurons' outputs on one row (replays and plots); none by default."""
        return np.zeros(0)

    def kernel(self) -> Kernel | None:
        """After load: `step` for a block of rows, function(lo, hi, inputs (n_in, rows), outputs (n_out,
        rows), args), keeping its state in lane-major arrays of args; None: none. Whole arrays and
        bounds, not views: a view made per call costs more than the arithmetic of a small network."""
        return None

    def neuron_labels(self) -> list[str]:
        """Every neuron a lesion or clamp can name."""
        return []

    def connections(self, row: int = 0) -> list[tuple[str, str, float | None]]:
        """(from, to, weight) of each connection of loaded network `row`, by neuron label ("sensor.0",
        "hidden.2", "motor.1"; a connection within a layer is recurrent, from the previous step); weight
        None: a connection with no weight (an RBF unit's input). What the workbench draws."""
        return []

    def neuron_parameters(self, row: int = 0) -> dict[str, dict[str, float]]:
        """label -> the parameters of that neuron of loaded network `row` (its bias, time constant,
        centre...), decoded as the network uses them. The workbench shows them on hover."""
        return {}

    def set_clamp(self, clamp: dict) -> None:
        """Fix these neurons' outputs from now on (label -> value); {} lifts every clamp."""
        if clamp:
            raise FarsaError(f"network '{self.name}' has no lesions or clamps")

    # a team: individuals x worlds x robots rows, a world's robots consecutive
    def load_team(self, params: np.ndarray, team: Team, worlds: int) -> None:
        """Load P genomes (P, team.networks * num_parameters) for P x worlds worlds of team.robots."""
        self._team = (len(params), worlds, team)
        if team.networks == 1:
            self.load(params, worlds * team.robots)  # every robot of a world: its individual's clone
        else:  # network p*N + r is robot r of individual p, run on its `worlds` worlds
            self.load(params.reshape(len(params) * team.networks, -1), worlds)

    def step_team(self, inputs: np.ndarray) -> np.ndarray:
        """(P * worlds * robots, n_in), world by world -> (same rows, n_out)."""
        individuals, worlds, team = self._team
        if team.networks == 1:
            return self.step(inputs)
        group = team.networks  # rows (individual, world, robot) -> (individual, robot, world) and back
        by_robot = inputs.reshape(individuals, worlds, group, -1).transpose(0, 2, 1, 3)
        outputs = self.step(by_robot.reshape(len(inputs), -1)).reshape(individuals, group, worlds, -1)
        return outputs.transpose(0, 2, 1, 3).reshape(len(inputs), -1)


# -- task -----------------------------------------------------------------------------


@dataclasses.dataclass
class TaskConfig(ComponentConfig):
    control_hz: float = ranged(25.0, gt=0, le=10000)  # control steps a second: sensors, network and motors once each
    # start posture (degrees) the task wants, over the robot's own
    posture: Dict[str, float] = ranged(factory=dict, ge=-360, le=360)


class Task(WorldPart, abc.ABC):
    """What the robots must do: the world's props, the devices, the trials and the fitness.

    Trials are a dict of arrays whose first axis is the trial. A curriculum is a plain
    JSON-able dict that the evolution loop carries from generation to generation (and
    checkpoints); the task reads it and says what comes next, and keeps none of it.
    """

    Config = TaskConfig
    trial_steps: int  # control steps of a whole trial
    worst_trial_fitness: ClassVar[float] = 0.0  # what an unstable simulation's trial scores
    headline: ClassVar[str]  # the key of `report` that is the task's main figure
    headline_higher_is_better: ClassVar[bool] = True  # False for a figure such as a final spread
    # other report figures a run's candidates may be ranked by (selection.rank_by), higher is better
    ranking_figures: ClassVar[tuple[str, ...]] = ()

    @property
    def control_dt(self) -> float:
        return 1.0 / self.cfg.control_hz

    def focus_sites(self) -> list[int]:
        """After bind: the sites a viewer frames, the hand first, then what it works on; [] for none."""
        return []

    def verdict_step(self) -> int:
        """The first control step (0-based) at which the trial's success is decided (the grasp: its
        hold test); before it the workbench's running terms only say what an end there would give."""
        return 0

    def team(self) -> Team:
        return Team()

    @abc.abstractmethod
    def devices(self) -> tuple[list, list]:
        """The sensor entries and the actuator entries (config dicts with a `name`), in network order."""

    @abc.abstractmethod
    def training_trials(self, rng: np.random.Generator, curriculum: dict) -> dict:
        """One generation's trials, drawn from rng, at this curriculum."""

    def selection_trials(self, rng: np.random.Generator, curriculum: dict, rank_by: str | None = None) -> dict:
        """The fixed trials a run's candidates are re-tested on (farsa.runs.selection), ranked by
        `rank_by` (one of ranking_figures; None: the headline)."""
        return self.training_trials(rng, curriculum)

    @abc.abstractmethod
    def post_evaluation_trials(self) -> dict:
        """The fixed trials a champion is post-evaluated on. A task may add a stricter second pass
        of them, flagged per trial by its score's details["retest"]: the post-evaluation's fitness
        counts the first pass only, and the task's report says what the retest adds."""

    @abc.abstractmethod
    def reset(self, sim, trials: dict, individuals: int) -> None:
        """Put each simulation at its trial's start (trials repeat for each individual)."""

    def step(self, sim, step: int) -> None:
        """After each control step: record what the fitness needs."""

    def still_running(self, sim, step: int) -> np.ndarray | None:
        """After Task.step: the simulations to keep stepping, or None for all (an early end)."""
        return None

    def kernel(self) -> Kernel | None:
        """After reset: `step` and `still_running` for a block, function(lo, hi, qpos (nq, nsim), step,
        going (nsim,) int64 flags, args) sets going[b] to 0 for each simulation that ends; None: none (a task that
        records per step needs one to be fused)."""
        return None

    @abc.abstractmethod
    def score(self, sim, trials: dict, curriculum: dict) -> tuple[np.ndarray, dict]:
        """Per-simulation fitness (B,) and details (each (B,))."""

    @abc.abstractmethod
    def report(self, details: dict) -> dict:
        """The post-evaluation figures from one individual's details (each (T,)); has `headline`."""

    def initial_curriculum(self) -> dict:
        return {}

    def next_curriculum(self, curriculum: dict, fitness: np.ndarray, per_trial: np.ndarray, details: dict) -> dict:
        """The curriculum after a generation scored fitness (P,), per_trial and details (P, T)."""
        return curriculum



# -- algorithm ------------------------------------------------------------------------


@dataclasses.dataclass
class AlgorithmConfig(ComponentConfig):
    generations: int = ranged(1000, ge=1, le=10**8)  # how many generations a run evolves
    weight_range: float = ranged(5.0, gt=0, le=1e6)  # parameters lie in [-weight_range, weight_range]


class Algorithm(Component, abc.ABC):
    """Ask/tell over an explicit state value (as evosax does).

    A state is a dict of numpy arrays and JSON-able values, stored as it is in
    checkpoint.npz: `init` makes the first, `ask` and `tell` return the next. Every state
    holds `best_params` (the best individual of the last generation told, or None) and
    `best_fitness`. Parameters lie in [-weight_range, weight_range]; higher fitness is better.
    """

    Config = AlgorithmConfig

    def __init__(self, cfg, num_parameters: int):
        super().__init__(cfg)
        self.num_parameters = num_parameters

    @staticmethod
    def validate(cfg) -> None:
        """Raise a FarsaError for settings that break a rule between keys (called at compile time); each
        key's own range is its Config field's (farsa.ranges), checked when the config is composed."""

    @abc.abstractmethod
    def init(self, seed: np.random.SeedSequence) -> dict:
        """The state before the first generation."""

    @abc.abstractmethod
    def ask(self, state: dict) -> tuple[np.ndarray, dict]:
        """(P, n) parameters to evaluate, and the state that awaits their fitness."""

    @abc.abstractmethod
    def tell(self, state: dict, fitness: np.ndarray) -> dict:
        """The state after the asked individuals scored fitness (P,)."""

    def logged(self, state: dict) -> dict:
        """JSON-able values of a told state for the generation's log record (e.g. a mutation rate)."""
        return {}

    def candidates(self, state: dict) -> np.ndarray:
        """(K, n) parameters worth re-testing at the end of a run; the last best by default."""
        return np.asarray(state["best_params"])[None]

    def describe(self) -> dict:
        return {"name": self.name, "generations": self.cfg.generations}


# -- optional abilities: a component that has one derives from it beside its kind's base ------


class WithGradient(abc.ABC):
    """A network that gives the gradient of its squared error: what algorithm=backprop trains."""

    @abc.abstractmethod
    def squared_error_gradient(self, genome: np.ndarray, inputs: np.ndarray, targets: np.ndarray) -> tuple[float, np.ndarray]:
        """The squared error of one genome's motors against targets (N, n_out), summed over the
        motors and averaged over N rows of inputs (N, n_in) taken one by one, and its gradient
        (num_parameters,)."""


class WithTeacher(abc.ABC):
    """A task with a hand-written controller that does it: tests, benchmarks, backprop's teacher."""

    @abc.abstractmethod
    def scripted_controller(self, trials: dict, actuators: list) -> Callable:
        """A controller for these trials through these (bound) actuators, called as
        controller(step, inputs, sim) and returning the commands (rows, sum of the actuators'
        sizes) in [0, 1]; `sim` is the Simulation being stepped, read-only. The task knows the
        world from `bind`."""


class WithObjectives(abc.ABC):
    """A task that scores several objectives, for a multi-objective algorithm (without: the fitness alone)."""

    @abc.abstractmethod
    def objectives(self, per_trial: np.ndarray, details: dict) -> dict[str, np.ndarray]:
        """Per-individual objectives (P,), each maximised, from a generation's per_trial fitness and
        details (each (P, T))."""


class Learns(abc.ABC):
    """An algorithm that learns from the task's teacher (WithTeacher) before each ask, on a network
    WithGradient (algorithm=backprop)."""

    @abc.abstractmethod
    def learn(self, state: dict, network: WithGradient, inputs: np.ndarray, targets: np.ndarray) -> dict:
        """The state after learning the teacher's commands `targets` (N, n_out) for `inputs` (N, n_in)."""


class MultiObjective(abc.ABC):
    """An algorithm told each individual's objectives besides its fitness (algorithm=nsga2)."""

    @abc.abstractmethod
    def tell_objectives(self, state: dict, fitness: np.ndarray, objectives: dict) -> dict:
        """The state after the asked individuals scored fitness (P,) and objectives (each (P,))."""

    @abc.abstractmethod
    def front(self, state: dict) -> dict | None:
        """The state's Pareto front for the run log ({"objectives", "front"}), or None before one."""


class WithDescriptors(abc.ABC):
    """A task that describes each individual's behaviour in a few numbers, for quality-diversity
    algorithms (an archive of the best individual per kind of behaviour)."""

    @abc.abstractmethod
    def descriptor_space(self) -> list[tuple[str, float, float]]:
        """Each descriptor's name and bounds: [(name, low, high), ...]."""

    @abc.abstractmethod
    def descriptors(self, per_trial: np.ndarray, details: dict) -> np.ndarray:
        """(P, D) descriptors, within their bounds, from a generation's per_trial fitness and details."""


class QualityDiversity(abc.ABC):
    """An algorithm that keeps an archive over the task's behaviour descriptors (WithDescriptors)."""

    @abc.abstractmethod
    def tell_descriptors(self, state: dict, fitness: np.ndarray, descriptors: np.ndarray, space: list) -> dict:
        """The state after the asked individuals scored fitness (P,) and descriptors (P, D) in `space`."""

    @abc.abstractmethod
    def archive(self, state: dict) -> dict:
        """The archive for the run log's /farsa/archive: names, bounds, cells, and each elite's fitness and descriptors."""

    @abc.abstractmethod
    def elites(self, state: dict) -> np.ndarray:
        """(K, n) the archive's genomes, in archive()'s order: what test.cell and the workbench run."""


# -- evaluator ------------------------------------------------------------------------


@dataclasses.dataclass
class EvaluatorConfig(ComponentConfig):
    name: str = "local"


@dataclasses.dataclass
class Evaluation:
    """A batch's result, end to end (the rollout, an evaluator, Experiment.evaluate): fitness per
    individual (P,), per trial (P, T), the task's details (each (P, T)), and the simulation steps
    run (early-ended ones not counted). It unpacks and indexes as (fitness, per_trial, details), as
    Experiment.evaluate's callers have always taken it."""

    fitness: np.ndarray
    per_trial: np.ndarray
    details: dict
    steps_run: int = 0

    def __iter__(self):
        return iter((self.fitness, self.per_trial, self.details))

    def __getitem__(self, index):
        return (self.fitness, self.per_trial, self.details)[index]

    def __len__(self) -> int:
        return 3


# evaluates (params, trials, curriculum) in this process
EvaluateHere = Callable[[np.ndarray, dict, dict], Evaluation]


class Evaluator(Component, abc.ABC):
    """Where a batch of evaluations runs: in this process, or spread over workers.

    `evaluate` must return exactly what `here` returns for the same arguments: every
    simulation's result depends only on its own genome and trial, so any split of the
    (individuals x trials) batch, gathered back in order, is bit-identical.
    """

    Config = EvaluatorConfig

    def start(self, config_yaml: str, here: EvaluateHere) -> None:
        """Get ready to evaluate the experiment whose resolved config is `config_yaml` (a worker
        compiles its own from it); `here` evaluates in this process. Called before evolution
        installs its signal handlers, and again before any evaluation: it must be idempotent."""
        self.here = here

    @abc.abstractmethod
    def evaluate(self, params: np.ndarray, trials: dict, curriculum: dict) -> Evaluation:
        """The batch's Evaluation (start has been called)."""

    def close(self) -> None:
        """Release the workers (the end of a run)."""

    def describe(self) -> dict:
        return {"name": self.name}


# the base each registered kind must derive from
# -- logger ------------------------------------------------------------------------------


@dataclasses.dataclass
class LoggerConfig(ComponentConfig):
    name: str = ""


class Logger(Component, abc.ABC):
    """A mirror of the run log in an experiment tracker (TensorBoard, W&B, MLflow): the
    generation records and the post-evaluation, as the run writes them. run.mcap stays the
    record; a mirror that fails is warned about once and dropped (farsa.runlog.Mirror)."""

    Config = LoggerConfig

    @abc.abstractmethod
    def start(self, run_dir, run_name: str, config: dict, resumed: bool) -> None:
        """Open the tracker's run for `run_dir` (again, continuing it, where `resumed`)."""

    @abc.abstractmethod
    def generation(self, step: int, values: dict[str, float]) -> None:
        """One generation's numbers (its /farsa/generation record's), at step = the generation."""

    @abc.abstractmethod
    def post_evaluation(self, step: int, values: dict[str, float]) -> None:
        """The post-evaluation's numbers (its headline and the task's other figures)."""

    @abc.abstractmethod
    def close(self) -> None:
        """Flush and close the tracker's run."""


BASES = {"robot": Robot, "sensor": Sensor, "actuator": Actuator, "network": Network, "neuron": Neuron,
         "algorithm": Algorithm, "task": Task, "engine": Engine, "evaluator": Evaluator, "logger": Logger}
