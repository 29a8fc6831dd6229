"""What the wheeled-robot tasks share: a walled square arena, robot placement and collisions.

The arena is a floor (geom `floor`) inside four walls (geoms `wall*`); a task adds its
props. Each trial starts every robot of the world at a random place and heading, clear of
the walls, the props and each other; the start comes from the trial's random stream, so
a run is reproducible. Collisions are tested from geometry, so they read the same on
every engine.
"""

from __future__ import annotations

import dataclasses
from typing import Any, List

import numpy as np

from farsa.interfaces import Task, TaskConfig, Team, WithDescriptors
from farsa.errors import FarsaError

from ..sensors._planar import free_joint_adr, poses
from farsa.ranges import ranged


@dataclasses.dataclass
class ArenaTaskConfig(TaskConfig):
    control_hz: float = ranged(10.0, gt=0, le=10000)
    duration_s: float = ranged(30.0, gt=0, le=86400)  # a trial's length, s
    trials: int = ranged(8, ge=1, le=100000)  # trials per individual, each from a new random start
    post_evaluation_trials: int = ranged(20, ge=1, le=100000)  # starts of the final test (a fixed seed: the same for every run)
    robots: int = ranged(1, ge=1, le=64)  # robots per world, each with the same network (clones of one genome)
    heterogeneous: bool = False  # true: each robot of a world has its own network (the genome holds N)
    lamps: List[List[float]] = ranged(factory=list, rows=3)  # [x, y, z] of each lamp (light sensors)
    arena_side: float = ranged(0.6, gt=0, le=100)  # m, inside the walls
    wall_height: float = ranged(0.05, gt=0, le=10)  # m, the walls' and the props'
    wall_thickness: float = ranged(0.01, gt=0, le=10)  # m
    collision_margin: float = ranged(0.002, ge=0, le=1)  # m: closer than this to a wall or prop counts as a collision
    start_clearance: float = ranged(0.1, ge=0, le=100)  # m at least between bodies at a trial's start (none starts at its goal)
    sensors: List[Any] = dataclasses.field(default_factory=list)  # the devices, in the network's input order
    actuators: List[Any] = dataclasses.field(default_factory=list)  # and in its output order


class ArenaTask(Task, WithDescriptors):
    """A task in a walled square arena; subclasses add props, `step`, `score` and `report`. Their
    scores' details carry where the robots end (`end_position`): the behaviour descriptors."""

    worst_trial_fitness = 0.0

    def __init__(self, cfg):
        super().__init__(cfg)
        self.trial_steps = int(round(cfg.duration_s * cfg.control_hz))
        self.half_side, self.margin = float(cfg.arena_side) / 2, float(cfg.collision_margin)  # plain floats for the step loop

    # -- what the compiler asks -------------------------------------------------------
    def devices(self):
        return list(self.cfg.sensors), list(self.cfg.actuators)

    def team(self) -> Team:
        return Team(robots=self.cfg.robots, networks=self.cfg.robots if self.cfg.heterogeneous else 1)

    def build(self, world) -> None:
        c = self.cfg
        half, t = c.arena_side / 2, c.wall_thickness
        body = world.arena.worldbody
        body.add("geom", name="floor", type="plane", size=[half + t, half + t, 0.1], rgba=[0.9, 0.9, 0.9, 1])
        for i, (x, y, sx, sy) in enumerate([(half + t / 2, 0, t / 2, half + t), (-half - t / 2, 0, t / 2, half + t),
                                            (0, half + t / 2, half + t, t / 2), (0, -half - t / 2, half + t, t / 2)]):
            body.add("geom", name=f"wall{i}", type="box", size=[sx, sy, c.wall_height / 2], pos=[x, y, c.wall_height / 2],
                     rgba=[0.5, 0.5, 0.5, 1])
        for name, radius, rgba in self.patch_geoms():  # drawn on the floor: seen by ground sensors, touched by nothing
            body.add("geom", name=name, type="cylinder", size=[radius, 0.0005], pos=[0, 0, 0.0005], rgba=rgba,
                     contype=0, conaffinity=0)
        for i, (x, y, z) in enumerate(c.lamps):  # a light, and a bulb to see it by
            body.add("light", name=f"lamp{i}", pos=[x, y, z], directional=False, diffuse=[0.6, 0.6, 0.5])
            body.add("geom", name=f"lamp{i}", type="sphere", size=[0.01], pos=[x, y, z], rgba=[1, 1, 0.6, 1],
                     contype=0, conaffinity=0)
        for name, radius, rgba in self.prop_geoms():
            prop = body.add("body", name=name, mocap=True, pos=[0, 0, 0])
            prop.add("geom", name=name, type="cylinder", size=[radius, c.wall_height / 2], pos=[0, 0, c.wall_height / 2],
                     rgba=rgba)

    def end_position(self, sim) -> dict:
        """Where the robots' centre (one robot's: where it is) is at the trial's end: end_x, end_y."""
        x, y, _ = poses(sim.qpos, self.root_adr)  # (nsim, robots)
        return {"end_x": x.mean(axis=1), "end_y": y.mean(axis=1)}

    def descriptor_space(self) -> list[tuple[str, float, float]]:
        """Where the robots' centre ends, on average over the trials, in the arena."""
        return [("end_x", -self.half_side, self.half_side), ("end_y", -self.half_side, self.half_side)]

    def descriptors(self, per_trial: np.ndarray, details: dict) -> np.ndarray:
        return np.stack([details["end_x"].mean(axis=1), details["end_y"].mean(axis=1)], axis=1)

    def prop_geoms(self) -> list[tuple[str, float, list]]:
        """(name, radius, rgba) of the task's upright cylinders, each a mocap body placed per trial."""
        return []

    def patch_geoms(self) -> list[tuple[str, float, list]]:
        """(name, radius, rgba) of discs drawn on the floor at the arena's centre (named patch*)."""
        return []

    def bind(self, world) -> None:
        model = world.model
        self.robots = world.robot_count
        self.root_adr = free_joint_adr(world)
        self.root_z = world.qpos0[self.root_adr + 2]
        self.robot_radius = world.robot_constants["radius"]
        self.prop_mocap = np.array([model.body(n).mocapid[0] for n, _, _ in self.prop_geoms()], dtype=int)
        self.prop_radius = np.array([r for _, r, _ in self.prop_geoms()])

    # -- trials -------------------------------------------------------------------------
    def place(self, rng: np.random.Generator, count: int) -> dict:
        """count trials of random, non-overlapping starts: robots (count, N, 3: x, y, yaw), props (count, P, 2)."""
        props = np.zeros((count, len(self.prop_radius), 2))
        robots = np.zeros((count, self.robots, 3))
        for trial in range(count):
            placed = []  # (xy, radius) of what is already there
            for p, radius in enumerate(self.prop_radius):
                props[trial, p] = self._free_spot(rng, radius, placed)
                placed.append((props[trial, p], radius))
            for r in range(self.robots):
                xy = self._free_spot(rng, self.robot_radius, placed)
                placed.append((xy, self.robot_radius))
                robots[trial, r] = [*xy, rng.uniform(-np.pi, np.pi)]
        return {"robots": robots, "props": props}

    def _free_spot(self, rng, radius: float, placed) -> np.ndarray:
        limit = self.cfg.arena_side / 2 - radius - 2 * self.cfg.collision_margin
        for _ in range(1000):
            xy = rng.uniform(-limit, limit, 2)
            if all(np.linalg.norm(xy - other) > radius + r + self.cfg.start_clearance for other, r in placed):
                return xy
        raise FarsaError(f"task '{self.name}': no room for everything in a {self.cfg.arena_side} m arena; raise task.arena_side")

    def training_trials(self, rng: np.random.Generator, curriculum: dict) -> dict:
        return self.place(rng, self.cfg.trials)

    def post_evaluation_trials(self) -> dict:
        return self.place(np.random.default_rng(2014), self.cfg.post_evaluation_trials)

    def reset(self, sim, trials: dict, individuals: int) -> None:
        robots = np.tile(trials["robots"], (individuals, 1, 1))  # (nsim, N, 3)
        adr = self.root_adr
        sim.qpos[:, adr] = robots[..., 0]
        sim.qpos[:, adr + 1] = robots[..., 1]
        sim.qpos[:, adr + 2] = self.root_z
        sim.qpos[:, adr + 3] = np.cos(robots[..., 2] / 2)
        sim.qpos[:, adr + 4] = 0.0
        sim.qpos[:, adr + 5] = 0.0
        sim.qpos[:, adr + 6] = np.sin(robots[..., 2] / 2)
        if len(self.prop_mocap):
            props = np.tile(trials["props"], (individuals, 1, 1))
            sim.mocap_pos[:, self.prop_mocap, :2] = props
            sim.mocap_pos[:, self.prop_mocap, 2] = 0.0
        self.alive = np.ones(len(robots), dtype=bool)

    # -- geometry -------------------------------------------------------------------------
    def clearances(self, sim) -> tuple[np.ndarray, np.ndarray]:
        """Each robot's gap (m) to the nearest wall and to each prop: (nsim, N), (nsim, N, P)."""
        x, y = sim.qpos[:, self.root_adr], sim.qpos[:, self.root_adr + 1]
        wall = self.half_side - np.maximum(np.abs(x), np.abs(y)) - self.robot_radius
        if not len(self.prop_mocap):
            return wall, np.full((*x.shape, 0), np.inf)
        props = sim.mocap_pos[:, self.prop_mocap, :2]  # (nsim, P, 2)
        gap = np.hypot(x[..., None] - props[:, None, :, 0], y[..., None] - props[:, None, :, 1]) \
            - self.robot_radius - self.prop_radius
        return wall, gap

    def collided(self, sim, clearances=None) -> np.ndarray:
        """(nsim,) any robot of the world touching a wall or a prop (clearances: if already measured)."""
        wall, props = clearances or self.clearances(sim)
        return (wall < self.margin).any(axis=1) | (props < self.margin).any(axis=(1, 2))

    def describe(self) -> dict:
        return {"name": self.name, "robots": self.robots, "trial_steps": self.trial_steps, "control_hz": self.cfg.control_hz,
                "arena_side_m": self.cfg.arena_side, "training_trials": self.cfg.trials}
