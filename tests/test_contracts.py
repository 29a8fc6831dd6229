"""Contract tests: every registered component, of every kind, keeps the contract of its kind.

Parametrized over registry.available(kind): a component is tested the moment it is
registered, and the shipped presets (conf/experiment/*.yaml) are what puts it to work.
"""

import dataclasses
import functools
import importlib.resources
import inspect
import re

import numpy as np
import pytest
from omegaconf import OmegaConf

import farsa
from farsa import config, interfaces, registry
from farsa.runs import checkpoint
from farsa.errors import FarsaError
from farsa.schema import component_config

GROUP_KINDS = ("robot", "task", "network", "algorithm", "engine", "evaluator")


def components(*kinds):
    return [(kind, name) for kind in kinds for name in registry.available(kind)]


def ids(pairs):
    return [f"{kind}-{name}" for kind, name in pairs]


@functools.lru_cache(maxsize=None)
def preset_config(preset: str):
    return farsa.compose([f"+{config.PRESET_GROUP}={preset}"])


PRESETS = config.groups()[config.PRESET_GROUP]


def uses(preset: str) -> dict[str, set[str]]:
    """The components a preset's config names, by kind."""
    cfg = preset_config(preset)
    sensors, actuators = registry.lookup("task", cfg.task.name)(component_config("task", cfg.task, "task")[1]).devices()
    return {"robot": {cfg.robot.name}, "task": {cfg.task.name}, "network": {cfg.network.name},
            "algorithm": {cfg.algorithm.name}, "engine": {cfg.engine.name}, "neuron": {cfg.network.get("neuron", "")},
            "sensor": {e["name"] for e in sensors}, "actuator": {e["name"] for e in actuators}}


def short(experiment, trials=2, steps=8):
    """A couple of the experiment's own training trials, a few steps long."""
    experiment.task.trial_steps = steps
    drawn = experiment.training_trials(np.random.default_rng(0))
    return {key: np.asarray(value)[:trials] for key, value in drawn.items()}


def compiled(preset: str, *overrides):
    return farsa.compile(farsa.compose([f"+{config.PRESET_GROUP}={preset}", *overrides]))


# -- every kind -----------------------------------------------------------------------
@pytest.mark.parametrize("kind, name", components(*registry.KINDS), ids=ids(components(*registry.KINDS)))
def test_every_component_derives_from_the_base_of_its_kind_and_is_complete(kind, name):
    cls = registry.lookup(kind, name)
    assert issubclass(cls, interfaces.BASES[kind])
    assert not inspect.isabstract(cls), f"{name} leaves abstract: {sorted(cls.__abstractmethods__)}"
    assert dataclasses.is_dataclass(cls.Config)
    if kind != "neuron":  # a neuron is chosen by name inside its network's options
        assert OmegaConf.structured(cls.Config).name == name  # the schema's default name is the registered one


@pytest.mark.parametrize("kind, name", components(*GROUP_KINDS), ids=ids(components(*GROUP_KINDS)))
def test_every_group_component_has_its_yaml(kind, name):
    yaml = importlib.resources.files(config.CONFIG_MODULE) / kind / f"{name}.yaml"
    assert yaml.is_file(), f"conf/{kind}/{name}.yaml is missing"
    assert OmegaConf.create(yaml.read_text()).name == name


# engine=warp runs any dynamic preset on a GPU (one override); a preset of its own could not run without one.
# A network other than the presets' is one override away too (network=rbf): the networks' test below evolves each.
USED = [used for used in components("robot", "task", "sensor", "actuator", "network", "engine")
        if used != ("engine", "warp") and not (used[0] == "network" and used[1] != "layered")]


@pytest.mark.parametrize("kind, name", USED, ids=ids(USED))
def test_every_component_is_put_to_work_by_a_shipped_preset(kind, name):
    assert any(name in uses(p)[kind] for p in PRESETS), f"no conf/{config.PRESET_GROUP}/*.yaml uses {kind} {name}"


# -- tasks ----------------------------------------------------------------------------
@pytest.mark.parametrize("preset", PRESETS)
def test_every_preset_runs_random_motors_and_genomes_with_readings_in_0_1(preset):
    experiment = compiled(preset)
    trials = short(experiment)
    seen = []

    def random_motors(step, inputs, sim):
        seen.append(inputs.copy())
        return np.random.default_rng(step).random((len(inputs), experiment.network.n_out))

    _, per_trial, details = experiment.evaluate(None, trials, controller=random_motors)
    assert per_trial.shape == (1, 2) and np.all(np.isfinite(per_trial))
    inputs = np.array(seen)  # one network row per robot in each world
    assert inputs.shape == (8, 2 * experiment.robot_count, experiment.network.n_in)
    for sensor, sl in zip(experiment.sensors, experiment.rollout.sensor_slices):
        assert np.all((inputs[..., sl] >= 0) & (inputs[..., sl] <= 1)), f"sensor {sensor.name} reads outside [0, 1]"
    fitness, per_trial, details = experiment.evaluate(np.zeros((2, experiment.num_parameters)), trials)
    assert fitness.shape == (2,) and np.all(np.isfinite(fitness)) and details["unstable"].shape == (2, 2)


TASKS = components("task")


@pytest.mark.parametrize("kind, name", TASKS, ids=ids(TASKS))
def test_every_task_has_presets_a_headline_and_a_curriculum_value(kind, name):
    presets = [p for p in PRESETS if name in uses(p)["task"]]
    assert presets
    experiment = compiled(presets[0])
    task = experiment.task
    curriculum = task.initial_curriculum()
    assert OmegaConf.create({"c": curriculum}) is not None  # a plain value: it goes to JSON and back
    trials = short(experiment)
    fitness, per_trial, details = experiment.evaluate(np.zeros((2, experiment.num_parameters)), trials, curriculum=curriculum)
    report = task.report({k: v[0] for k, v in details.items()})
    assert isinstance(report[task.headline], float)
    following = task.next_curriculum(curriculum, fitness, per_trial, details)
    assert following.keys() == curriculum.keys() and task.initial_curriculum() == curriculum  # no hidden state moved


def test_a_task_with_no_preset_for_a_robot_names_the_robots_it_runs_on():
    with pytest.raises(FarsaError, match=r"^task 'reach_grasp' has no preset for robot 'marxbot'; it runs on: icub \("):
        farsa.compose(["+robot=marxbot", "+task=reach_grasp"])


# -- robots ---------------------------------------------------------------------------
ROBOTS = components("robot")


@pytest.mark.parametrize("kind, name", ROBOTS, ids=ids(ROBOTS))
def test_every_robot_builds_a_fresh_tree_that_mujoco_compiles(kind, name):
    import mujoco

    cls, cfg = component_config("robot", preset_config(next(p for p in PRESETS if name in uses(p)["robot"])).robot, "robot")
    robot = cls(cfg)
    first, second = robot.build(), robot.build()
    assert first is not second
    model = mujoco.MjModel.from_xml_string(first.to_xml_string())
    assert model.nbody > 1 and model.njnt >= 1
    assert isinstance(robot.constants(), dict)


# -- engines --------------------------------------------------------------------------
# engine=warp compiles MuJoCo Warp's kernels for every preset's world (minutes on a CPU): a slow case
ENGINES = [pytest.param(kind, name, marks=pytest.mark.slow) if name == "warp" else (kind, name) for kind, name in components("engine")]


@pytest.mark.parametrize("kind, name", ENGINES, ids=ids(components("engine")))
def test_every_engine_steps_only_the_simulations_it_is_told(kind, name):
    here = []
    if name == "warp":
        warp = pytest.importorskip("warp", reason='engine=warp needs pip install -e ".[gpu]"')
        here = [] if warp.is_cuda_available() else ["engine.device=cpu"]  # MuJoCo Warp's CPU device, without a GPU
    accepted = []
    for preset in PRESETS:
        try:
            accepted.append(compiled(preset, f"engine={name}", *here))
        except FarsaError as err:
            # refused in one line that names the engine and the one to use
            assert re.match(f"engine={name}[ :]", str(err)) and "engine=dynamic" in str(err) and "\n" not in str(err)
    assert accepted, f"engine {name} runs none of the shipped presets"
    for experiment in accepted:
        sim = experiment.engine.start(experiment.model, 3, experiment.fields)
        assert isinstance(sim, interfaces.Simulation) and sim.nsim == 3
        assert sim.qpos.shape == (3, experiment.model.nq) and sim.ctrl.shape == (3, experiment.model.nu)
        assert sim.site_xpos.shape == (3, experiment.model.nsite, 3) and sim.failed.shape == (3,)
        sim.reset(experiment.qpos0)
        sim.forward()
        np.testing.assert_array_equal(sim.qpos, np.tile(experiment.qpos0, (3, 1)))
        low, high = experiment.model.actuator_ctrlrange.T
        sim.ctrl[:] = np.where(experiment.model.actuator_ctrllimited, (low + high) / 2 + 0.3 * (high - low) / 2, 0.5)
        for _ in range(5):
            sim.step(np.array([0, 2]))
        np.testing.assert_array_equal(sim.qpos[1], experiment.qpos0)  # not told to step: untouched
        assert not np.array_equal(sim.qpos[0], experiment.qpos0) and np.array_equal(sim.qpos[0], sim.qpos[2])


# -- networks and neurons -------------------------------------------------------------
NETWORKS = components("network")


@pytest.mark.parametrize("kind, name", NETWORKS, ids=ids(NETWORKS))
def test_every_network_evolves_on_the_reach_preset(kind, name):
    overrides = ["+robot=icub", "+task=reach", f"network={name}", "task.trials=20", "algorithm.generations=25"]
    mean = [g["mean"] for g in farsa.compile(farsa.compose(overrides)).evolve(post_evaluate=False)["history"]]
    assert np.mean(mean[-3:]) > 2 * mean[0]


@pytest.mark.parametrize("kind, name", NETWORKS, ids=ids(NETWORKS))
def test_every_network_maps_each_row_by_its_own_genome_into_0_1(kind, name):
    yaml = OmegaConf.create((importlib.resources.files(config.CONFIG_MODULE) / "network" / f"{name}.yaml").read_text())
    yaml.pop("defaults", None)
    cls, cfg = component_config("network", yaml, "network")
    network = cls(cfg, ["s:a", "s:b", "s:c"], ["m:x", "m:y"], {})
    assert network.n_in == 3 and network.n_out == 2 and network.num_parameters > 0
    rng = np.random.default_rng(0)
    genomes = rng.uniform(-5, 5, (3, network.num_parameters))
    inputs = np.repeat(rng.random((1, 3)), 12, axis=0)
    network.load(genomes, 4)  # 3 networks x 4 rows, the same inputs everywhere
    out = network.step(inputs)
    assert out.shape == (12, 2) and np.all((out >= 0) & (out <= 1))
    rows = out.reshape(3, 4, 2)
    assert np.all(rows == rows[:, :1]) and not np.allclose(rows[0], rows[1])  # rows follow their genome
    team = interfaces.Team(robots=2, networks=2)  # a heterogeneous pair: robot 1 runs genome 0's second half
    network.load_team(np.concatenate([genomes[:1], genomes[1:2]], axis=1), team, worlds=2)
    paired = network.step_team(np.repeat(inputs[:1], 4, axis=0)).reshape(2, 2, 2)  # (world, robot, out)
    np.testing.assert_allclose(paired[:, 0], np.repeat(rows[0, :1], 2, axis=0))
    np.testing.assert_allclose(paired[:, 1], np.repeat(rows[1, :1], 2, axis=0))


NEURONS = components("neuron")


@pytest.mark.parametrize("kind, name", NEURONS, ids=ids(NEURONS))
def test_every_neuron_outputs_0_1_of_the_right_shape(kind, name):
    neuron = registry.lookup(kind, name)(None)
    net = np.random.default_rng(0).normal(scale=10, size=(2, 3, 4))
    params = np.random.default_rng(1).uniform(-5, 5, (2, 1, 4, neuron.params_per_neuron)) if neuron.params_per_neuron else None
    out = neuron.activate(net, np.full((2, 3, 4), 0.5), params)
    assert out.shape == net.shape and np.all((out >= 0) & (out <= 1))
    kernel = neuron.kernel()  # the fused loop's one-neuron version, where there is one, agrees
    if kernel is not None:
        each = params if params is not None else np.zeros((2, 1, 4, 0))
        one = [[[kernel(net[p, t, i], 0.5, each[:, 0], p, i) for i in range(4)] for t in range(3)] for p in range(2)]
        np.testing.assert_allclose(one, out, rtol=1e-12, atol=1e-15)


# -- algorithms -----------------------------------------------------------------------
ALGORITHMS = components("algorithm")


@pytest.mark.parametrize("kind, name", ALGORITHMS, ids=ids(ALGORITHMS))
def test_every_algorithm_improves_and_resumes_bit_for_bit_from_its_checkpointed_state(kind, name, tmp_path):
    # novelty search improves fitness only when it counts it (pure novelty ignores it: test_quality_diversity)
    extra = {"objectives": "novelty_fitness"} if name == "novelty" else {}
    cls, cfg = component_config("algorithm", {"name": name, "generations": 12, **extra}, "algorithm")
    target = np.linspace(-2, 2, 10)

    def fitness(params):
        return -np.square(params - target).sum(axis=1)

    class Quadratic:  # a supervised algorithm's network: the same bowl, as an error and its gradient
        @staticmethod
        def squared_error_gradient(genome, inputs, targets):
            return float(np.square(genome - target).sum()), 2.0 * (genome - target)

    pairs = np.zeros((600, 1)), np.zeros((600, 1))  # rows to batch over (the bowl ignores them)

    def run(resume_every: int | None):
        algorithm = cls(cfg, 10)
        state = algorithm.init(np.random.SeedSequence(5))
        asked_all, bests = [], []
        for generation in range(12):
            if resume_every and generation % resume_every == 0:  # a fresh process: only the checkpoint survives
                checkpoint.save(tmp_path, {"algorithm": state})
                algorithm, state = cls(cfg, 10), checkpoint.load(tmp_path)["algorithm"]
            if issubclass(cls, interfaces.Learns):
                state = algorithm.learn(state, Quadratic, *pairs)
            params, state = algorithm.ask(state)
            assert params.ndim == 2 and params.shape[1] == 10
            assert np.all(np.abs(params) <= cfg.weight_range)
            if issubclass(cls, interfaces.QualityDiversity):  # described by its first two genes, in their bounds
                space = [("gene0", -cfg.weight_range, cfg.weight_range), ("gene1", -cfg.weight_range, cfg.weight_range)]
                state = algorithm.tell_descriptors(state, fitness(params), params[:, :2], space)
            else:
                state = algorithm.tell(state, fitness(params))
            asked_all.append(params)
            bests.append(state["best_fitness"])
            assert state["best_fitness"] == fitness(np.atleast_2d(state["best_params"]))[0]
        return asked_all, bests

    whole, bests = run(None)
    resumed, _ = run(3)
    for a, b in zip(whole, resumed):
        np.testing.assert_array_equal(a, b)
    assert max(bests[-3:]) > bests[0]


def test_an_optional_ability_is_declared_and_its_absence_refused_by_name():
    """Abilities are small interfaces a component derives from (interfaces.WithTeacher, ...), not
    methods every base carries: the core asks isinstance, and a missing one is named at compile time."""
    from farsa.errors import FarsaError

    with_teacher = [name for name in registry.available("task") if issubclass(registry.lookup("task", name), interfaces.WithTeacher)]
    assert with_teacher == ["reach", "reach_grasp"]
    assert issubclass(registry.lookup("algorithm", "nsga2"), interfaces.MultiObjective)
    assert issubclass(registry.lookup("algorithm", "backprop"), interfaces.Learns)
    assert not hasattr(interfaces.Task, "scripted_controller") and not hasattr(interfaces.Network, "squared_error_gradient")
    with pytest.raises(FarsaError, match="task=phototaxis has none .tasks with one: reach, reach_grasp."):
        farsa.compile(farsa.compose(["+robot=khepera", "+task=phototaxis", "algorithm=backprop"]))
    with pytest.raises(FarsaError, match="network=rbf: it has no gradient .networks with one: layered."):
        farsa.compile(farsa.compose(["+robot=icub", "+task=reach", "algorithm=backprop", "network=rbf"]))
