"""Compiling the world: robot copies, task props and devices into one MjModel.

The compiler checks that the robot has the joints and sites the task and devices name,
assembles the world with dm_control.mjcf (arena + one namespaced copy of the robot per
robot in the world + task props + device parts), welds every joint nothing drives at its
posture, turns on gravity compensation for a floating robot, lets the task and devices
add what MJCF cannot say on the MjSpec, compiles once and sets the start state.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
from dm_control import mjcf

from .errors import FarsaError, MissingPartsError
from .interfaces import Engine, Robot, Task


@dataclasses.dataclass
class WorldMJCF:
    """The world being built, as components' `build(world)` see it."""

    arena: mjcf.RootElement
    robot: mjcf.RootElement  # the copy being built (devices build into each copy in turn)
    robots: list = dataclasses.field(default_factory=list)  # every copy, one per robot in the world


@dataclasses.dataclass(frozen=True)
class CompiledWorld:
    model: mujoco.MjModel
    xml: str  # the whole world as compiled, gravity compensation and all
    spec: mujoco.MjSpec  # the world before compiling fused welded links into their parents (a viewer keeps every body)
    qpos0: np.ndarray  # the start state: driven joints at the start posture
    prefixes: tuple  # each robot copy's name prefix
    driven_joints: tuple  # robot joints an actuator drives (unprefixed), sorted
    welded_joints: tuple  # robot joints welded at their posture
    control_dt: float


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


def _movable(joint) -> bool:
    """A hinge or slide; a free base is the robot's place in the world, not a posture to hold."""
    return joint.tag != "freejoint" and joint.type != "free"


def compile_world(robot: Robot, task: Task, sensors: list, actuators: list, engine: Engine) -> CompiledWorld:
    devices = [*sensors, *actuators]
    count = task.team().robots
    if count < 1:
        raise FarsaError(f"task.robots must be 1 or more, got {count}")
    copies = [robot.build() for _ in range(count)]
    robot_joints = {j.name for j in copies[0].find_all("joint")}
    needed = list(task.required_joints()) + [j for d in devices for j in d.required_joints()]
    missing = sorted(set(needed) - robot_joints)
    if missing:
        raise MissingPartsError(f"task '{task.name}' needs joints that robot '{robot.name}' lacks: {', '.join(missing)}; "
                                f"the robot has: {', '.join(sorted(robot_joints))}")
    if count > 1:  # each copy gets its own namespace: khepera0/, khepera1/, ...
        for i, copy in enumerate(copies):
            copy.model = f"{copy.model}{i}"
    prefixes = tuple(f"{copy.model}/" for copy in copies)
    arena = mjcf.RootElement(model="farsa")
    arena.compiler.angle = "radian"
    arena.compiler.fusestatic = True  # links welded below collapse into their parents
    arena.option.gravity = [0, 0, -9.81]
    engine.configure(arena, task.control_dt)
    world = WorldMJCF(arena, copies[0], copies)
    task.build(world)
    for copy in copies:
        world.robot = copy
        for device in devices:
            device.build(world)

    sites = {s.name for s in copies[0].find_all("site")} | {s.name for s in arena.find_all("site")}
    missing_sites = sorted(({s for d in devices for s in d.required_sites()} | set(task.required_sites())) - sites)
    if missing_sites:
        raise MissingPartsError(f"task '{task.name}' needs sites that robot '{robot.name}' lacks: {', '.join(missing_sites)}")

    driven = sorted({j for d in actuators for j in d.required_joints()})
    welded = sorted(j.name for j in copies[0].find_all("joint") if _movable(j) and j.name not in driven)
    posture = {**robot.cfg.posture, **task.cfg.posture}
    for i, copy in enumerate(copies):
        for joint in copy.find_all("joint"):
            if _movable(joint) and joint.name not in driven:
                weld_joint(joint, np.radians(posture.get(joint.name, 0.0)))
        frame = arena.attach(copy)
        # copies start side by side; the task puts them where each trial wants them
        frame.pos = list(np.add(robot.cfg.base_pos, [0.0, robot.spacing * i, 0.0]))
    try:
        spec = mujoco.MjSpec.from_string(arena.to_xml_string())
        if robot.gravity_compensation:
            for body in spec.bodies:
                if body.name.startswith(prefixes):
                    body.gravcomp = 1.0
        for part in [task, *devices]:
            part.build_spec(spec, lambda name: prefixes[0] + name)
        authored = spec.copy()
        model = spec.compile()
        xml = spec.to_xml()
    except ValueError as err:
        raise FarsaError(f"MuJoCo could not compile the world: {str(err).splitlines()[0]}") from None
    qpos0 = model.qpos0.copy()
    for prefix in prefixes:
        for joint in driven:
            qpos0[model.joint(prefix + joint).qposadr[0]] = np.radians(posture.get(joint, 0.0))
    qpos0.flags.writeable = False
    return CompiledWorld(model, xml, authored, qpos0, prefixes, tuple(driven), tuple(welded), task.control_dt)
