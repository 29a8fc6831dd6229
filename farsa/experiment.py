"""The experiment compiler: a composed config in, one runnable Experiment out.

It looks every named component up in the registry, compiles the world (farsa.world),
lays out the network for the task's team, binds every component to a read-only view of
the compiled world, and runs evaluations through farsa.rollout.
"""

from __future__ import annotations

import time
import types

import numpy as np
from omegaconf import DictConfig

from . import registry
from .errors import FarsaError
from .interfaces import Evaluation, Learns, QualityDiversity, WithDescriptors, WithGradient, WithTeacher, WorldView
from .rollout import Rollout
from .schema import component_config
from .world import compile_world


def _providers(parts) -> dict[str, tuple]:
    found: dict[str, list] = {}
    for part in parts:
        for name in part.provides:
            found.setdefault(name, []).append(part)
    return {name: tuple(parts) for name, parts in found.items()}


class Experiment:
    """A compiled experiment: model, devices, network, task and how to evaluate them."""

    def __init__(self, cfg: DictConfig):
        registry.load_builtins()
        from .config import check_ranges

        check_ranges(cfg)  # a config built in Python, or read back from a run, meets its ranges as a composed one does
        self.cfg = cfg
        robot_cls, robot_cfg = component_config("robot", cfg.robot, "robot")
        task_cls, task_cfg = component_config("task", cfg.task, "task")
        engine_cls, engine_cfg = component_config("engine", cfg.engine, "engine")
        self.robot, self.task, self.engine = robot_cls(robot_cfg), task_cls(task_cfg), engine_cls(engine_cfg)
        sensor_entries, actuator_entries = self.task.devices()
        self.sensors = [c(k) for c, k in (component_config("sensor", e, f"sensors[{i}]") for i, e in enumerate(sensor_entries))]
        self.actuators = [c(k) for c, k in (component_config("actuator", e, f"actuators[{i}]") for i, e in enumerate(actuator_entries))]
        self.devices = self.sensors + self.actuators
        self.world = compile_world(self.robot, self.task, self.sensors, self.actuators, self.engine)
        self.team = self.task.team()
        network_cls, network_cfg = component_config("network", cfg.network, "network")
        self.network = network_cls(
            network_cfg,
            [f"{s.name}:{label}" for s in self.sensors for label in s.labels],
            [f"{a.name}:{label}" for a in self.actuators for label in a.labels],
            self._tags(),
        )
        self.num_parameters = self.network.num_parameters * self.team.networks
        self.algorithm_cls, self.algorithm_cfg = component_config("algorithm", cfg.algorithm, "algorithm")
        self.algorithm_cls.validate(self.algorithm_cfg)
        name = cfg.algorithm.name
        if issubclass(self.algorithm_cls, Learns):  # what it cannot learn from fails here, before any simulation
            _require(self.task, "task", WithTeacher, f"algorithm={name} learns from the task's teacher; task={self.task.name} has none")
            _require(self.network, "network", WithGradient,
                     f"algorithm={name} cannot train network={self.network.name}: it has no gradient")
            self.network.squared_error_gradient(np.zeros(self.network.num_parameters), np.zeros((1, self.network.n_in)),
                                                np.zeros((1, self.network.n_out)))
        if issubclass(self.algorithm_cls, QualityDiversity):
            _require(self.task, "task", WithDescriptors,
                     f"algorithm={name} keeps an archive over behaviour descriptors; task={self.task.name} declares none", "them")
        if cfg.get("log") and cfg.log.behaviours:
            _require(self.task, "task", WithDescriptors,
                     f"log.behaviours=true logs each individual's behaviour descriptors; task={self.task.name} declares none", "them")
        # where evaluations run; a run logged before evaluators existed ran here
        evaluator_cls, evaluator_cfg = component_config("evaluator", cfg.get("evaluator") or {"name": "local"}, "evaluator")
        self.evaluator = evaluator_cls(evaluator_cfg)
        world = self.world
        self.view = WorldView(
            model=self.model, control_dt=world.control_dt, robot_count=self.team.robots, prefixes=world.prefixes,
            qpos0=world.qpos0, driven_joints=world.driven_joints, robot_name=self.robot.name,
            robot_base_pos=tuple(self.robot.cfg.base_pos), robot_constants=types.MappingProxyType(self.robot.constants()),
            providers=types.MappingProxyType(_providers([self.task, *self.devices])),
        )
        rank_by = cfg.get("selection", {}).get("rank_by")
        if rank_by is not None and rank_by not in self.task.ranking_figures:
            offered = " | ".join(["null", *self.task.ranking_figures])
            raise FarsaError(f"selection.rank_by={rank_by}: task={self.task.name} ranks candidates by {offered} "
                             f"(null: its headline, {self.task.headline})")
        for part in [self.task, *self.devices]:
            part.bind(self.view)
        self.fields = sorted({f for part in [self.task, *self.devices] for f in part.fields})
        self.engine.check(self.model, self.fields)
        self.rollout = Rollout(self.task, self.sensors, self.actuators, self.network, self.team, world.qpos0)
        self.simulation = None  # the population's batch, kept while its size stays the same
        self._config_yaml = None  # the resolved config an evaluator's workers compile, made once

    @property
    def model(self):
        return self.world.model

    @property
    def xml(self) -> str:
        return self.world.xml

    @property
    def qpos0(self) -> np.ndarray:
        return self.world.qpos0

    @property
    def control_dt(self) -> float:
        return self.world.control_dt

    @property
    def robot_count(self) -> int:
        return self.team.robots

    def qualified(self, name: str) -> str:
        return self.view.qualified(name)

    def _tags(self) -> dict:
        tags = {}
        for kind, devices in (("sensor", self.sensors), ("actuator", self.actuators)):
            start = 0
            for device in devices:
                if device.cfg.tag:
                    tags[device.cfg.tag] = (kind, list(range(start, start + device.size)))
                start += device.size
        return tags

    # -- evaluate -------------------------------------------------------------------
    def training_trials(self, rng: np.random.Generator, curriculum: dict | None = None) -> dict:
        return self.task.training_trials(rng, self.task.initial_curriculum() if curriculum is None else curriculum)

    def start_evaluator(self) -> None:
        """Get the evaluator ready (its workers started), once; evaluate calls it too."""
        from .config import resolved_yaml

        if self._config_yaml is None:
            self._config_yaml = resolved_yaml(self.cfg)
        self.evaluator.start(self._config_yaml, self.evaluate_here)

    def evaluate(self, params: np.ndarray | None, trials: dict, controller=None, observer=None, curriculum: dict | None = None,
                 simulation=None) -> Evaluation:
        """Run P individuals on every trial at once (see Rollout.run for controller and observer).

        curriculum: the one the trials were drawn at (default: the task's first).
        simulation: a batch of the right size to run on (default: the population's own).
        Returns an Evaluation: the fitness per individual (P,), per trial (P, T), the task's details
        (each (P, T)), and the simulation steps run; it unpacks as (fitness, per_trial, details).
        The evaluator (evaluator=...) runs it, except with a controller, an observer or a
        simulation given, which watch or drive the steps here.
        """
        params = np.zeros((1, self.num_parameters)) if controller is not None else np.atleast_2d(params)
        if params.shape[1] != self.num_parameters:
            raise FarsaError(f"genomes have {params.shape[1]} parameters; this experiment takes {self.num_parameters}")
        curriculum = self.task.initial_curriculum() if curriculum is None else curriculum
        if controller is None and observer is None and simulation is None:
            self.start_evaluator()
            return self.evaluator.evaluate(params, trials, curriculum)
        return self.evaluate_here(params, trials, curriculum, controller, observer, simulation)

    def evaluate_here(self, params: np.ndarray, trials: dict, curriculum: dict, controller=None, observer=None,
                      simulation=None) -> Evaluation:
        """evaluate in this process."""
        nsim = len(params) * len(next(iter(trials.values())))
        if simulation is None:
            if self.simulation is None or self.simulation.nsim != nsim:
                self.simulation = self.engine.start(self.model, nsim, self.fields)
            simulation = self.simulation
        return self.rollout.run(simulation, params, trials, curriculum, controller, observer)

    def post_evaluate(self, params: np.ndarray, trials: dict | None = None, curriculum: dict | None = None) -> dict:
        """The task's report for one individual over its post-evaluation set."""
        trials = trials or self.task.post_evaluation_trials()
        started = time.perf_counter()
        _, per_trial, details = self.evaluate(np.atleast_2d(params)[:1], trials, curriculum=curriculum)
        headline = details["retest"][0] == 0 if "retest" in details else slice(None)
        report = self.task.report({k: v[0] for k, v in details.items()})
        return {"fitness": float(per_trial[0, headline].sum()), "wall_s": round(time.perf_counter() - started, 3)} | report

    def demonstrations(self, trials: dict, curriculum: dict | None = None):
        """What the task's teacher (Task.scripted_controller) commands at every step of every trial
        as it drives them: (inputs (N, n_in), targets (N, n_out)), for algorithm=backprop."""
        if not isinstance(self.task, WithTeacher):
            raise FarsaError(f"task={self.task.name} has no teacher (WithTeacher.scripted_controller)")
        teacher = self.task.scripted_controller(trials, self.actuators)
        if self.team.networks != 1:
            raise FarsaError(f"algorithm=backprop trains one network; task={self.task.name} evolves {self.team.networks}")
        inputs, targets = [], []

        def controller(step, sensed, sim):
            taught = teacher(step, sensed, sim)
            inputs.append(sensed.copy())
            targets.append(np.array(taught, dtype=float))
            return taught

        self.evaluate(None, trials, controller=controller, curriculum=curriculum)
        return np.concatenate(inputs), np.concatenate(targets)

    def exact(self) -> "Experiment":
        """This experiment, or, where its engine is not bitwise deterministic, the same one on
        the engine it names (Engine.exact_engine), for the results a run logs as final."""
        if self.engine.exact_engine is None:
            return self
        if getattr(self, "_exact", None) is None:
            from omegaconf import OmegaConf

            from .config import engine_config

            cfg = OmegaConf.create(OmegaConf.to_container(self.cfg, resolve=True))
            exact = engine_config(self.engine.exact_engine)
            for key in exact:  # the options the engines share (timestep, substeps, integrator, ...) carry over
                if key != "name" and key in cfg.engine:
                    exact[key] = cfg.engine[key]
            cfg.engine, cfg.evaluator = exact, {"name": "local"}
            self._exact = Experiment(cfg)
        return self._exact

    def make_algorithm(self):
        return self.algorithm_cls(self.algorithm_cfg, self.num_parameters)

    # -- describe -------------------------------------------------------------------
    def describe(self) -> dict:
        return {
            "robot": self.robot.describe() | {"driven_joints": list(self.world.driven_joints),
                                              "welded_joints": list(self.world.welded_joints)},
            "engine": self.engine.describe(),
            "task": self.task.describe(),
            "sensors": [s.describe() for s in self.sensors],
            "actuators": [a.describe() for a in self.actuators],
            "network": self.network.describe(),
            "num_parameters": self.num_parameters,
            "algorithm": self.make_algorithm().describe(),
            "evaluator": self.evaluator.describe(),
            "model": {"nbody": self.model.nbody, "njnt": self.model.njnt, "nu": self.model.nu, "ngeom": self.model.ngeom},
        }

    def evolve(self, run_dir=None, **kwargs):
        from .evolution import evolve

        return evolve(self, run_dir, **kwargs)


def _require(component, kind: str, ability: type, refusal: str, what: str = "one") -> None:
    """A one-line refusal, naming the registered components of `kind` that have `ability`, unless `component` has it."""
    if not isinstance(component, ability):
        having = [name for name in registry.available(kind) if issubclass(registry.lookup(kind, name), ability)]
        raise FarsaError(f"{refusal} ({kind}s with {what}: {', '.join(having)})")
