"""Reaching with the iCub's left arm (Massera et al. 2014, section 4).

The reachable targets are the palm centre at every posture of the Table 1 grid (2304).
Training uses a crowding-distance subset of them, each moved at random inside a sphere
of `jitter_diameter` every generation; a trial lasts up to 17.5 s at 25 Hz; the fitness
is eq. 2, F = sum_t exp(-d_t / 0.04), with d_t the final palm-target distance. In the
incremental variant a trial scores the maximum (1) while d_t is below a threshold
that starts at 5 cm and shrinks as the population improves.
"""

from __future__ import annotations

import dataclasses
import itertools
from typing import Any, Dict, List

import mujoco
import mujoco.batch
import numpy as np

from farsa.interfaces import Kernel, Task, TaskConfig, WithDescriptors, WithObjectives, WithTeacher, kernel_function
from farsa.errors import FarsaError, closest
from farsa.registry import register
from farsa.ranges import ranged

ENCODINGS = ("steady", "unsteady")


@dataclasses.dataclass
class IncrementalConfig:
    start: float = ranged(0.05, gt=0, le=10)  # m
    shrink: float = ranged(0.2, ge=0, lt=1)  # fraction removed after a generation that passes
    mean_trial_fitness_above: float = ranged(0.6, ge=0, le=1)  # a generation shrinks the threshold when its mean trial fitness passes this
    zero_below: float = ranged(0.01, ge=0, le=10)  # m


@dataclasses.dataclass
class SettleConfig:
    # a trial ends once every driven joint has moved slower than speed for `steps` control
    # steps in a row ("up to 17.5 s" in the paper); steps: 0 runs every trial to the end
    speed: float = ranged(0.1, ge=0, le=10000)  # deg/s
    steps: int = ranged(10, ge=0, le=100000)


@dataclasses.dataclass
class ReachConfig(TaskConfig):
    name: str = "reach"
    encoding: str = "unsteady"  # steady | unsteady
    incremental: bool = False  # the paper's incremental variant: a trial within a shrinking threshold scores 1
    trials: int = ranged(400, ge=1, le=100000)
    duration_s: float = ranged(17.5, gt=0, le=86400)  # a trial's length, s (the paper: up to 17.5)
    crowding: str = "euclidean"  # euclidean | per_axis: how the training subset is spread
    jitter_diameter: float = ranged(0.02, ge=0, le=1)  # m
    distance_scale: float = ranged(0.04, gt=0, le=10)  # m, eq. 2
    success_distance: float = ranged(0.05, gt=0, le=10)  # m, post-evaluation
    hand_site: str = "l_palm"  # the site brought to the target
    # Table 1: the angles (degrees) whose combinations give the reachable targets
    grid: Dict[str, List[float]] = ranged(factory=dict, length=2)
    # clamp (degrees) that the actuators use, by interpolation from the task's YAML
    joint_ranges: Dict[str, List[float]] = ranged(factory=dict, ge=-360, le=360, length=2)
    incremental_threshold: IncrementalConfig = dataclasses.field(default_factory=IncrementalConfig)
    settle: SettleConfig = dataclasses.field(default_factory=SettleConfig)
    encodings: Dict[str, Any] = dataclasses.field(default_factory=dict)  # name -> {sensors, actuators}


def crowding_distance(points: np.ndarray) -> np.ndarray:
    """Deb et al. (2000)'s crowding distance of each point, over its coordinates."""
    n, dims = points.shape
    distance = np.zeros(n)
    for axis in range(dims):
        order = np.argsort(points[:, axis], kind="stable")
        values = points[order, axis]
        span = values[-1] - values[0]
        distance[order[0]] = distance[order[-1]] = np.inf
        if span > 0 and n > 2:
            distance[order[1:-1]] += (values[2:] - values[:-2]) / span
    return distance


def crowding_subset(points: np.ndarray, count: int, method: str = "euclidean") -> np.ndarray:
    """Indices of `count` points spread as evenly as possible: drop the most crowded, repeat.

    per_axis: Deb's crowding distance, summed over the coordinates, as the paper says.
    In 3-D it misses near-duplicates (its 400 of the 2304 targets keep a pair 2 mm apart,
    no better than a random subset), so the default, euclidean, measures crowding by the
    nearest neighbour in space and drops the member of the closest pair whose second
    neighbour is closer (SPEA2's truncation, Zitzler et al. 2001): 42 mm apart at least.
    """
    if method == "per_axis":
        keep = np.arange(len(points))
        while len(keep) > count:
            keep = np.delete(keep, int(np.argmin(crowding_distance(points[keep]))))
        return keep
    distance = np.linalg.norm(points[:, None] - points[None], axis=-1)
    np.fill_diagonal(distance, np.inf)
    nearest = distance.argmin(axis=1)
    gap = distance[np.arange(len(points)), nearest]
    alive = np.ones(len(points), dtype=bool)
    for _ in range(len(points) - count):
        i = int(np.argmin(gap))
        j = int(nearest[i])
        second_i, second_j = np.partition(distance[i], 1)[1], np.partition(distance[j], 1)[1]
        drop = i if second_i < second_j else j
        alive[drop] = False
        distance[drop, :] = distance[:, drop] = np.inf
        gap[drop] = np.inf
        stale = np.flatnonzero(alive & (nearest == drop))
        nearest[stale] = distance[stale].argmin(axis=1)
        gap[stale] = distance[stale, nearest[stale]]
    return np.flatnonzero(alive)


def sphere_jitter(rng: np.random.Generator, n: int, diameter: float) -> np.ndarray:
    direction = rng.normal(size=(n, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    return direction * (0.5 * diameter * rng.random((n, 1)) ** (1.0 / 3.0))


@register("task", "reach")
class Reach(Task, WithTeacher, WithObjectives, WithDescriptors):
    Config = ReachConfig
    worst_trial_fitness = 0.0  # an unstable simulation's trial scores this

    def __init__(self, cfg):
        super().__init__(cfg)
        if cfg.encoding not in cfg.encodings:
            raise FarsaError(
                f"unknown task.encoding '{cfg.encoding}'{closest(cfg.encoding, cfg.encodings)}; "
                f"available: {', '.join(cfg.encodings)}"
            )
        self.trial_steps = int(cfg.duration_s * cfg.control_hz)
        self.settle_steps = int(cfg.settle.steps)  # a plain int: the step loop asks every step

    # -- what the compiler asks -------------------------------------------------------
    def devices(self) -> tuple[list, list]:
        encoding = self.cfg.encodings[self.cfg.encoding]
        return list(encoding["sensors"]), list(encoding["actuators"])

    def required_joints(self) -> list[str]:
        return list(self.cfg.grid)

    def required_sites(self) -> list[str]:
        return [self.cfg.hand_site]

    def build(self, world) -> None:
        # the target is a mocap body, so each simulation of a batch has its own
        body = world.arena.worldbody.add("body", name="target", mocap=True)
        body.add("site", name="target", type="sphere", size=[0.01], rgba=[1, 0.2, 0.2, 0.6])

    def bind(self, world) -> None:
        self.world = world  # the scripted controller's look-ups
        model = world.model
        self.hand_site = model.site(world.qualified(self.cfg.hand_site)).id
        self.target_site = model.site("target").id
        # settling: the driven joints' angles, and the most a still joint moves in a step
        self.settle_qpos = np.array([model.joint(world.qualified(j)).qposadr[0] for j in world.driven_joints])
        self.settle_limit = np.radians(self.cfg.settle.speed) * world.control_dt
        self.target_mocap = model.body("target").mocapid[0]
        self.reachable_targets = self.palm_positions(world, self.grid_postures())
        if self.cfg.crowding not in ("euclidean", "per_axis"):
            raise FarsaError(f"task.crowding must be euclidean or per_axis, got '{self.cfg.crowding}'")
        self.training_indices = crowding_subset(
            self.reachable_targets, min(self.cfg.trials, len(self.reachable_targets)), self.cfg.crowding
        )
        self.training_targets = self.reachable_targets[self.training_indices]

    def grid_postures(self) -> dict[str, np.ndarray]:
        """Every combination of the grid's angles (degrees), one array per joint."""
        names = list(self.cfg.grid)
        combos = np.array(list(itertools.product(*(self.cfg.grid[n] for n in names))), dtype=float)
        return {name: combos[:, i] for i, name in enumerate(names)}

    def palm_positions(self, world, postures: dict[str, np.ndarray]) -> np.ndarray:
        """World position of the hand site at each posture (degrees), by batched kinematics."""
        model = world.model
        n = len(next(iter(postures.values())))
        batch = mujoco.batch.Batch(model, nsim=n, nthread=1)
        qpos = batch.bind("qpos")
        qpos[:] = world.qpos0
        for joint, degrees in postures.items():
            qpos[:, model.joint(world.qualified(joint)).qposadr[0]] = np.radians(degrees)
        site_xpos = batch.bind("site_xpos")
        batch.forward(stage=mujoco.mjtStage.mjSTAGE_POS)
        return site_xpos[:, self.hand_site].copy()

    # -- trials -------------------------------------------------------------------------
    provides = ("reachable_targets",)  # the (2304, 3) palm positions of the grid, a constant

    def output(self, name: str, sim) -> np.ndarray:
        return self.reachable_targets

    def training_trials(self, rng: np.random.Generator, curriculum: dict) -> dict:
        centres = self.training_targets
        return {"targets": centres + sphere_jitter(rng, len(centres), self.cfg.jitter_diameter)}

    def post_evaluation_trials(self) -> dict:
        return {"targets": self.reachable_targets}

    def reset(self, sim, trials: dict, individuals: int) -> None:
        sim.mocap_pos[:, self.target_mocap] = np.tile(trials["targets"], (individuals, 1))
        self.still_for = np.zeros(sim.nsim, dtype=np.int32)
        self.previous = sim.qpos[:, self.settle_qpos].copy()

    def still_running(self, sim, step: int) -> np.ndarray | None:
        """Settling: a trial ends once every driven joint has been still for `settle.steps` steps."""
        if self.settle_steps <= 0:
            return None
        current = sim.qpos[:, self.settle_qpos]
        still = np.abs(current - self.previous).max(axis=1) < self.settle_limit
        self.still_for = np.where(still, self.still_for + 1, 0)
        self.previous[:] = current
        moving = self.still_for < self.settle_steps
        return None if moving.all() else np.flatnonzero(moving)

    def kernel(self) -> Kernel:
        """still_running for one simulation (reaching records nothing per step)."""
        return Kernel(_still_running_lanes, (self.settle_steps, self.settle_qpos, self.settle_limit, self.still_for,
                                             np.ascontiguousarray(self.previous.T), np.zeros(len(self.still_for))))

    def score(self, sim, trials: dict, curriculum: dict) -> tuple[np.ndarray, dict]:
        """Per-simulation fitness (eq. 2 terms) and the final distances."""
        distance = np.linalg.norm(sim.site_xpos[:, self.hand_site] - sim.mocap_pos[:, self.target_mocap], axis=1)
        fitness = np.exp(-distance / self.cfg.distance_scale)
        threshold = curriculum.get("threshold_m", 0.0)
        if threshold > 0:
            fitness[distance < threshold] = 1.0
        palm = sim.site_xpos[:, self.hand_site]
        return fitness, {"distance": distance, "palm_x": palm[:, 0].copy(), "palm_z": palm[:, 2].copy()}

    def descriptor_space(self) -> list[tuple[str, float, float]]:
        """Where the palm ends, on average over the trials, across and up (the targets' two widest
        spans, x and z, 5 cm beyond them)."""
        low, high = self.reachable_targets.min(axis=0) - 0.05, self.reachable_targets.max(axis=0) + 0.05
        return [("palm_x", float(low[0]), float(high[0])), ("palm_z", float(low[2]), float(high[2]))]

    def descriptors(self, per_trial: np.ndarray, details: dict) -> np.ndarray:
        return np.stack([details["palm_x"].mean(axis=1), details["palm_z"].mean(axis=1)], axis=1)

    # -- curriculum ---------------------------------------------------------------------
    def initial_curriculum(self) -> dict:
        return {"threshold_m": float(self.cfg.incremental_threshold.start)} if self.cfg.incremental else {}

    def next_curriculum(self, curriculum: dict, fitness: np.ndarray, per_trial: np.ndarray, details: dict) -> dict:
        """Shrink the incremental threshold after a generation whose mean trial fitness passes."""
        rule, threshold = self.cfg.incremental_threshold, curriculum.get("threshold_m", 0.0)
        if threshold > 0 and np.mean(per_trial) > rule.mean_trial_fitness_above:
            threshold *= 1.0 - rule.shrink
            return {"threshold_m": 0.0 if threshold < rule.zero_below else float(threshold)}
        return curriculum

    def objectives(self, per_trial: np.ndarray, details: dict) -> dict[str, np.ndarray]:
        """The mean trial fitness (eq. 2) and the worst trial's distance, negated (an unstable trial: 1 m)."""
        distance = np.where(details["unstable"], 1.0, np.nan_to_num(details["distance"], nan=1.0))
        return {"fitness": per_trial.mean(axis=1), "worst_distance": -distance.max(axis=1)}

    def scripted_controller(self, trials: dict, actuators: list):
        """The Jacobian-transpose servo (unsteady encoding): the backprop teacher and a check that
        every target is reachable through the same actuators."""
        if self.cfg.encoding != "unsteady":
            raise FarsaError(f"the reach task's scripted controller drives joint velocities: task.encoding=unsteady, "
                             f"not {self.cfg.encoding}")
        return jacobian_transpose_servo(self.world, actuators[0], self.hand_site, self.target_mocap)

    headline = "reached_percent"

    def focus_sites(self) -> list[int]:
        return [self.hand_site, self.target_site]

    def report(self, details: dict) -> dict:
        distance = details["distance"]
        reached = distance <= self.cfg.success_distance
        return {
            "targets": int(len(distance)),
            "reached_percent": float(100.0 * reached.mean()),
            "success_distance_m": self.cfg.success_distance,
            "mean_distance_m": float(distance.mean()),
            "median_distance_m": float(np.median(distance)),
            "distances_m": distance.round(5).tolist(),
        }

    def describe(self) -> dict:
        return {
            "name": self.name,
            "encoding": self.cfg.encoding,
            "incremental": self.cfg.incremental,
            "reachable_targets": len(self.reachable_targets),
            "training_trials": len(self.training_targets),
            "trial_steps": self.trial_steps,
            "control_hz": self.cfg.control_hz,
        }


@kernel_function
def _still_running_lanes(lo, hi, qpos, step, going, args):  # pragma: no cover - compiled
    settle_steps, settle_qpos, limit, still_for, previous, moved = args  # previous: (joints, nsim)
    if settle_steps <= 0:
        return
    for b in range(lo, hi):
        moved[b] = 0.0
    for j in range(settle_qpos.shape[0]):
        q = settle_qpos[j]
        for b in range(lo, hi):
            moved[b] = max(moved[b], abs(qpos[q, b] - previous[j, b]))
            previous[j, b] = qpos[q, b]
    for b in range(lo, hi):
        still_for[b] = still_for[b] + 1 if moved[b] < limit else 0
        going[b] = going[b] if still_for[b] < settle_steps else 0


def jacobian_transpose_servo(world, actuator, site: int, mocap: int, gain: float = 30.0):
    """A controller for Experiment.evaluate: each joint's speed gain * J^T (target - palm) (rad/s),
    J the palm's position Jacobian in the joints of `actuator` (joint_velocity), as its commands in [0, 1]."""
    model = world.model
    data = mujoco.MjData(model)
    dofs = [model.joint(world.qualified(j)).dofadr[0] for j in actuator.cfg.joints]
    top_speed = np.radians(actuator.cfg.max_speed)
    jacobian = np.zeros((3, model.nv))

    def controller(step, inputs, sim):
        error = sim.mocap_pos[:, mocap] - sim.site_xpos[:, site]
        speeds = np.empty((sim.nsim, len(dofs)))
        for b in range(sim.nsim):
            data.qpos[:] = sim.qpos[b]
            mujoco.mj_kinematics(model, data)
            mujoco.mj_comPos(model, data)
            mujoco.mj_jacSite(model, data, jacobian, None, site)
            speeds[b] = gain * jacobian[:, dofs].T @ error[b]
        return np.clip(0.5 + 0.5 * speeds / top_speed, 0.0, 1.0)

    return controller
