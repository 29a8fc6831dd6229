"""The experiment compiler: a composed config in, one runnable Experiment out.

It looks every named component up in the registry, checks that the robot has what the
task, sensors and actuators need, assembles the world with dm_control.mjcf (arena +
robot + task props + actuators), welds every joint nothing drives at its posture,
compiles the world once to an MjModel, and lays out the network and its genome.
"""

from __future__ import annotations

import dataclasses
import time

import mujoco
import numpy as np
from dm_control import mjcf
from omegaconf import DictConfig

from . import registry
from .errors import FarsaError, MissingPartsError
from .schema import component_config


@dataclasses.dataclass
class World:
    arena: mjcf.RootElement
    robot: mjcf.RootElement  # the copy being built (devices build into each copy in turn)
    robots: list = dataclasses.field(default_factory=list)  # every copy, one per robot in the world


def _axis_angle_quat(axis, angle) -> np.ndarray:
    axis = np.asarray(axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    return np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])


def _quat_mul(a, b) -> np.ndarray:
    out = np.empty(4)
    mujoco.mju_mulQuat(out, np.asarray(a, float), np.asarray(b, float))
    return out


def weld_joint(joint, angle: float) -> None:
    """Replace a hinge by the fixed rotation it has at `angle` (radians)."""
    body = joint.parent
    axis = joint.axis if joint.axis is not None else [0, 0, 1]
    pivot = np.asarray(joint.pos if joint.pos is not None else [0, 0, 0], dtype=float)
    rotation = _axis_angle_quat(axis, angle)
    quat = body.quat if body.quat is not None else [1, 0, 0, 0]
    # rotating about the pivot (in the body frame) also moves the body origin
    moved = np.empty(3)
    mujoco.mju_rotVecQuat(moved, -pivot, rotation)
    shift = np.empty(3)
    mujoco.mju_rotVecQuat(shift, pivot + moved, np.asarray(quat, float))
    body.pos = np.asarray(body.pos if body.pos is not None else [0, 0, 0], float) + shift
    body.quat = _quat_mul(quat, rotation)
    joint.remove()


class Settling:
    """Early trial end: a trial stops once every driven joint has been still for a while.

    The task's `settle` rule (speed in deg/s, steps); none, or steps 0, keeps every trial
    running to its end.
    """

    def __init__(self, experiment, engine):
        rule = getattr(experiment.task.cfg, "settle", None)
        self.enabled = rule is not None and rule.steps > 0
        if self.enabled:
            model = experiment.model
            self.joints = np.array([model.joint(experiment.qualified(j)).qposadr[0] for j in experiment.driven_joints])
            self.limit = np.radians(rule.speed) * experiment.control_dt
            self.steps = rule.steps
            self.still_for = np.zeros(engine.nsim, dtype=np.int32)
            self.previous = engine.qpos[:, self.joints].copy()

    def still_moving(self, engine) -> np.ndarray | None:
        """The simulations to keep stepping; None means all of them."""
        if not self.enabled:
            return None
        current = engine.qpos[:, self.joints]
        still = np.abs(current - self.previous).max(axis=1) < self.limit
        self.still_for = np.where(still, self.still_for + 1, 0)
        self.previous[:] = current
        moving = self.still_for < self.steps
        return None if moving.all() else np.flatnonzero(moving)


class Experiment:
    """A compiled experiment: model, devices, network, task and how to evaluate them."""

    def __init__(self, cfg: DictConfig):
        registry.load_builtins()
        self.cfg = cfg
        robot_cls, robot_cfg = component_config("robot", cfg.robot, "robot")
        task_cls, task_cfg = component_config("task", cfg.task, "task")
        engine_cls, engine_cfg = component_config("engine", cfg.engine, "engine")
        self.robot, self.task, self.engine = robot_cls(robot_cfg), task_cls(task_cfg), engine_cls(engine_cfg)
        sensor_entries, actuator_entries = self.task.devices()
        self.sensors = [c(k) for c, k in (component_config("sensor", e, f"sensors[{i}]") for i, e in enumerate(sensor_entries))]
        self.actuators = [c(k) for c, k in (component_config("actuator", e, f"actuators[{i}]") for i, e in enumerate(actuator_entries))]
        self.devices = self.sensors + self.actuators
        self.model = self._compile_world()
        self.sensor_slices = self._slices(self.sensors)
        self.actuator_slices = self._slices(self.actuators)
        network_cls, network_cfg = component_config("network", cfg.network, "network")
        tags = {}
        for kind, devices, slices in (("sensor", self.sensors, self.sensor_slices), ("actuator", self.actuators, self.actuator_slices)):
            for device, sl in zip(devices, slices):
                if device.cfg.tag:
                    tags[device.cfg.tag] = (kind, list(range(sl.start, sl.stop)))
        self.network = network_cls(
            network_cfg,
            [f"{s.name}:{label}" for s in self.sensors for label in s.labels],
            [f"{a.name}:{label}" for a in self.actuators for label in a.labels],
            tags,
        )
        # heterogeneous groups: each robot of a world has its own network, the genome holds them end to end
        self.networks_per_genome = self.robot_count if getattr(self.task.cfg, "heterogeneous", False) else 1
        self.num_parameters = self.network.num_parameters * self.networks_per_genome
        self.algorithm_cls, self.algorithm_cfg = component_config("algorithm", cfg.algorithm, "algorithm")
        self.algorithm_cls.validate(self.algorithm_cfg)
        self.task.bind(self)
        for device in self.devices:
            device.bind(self)
        self.fields = sorted({f for part in [self.task, *self.devices] for f in getattr(part, "fields", ())})
        self.engine.check(self.model, self.fields)
        self._inputs = None

    # -- compile --------------------------------------------------------------------
    def _compile_world(self) -> mujoco.MjModel:
        count = int(getattr(self.task.cfg, "robots", 1))
        if count < 1:
            raise FarsaError(f"task.robots must be 1 or more, got {count}")
        self.robot_count = count
        copies = [self.robot.build() for _ in range(count)]
        robot_mjcf = copies[0]
        robot_joints = {j.name for j in robot_mjcf.find_all("joint")}
        needed = list(self.task.required_joints()) + [j for d in self.devices for j in d.required_joints()]
        missing = sorted(set(needed) - robot_joints)
        if missing:
            raise MissingPartsError(
                f"task '{self.task.name}' needs joints that robot '{self.robot.name}' lacks: {', '.join(missing)}; "
                f"the robot has: {', '.join(sorted(robot_joints))}"
            )
        if count > 1:  # each copy gets its own namespace: khepera0/, khepera1/, ...
            for i, copy in enumerate(copies):
                copy.model = f"{copy.model}{i}"
        self.prefixes = [f"{copy.model}/" for copy in copies]
        self.prefix = self.prefixes[0]
        arena = mjcf.RootElement(model="farsa")
        arena.compiler.angle = "radian"
        arena.compiler.fusestatic = True  # links welded below collapse into their parents
        arena.option.gravity = [0, 0, -9.81]
        self.control_dt = 1.0 / self.task.cfg.control_hz
        self.engine.configure(arena, self.control_dt)
        world = World(arena, robot_mjcf, copies)
        self.task.build(world)
        for copy in copies:
            world.robot = copy
            for device in self.devices:
                device.build(world)
        world.robot = robot_mjcf

        sites = {s.name for s in robot_mjcf.find_all("site")} | {s.name for s in arena.find_all("site")}
        missing_sites = sorted(({s for d in self.devices for s in d.required_sites()} | set(self.task.required_sites())) - sites)
        if missing_sites:
            raise MissingPartsError(
                f"task '{self.task.name}' needs sites that robot '{self.robot.name}' lacks: {', '.join(missing_sites)}"
            )

        self.driven_joints = sorted({j for d in self.actuators for j in d.required_joints()})
        self.posture = {**self.robot.cfg.posture, **self.task.cfg.posture}
        for i, copy in enumerate(copies):
            for joint in copy.find_all("joint"):
                # a free base is the robot's place in the world, not a posture to hold
                if joint.name not in self.driven_joints and joint.tag != "freejoint" and joint.type != "free":
                    weld_joint(joint, np.radians(self.posture.get(joint.name, 0.0)))
            frame = arena.attach(copy)
            # copies start side by side; the task puts them where each trial wants them
            frame.pos = list(np.add(self.robot.cfg.base_pos, [0.0, self.robot.spacing * i, 0.0]))
        self.xml = arena.to_xml_string()
        try:
            spec = mujoco.MjSpec.from_string(self.xml)
            if self.robot.gravity_compensation:
                for body in spec.bodies:
                    if body.name.startswith(tuple(self.prefixes)):
                        body.gravcomp = 1.0
            for part in [self.task, *self.devices]:
                if hasattr(part, "build_spec"):  # for what dm_control's MJCF schema cannot say
                    part.build_spec(spec, lambda name: self.prefix + name)
            model = spec.compile()
            self.xml = spec.to_xml()  # the whole world as compiled, gravity compensation and all
        except ValueError as err:
            raise FarsaError(f"MuJoCo could not compile the world: {str(err).splitlines()[0]}") from None
        self.qpos0 = model.qpos0.copy()
        for prefix in self.prefixes:
            for joint in self.driven_joints:
                self.qpos0[model.joint(prefix + joint).qposadr[0]] = np.radians(self.posture.get(joint, 0.0))
        return model

    def qualified(self, name: str) -> str:
        """A model element's full name: the robot's prefix if the robot has it."""
        prefixed = self.prefix + name
        for kind in (mujoco.mjtObj.mjOBJ_SITE, mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_ACTUATOR,
                     mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_CAMERA, mujoco.mjtObj.mjOBJ_SENSOR, mujoco.mjtObj.mjOBJ_GEOM):
            if mujoco.mj_name2id(self.model, kind, prefixed) >= 0:
                return prefixed
        return name

    def qualified_all(self, name: str) -> list[str]:
        """The element's full name in every robot of the world, robot by robot."""
        return [prefix + name for prefix in self.prefixes]

    @staticmethod
    def _slices(devices) -> list[slice]:
        slices, start = [], 0
        for device in devices:
            slices.append(slice(start, start + device.size))
            start += device.size
        return slices

    # -- evaluate -------------------------------------------------------------------
    def evaluate(self, params: np.ndarray | None, trials: dict, controller=None, observer=None) -> tuple[np.ndarray, np.ndarray, dict]:
        """Run P individuals on every trial at once.

        controller, if given, replaces the network: a callable from (step, sensor values
        (B, n_in)) to motor commands (B, n_out), for scripted behaviour on the same
        sensors and actuators; params is then ignored and P is 1.

        observer, if given, is called as observer(step, engine, inputs, outputs) once
        before the first step (step -1, outputs None) and after every step (farsa.replay).

        Returns the fitness per individual (P,), per trial (P, T), and the task's details
        (each (P, T)).
        """
        params = np.zeros((1, self.num_parameters)) if controller is not None else np.atleast_2d(params)
        individuals, count = len(params), len(next(iter(trials.values())))
        nsim = individuals * count
        engine = self.engine
        engine.start(self.model, nsim, self.fields)
        rows = nsim * self.robot_count  # one network per robot; a world's robots are consecutive rows
        if self._inputs is None or len(self._inputs) != rows:
            self._inputs = np.zeros((rows, self.network.n_in))
        engine.reset(self.qpos0)
        self.task.reset(engine, trials, individuals)
        engine.forward()
        for device in self.devices:
            device.reset(engine)
        group = self.networks_per_genome
        if controller is None and group == 1:
            self.network.load(params, count * self.robot_count)  # every robot of a world: its individual's clone
        elif controller is None:  # network p*N + r is robot r of individual p, run on its `count` worlds
            self.network.load(params.reshape(individuals * group, -1), count)
        inputs = self._inputs
        settling = Settling(self, engine)
        active = None  # the simulations still running; None: all
        self.steps_run = 0
        if observer is not None:
            observer(-1, engine, inputs, None)
        for step in range(self.task.trial_steps):
            for sensor, sl in zip(self.sensors, self.sensor_slices):
                sensor.read(engine, inputs[:, sl])
            if controller is not None:
                outputs = controller(step, inputs)
            elif group == 1:
                outputs = self.network.step(inputs)
            else:  # rows (individual, world, robot) -> (individual, robot, world) and back
                by_robot = inputs.reshape(individuals, count, group, -1).transpose(0, 2, 1, 3)
                outputs = self.network.step(by_robot.reshape(rows, -1)).reshape(individuals, group, count, -1) \
                    .transpose(0, 2, 1, 3).reshape(rows, -1)
            for actuator, sl in zip(self.actuators, self.actuator_slices):
                actuator.write(engine, outputs[:, sl])
            engine.step(active)
            self.task.step(engine, step)
            self.steps_run += nsim if active is None else len(active)
            if observer is not None:
                observer(step, engine, inputs, outputs)
            active = settling.still_moving(engine)
            if active is not None and len(active) == 0:
                break
        per_trial, details = self.task.score(engine, trials)
        per_trial[engine.failed | ~np.isfinite(per_trial)] = self.task.worst_trial_fitness
        per_trial = per_trial.reshape(individuals, count)
        details = {k: np.asarray(v).reshape(individuals, count) for k, v in details.items()}
        details["unstable"] = engine.failed.reshape(individuals, count).copy()
        return per_trial.sum(axis=1), per_trial, details

    def post_evaluate(self, params: np.ndarray, trials: dict | None = None) -> dict:
        """The task's report for one individual over its post-evaluation set."""
        trials = trials or self.task.post_evaluation_trials()
        started = time.perf_counter()
        fitness, _, details = self.evaluate(np.atleast_2d(params)[:1], trials)
        report = self.task.report({k: v[0] for k, v in details.items()})
        return {"fitness": float(fitness[0]), "wall_s": round(time.perf_counter() - started, 3)} | report

    def make_algorithm(self, seed: np.random.SeedSequence):
        return self.algorithm_cls(self.algorithm_cfg, self.num_parameters, seed)

    # -- describe -------------------------------------------------------------------
    def describe(self) -> dict:
        algorithm = self.make_algorithm(np.random.SeedSequence(0)).describe()
        return {
            "robot": self.robot.describe() | {"driven_joints": self.driven_joints,
                                              "welded_joints": sorted(set(self._robot_joint_names()) - set(self.driven_joints))},
            "engine": self.engine.describe(),
            "task": self.task.describe(),
            "sensors": [s.describe() for s in self.sensors],
            "actuators": [a.describe() for a in self.actuators],
            "network": self.network.describe(),
            "num_parameters": self.num_parameters,
            "algorithm": algorithm,
            "model": {"nbody": self.model.nbody, "njnt": self.model.njnt, "nu": self.model.nu, "ngeom": self.model.ngeom},
        }

    def _robot_joint_names(self) -> list[str]:
        return [j.name for j in self.robot.build().find_all("joint") if j.tag != "freejoint" and j.type != "free"]

    def evolve(self, run_dir=None, **kwargs):
        from .evolution import evolve

        return evolve(self, run_dir, **kwargs)
