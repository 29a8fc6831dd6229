"""Replays: one trial of one individual, step by step, recorded to `replays/*.mcap`.

`record_trial` runs an individual on one trial with an observer that keeps, per control
step, the state that redraws the world (qpos, mocap positions) and every sensor, hidden
and motor neuron. `write_replay` logs it for Foxglove:

- `/farsa/scene`: one `foxglove.SceneUpdate` with every geom as primitives, locked to
  its body's frame;
- `/tf`: `foxglove.FrameTransforms`, world -> every body, per step;
- `/joints`: `foxglove.JointStates` of the robot's moving joints, per step;
- `/farsa/sensors`, `/farsa/hidden`, `/farsa/motors`: JSON, a number per neuron label,
  for Foxglove's plot panel;
- `/farsa/state`: JSON qpos and mocap positions, from which `read_replay` restores the
  trial exactly (for videos and analysis).

Log times are the run's start plus simulated time. Metadata `farsa.replay` says which
generation, trial and fitness.
"""

from __future__ import annotations

import dataclasses
import json
import pathlib

import mujoco
import numpy as np

from .errors import FarsaError

TOPICS = ("/farsa/scene", "/tf", "/joints", "/farsa/sensors", "/farsa/hidden", "/farsa/motors", "/farsa/state")


@dataclasses.dataclass
class Trajectory:
    """One recorded trial: S states (the start, then one per control step)."""

    time: np.ndarray  # (S,) s
    qpos: np.ndarray  # (S, nq)
    mocap_pos: np.ndarray  # (S, nmocap, 3)
    sensors: np.ndarray  # (S, n_in); row 0 is before any sensor was read
    hidden: np.ndarray  # (S, n_hidden)
    motors: np.ndarray  # (S, n_out)
    sensor_labels: list[str]
    hidden_labels: list[str]
    motor_labels: list[str]
    fitness: float
    details: dict
    info: dict = dataclasses.field(default_factory=dict)  # generation, trial, source


class _Recorder:
    """An Experiment.evaluate observer that copies simulation `sim` of the batch each step."""

    def __init__(self, experiment, scripted: bool, sim: int = 0):
        self.network, self.scripted, self.sim = experiment.network, scripted, sim  # scripted: no network, no hidden state
        self.rows = []

    def __call__(self, step, sim, inputs, outputs):
        hidden = np.zeros(0) if self.scripted else self.network.hidden_state(self.sim)
        motors = np.zeros(self.network.n_out) if outputs is None else outputs[self.sim]
        self.rows.append((step, sim.qpos[self.sim].copy(), np.array(sim.mocap_pos[self.sim]),
                          inputs[self.sim].copy(), np.array(hidden, dtype=float), np.array(motors, dtype=float)))


def record_trial(experiment, genome, trials: dict, trial: int = 0, controller=None, info: dict | None = None,
                 curriculum: dict | None = None) -> Trajectory:
    """Run `genome` (or a scripted controller) on trial `trial` of `trials`, drawn at `curriculum`, and keep every step."""
    count = len(next(iter(trials.values())))
    if not 0 <= trial < count:
        raise FarsaError(f"no trial {trial}: this trial set has trials 0..{count - 1}")
    one = {key: np.asarray(value)[trial:trial + 1] for key, value in trials.items()}
    recorder = _Recorder(experiment, scripted=controller is not None)
    alone = experiment.engine.start(experiment.model, 1, experiment.fields)  # beside the population's batch, which stays
    fitness, _, details = experiment.evaluate(None if controller else np.atleast_2d(genome), one, controller=controller,
                                              observer=recorder, curriculum=curriculum, simulation=alone)
    steps, qpos, mocap, sensors, hidden, motors = (np.array(column) for column in zip(*recorder.rows))
    network = experiment.network
    return Trajectory(
        time=(steps + 1) * experiment.control_dt, qpos=qpos, mocap_pos=mocap.reshape(len(steps), -1, 3),
        sensors=sensors, hidden=hidden.reshape(len(steps), -1), motors=motors,
        sensor_labels=list(network.inputs), hidden_labels=[f"hidden.{j}" for j in range(hidden.reshape(len(steps), -1).shape[1])],
        motor_labels=list(network.outputs), fitness=float(fitness[0]),
        details={k: float(np.asarray(v).ravel()[0]) for k, v in details.items()},
        info={"trial": trial} | (info or {}),
    )


# -- frames -------------------------------------------------------------------------
def body_frames(model: mujoco.MjModel, trajectory: Trajectory):
    """Yield (time, xpos (nbody, 3), xquat (nbody, 4)) per recorded state, by forward kinematics."""
    data = mujoco.MjData(model)
    for k in range(len(trajectory.time)):
        data.qpos[:] = trajectory.qpos[k]
        if model.nmocap:
            data.mocap_pos[:] = trajectory.mocap_pos[k]
        mujoco.mj_kinematics(model, data)
        yield trajectory.time[k], data.xpos.copy(), data.xquat.copy()


def body_names(model: mujoco.MjModel) -> list[str]:
    return ["world"] + [model.body(b).name or f"body{b}" for b in range(1, model.nbody)]


# -- writing ------------------------------------------------------------------------
def _scene_entities(model: mujoco.MjModel, names: list[str], messages):
    """Every visible geom as a Foxglove primitive in its body's frame (capsule = cylinder + 2 spheres)."""
    entities = []
    for body in range(1, model.nbody):
        spheres, cylinders, cubes = [], [], []
        for g in np.flatnonzero(model.geom_bodyid == body):
            if model.geom_rgba[g, 3] == 0:
                continue
            size, kind = model.geom_size[g], model.geom_type[g]
            pos, quat = model.geom_pos[g], model.geom_quat[g]
            color = messages.Color(r=float(model.geom_rgba[g, 0]), g=float(model.geom_rgba[g, 1]),
                                   b=float(model.geom_rgba[g, 2]), a=float(model.geom_rgba[g, 3]))

            def pose(offset=(0.0, 0.0, 0.0)):
                shift = np.empty(3)
                mujoco.mju_rotVecQuat(shift, np.asarray(offset, float), quat)
                p = pos + shift
                return messages.Pose(position=messages.Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2])),
                                     orientation=messages.Quaternion(x=float(quat[1]), y=float(quat[2]),
                                                                     z=float(quat[3]), w=float(quat[0])))

            def vec(x, y, z):
                return messages.Vector3(x=float(x), y=float(y), z=float(z))

            if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
                spheres.append(messages.SpherePrimitive(pose=pose(), size=vec(*[2 * size[0]] * 3), color=color))
            elif kind == mujoco.mjtGeom.mjGEOM_ELLIPSOID:
                spheres.append(messages.SpherePrimitive(pose=pose(), size=vec(*(2 * size)), color=color))
            elif kind in (mujoco.mjtGeom.mjGEOM_CAPSULE, mujoco.mjtGeom.mjGEOM_CYLINDER):
                cylinders.append(messages.CylinderPrimitive(pose=pose(), size=vec(2 * size[0], 2 * size[0], 2 * size[1]),
                                                            bottom_scale=1.0, top_scale=1.0, color=color))
                if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
                    for end in (-size[1], size[1]):
                        spheres.append(messages.SpherePrimitive(pose=pose((0, 0, end)), size=vec(*[2 * size[0]] * 3), color=color))
            elif kind == mujoco.mjtGeom.mjGEOM_BOX:
                cubes.append(messages.CubePrimitive(pose=pose(), size=vec(*(2 * size)), color=color))
        if spheres or cylinders or cubes:
            entities.append(messages.SceneEntity(frame_id=names[body], id=names[body], frame_locked=True,
                                                 spheres=spheres, cylinders=cylinders, cubes=cubes))
    return entities


def _json_channel(foxglove, topic: str, labels: list[str], context):
    schema = {"type": "object", "properties": {label: {"type": "number"} for label in labels}}
    return foxglove.Channel(topic, schema=schema, context=context)


def write_replay(path, model: mujoco.MjModel, trajectory: Trajectory, start_ns: int) -> pathlib.Path:
    """Write `trajectory` as a Foxglove-ready MCAP at path (never overwriting one)."""
    import foxglove
    from foxglove import channels, messages

    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = body_names(model)
    moving = [j for j in range(model.njnt) if model.jnt_type[j] in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE)]
    context = foxglove.Context()
    partial = path.with_suffix(".mcap.partial")  # renamed once complete: a replay on disk is whole
    partial.unlink(missing_ok=True)
    with foxglove.open_mcap(partial, context=context) as writer:
        scene = channels.SceneUpdateChannel("/farsa/scene", context=context)
        tf = channels.FrameTransformsChannel("/tf", context=context)
        joints = channels.JointStatesChannel("/joints", context=context)
        json_channels = {
            "/farsa/sensors": (_json_channel(foxglove, "/farsa/sensors", trajectory.sensor_labels, context), trajectory.sensor_labels, trajectory.sensors),
            "/farsa/hidden": (_json_channel(foxglove, "/farsa/hidden", trajectory.hidden_labels, context), trajectory.hidden_labels, trajectory.hidden),
            "/farsa/motors": (_json_channel(foxglove, "/farsa/motors", trajectory.motor_labels, context), trajectory.motor_labels, trajectory.motors),
        }
        state = foxglove.Channel("/farsa/state", context=context)
        writer.write_metadata("farsa.replay", {"json": json.dumps(
            trajectory.info | {"fitness": trajectory.fitness, "details": trajectory.details, "steps": len(trajectory.time) - 1,
                               "start_ns": int(start_ns), "bodies": names})})
        start_time = float(trajectory.time[0])
        scene.log(messages.SceneUpdate(entities=_scene_entities(model, names, messages)), log_time=int(start_ns))
        for k, (sim_time, xpos, xquat) in enumerate(body_frames(model, trajectory)):
            stamp_ns = int(start_ns + round((sim_time - start_time) * 1e9))
            stamp = messages.Timestamp(sec=stamp_ns // 10**9, nsec=stamp_ns % 10**9)
            tf.log(messages.FrameTransforms(transforms=[
                messages.FrameTransform(timestamp=stamp, parent_frame_id="world", child_frame_id=names[b],
                                        translation=messages.Vector3(x=float(xpos[b, 0]), y=float(xpos[b, 1]), z=float(xpos[b, 2])),
                                        rotation=messages.Quaternion(x=float(xquat[b, 1]), y=float(xquat[b, 2]),
                                                                     z=float(xquat[b, 3]), w=float(xquat[b, 0])))
                for b in range(1, model.nbody)]), log_time=stamp_ns)
            joints.log(messages.JointStates(timestamp=stamp, joints=[
                messages.JointState(name=model.joint(j).name, position=float(trajectory.qpos[k, model.jnt_qposadr[j]]))
                for j in moving]), log_time=stamp_ns)
            for channel, labels, values in json_channels.values():
                channel.log({label: float(v) for label, v in zip(labels, values[k])}, log_time=stamp_ns)
            state.log({"time": float(sim_time), "qpos": trajectory.qpos[k].tolist(),
                       "mocap_pos": trajectory.mocap_pos[k].ravel().tolist()}, log_time=stamp_ns)
    partial.replace(path)
    return path


# -- reading ------------------------------------------------------------------------
def read_replay(path) -> Trajectory:
    """The trajectory stored in a replay MCAP (its /farsa/state and neuron channels)."""
    from mcap.reader import make_reader

    path = pathlib.Path(path)
    if not path.is_file():
        raise FarsaError(f"no replay at {path}")
    columns = {topic: [] for topic in ("/farsa/state", "/farsa/sensors", "/farsa/hidden", "/farsa/motors")}
    with open(path, "rb") as stream:
        reader = make_reader(stream)
        meta = next((dict(m.metadata) for m in reader.iter_metadata() if m.name == "farsa.replay"), None)
        if meta is None:
            raise FarsaError(f"{path} is not a farsa replay (no farsa.replay metadata)")
        for _, channel, message in reader.iter_messages(topics=list(columns)):
            columns[channel.topic].append(json.loads(message.data))
    info = json.loads(meta["json"])
    states = columns["/farsa/state"]

    def table(topic):
        rows = columns[topic]
        labels = list(rows[0]) if rows else []
        return labels, np.array([[row[label] for label in labels] for row in rows], dtype=float).reshape(len(rows), len(labels))

    (sensor_labels, sensors), (hidden_labels, hidden), (motor_labels, motors) = (table(t) for t in ("/farsa/sensors", "/farsa/hidden", "/farsa/motors"))
    return Trajectory(
        time=np.array([s["time"] for s in states]), qpos=np.array([s["qpos"] for s in states]),
        mocap_pos=np.array([s["mocap_pos"] for s in states]).reshape(len(states), -1, 3),
        sensors=sensors, hidden=hidden, motors=motors, sensor_labels=sensor_labels, hidden_labels=hidden_labels,
        motor_labels=motor_labels, fitness=float(info.pop("fitness")), details=info.pop("details"), info=info,
    )


# -- during evolution ---------------------------------------------------------------
class ReplayPolicy:
    """Decides, each generation, whether to record the best individual's trial (cfg.replay)."""

    def __init__(self, cfg, experiment, run_dir: pathlib.Path, start_ns: int, generations: int):
        self.cfg, self.experiment, self.start_ns, self.last = cfg, experiment, start_ns, generations - 1
        self.dir = pathlib.Path(run_dir) / "replays"
        self.best = -np.inf

    def after_tell(self, generation: int, best_params, best_fitness: float, trials: dict, curriculum: dict) -> pathlib.Path | None:
        """Called after the algorithm has seen the generation, with the curriculum its trials were drawn at."""
        improved = best_fitness > self.best
        self.best = max(self.best, best_fitness)
        wanted = (self.cfg.on_improvement and improved) or (self.cfg.at_end and generation == self.last) \
            or (self.cfg.every > 0 and (generation + 1) % self.cfg.every == 0)
        if not wanted:
            return None
        trial = self.cfg.trial  # checked against the trial count before the first generation
        path = replay_path(self.dir.parent, generation, trial)
        trajectory = record_trial(self.experiment, best_params, trials, trial, curriculum=curriculum,
                                  info={"generation": generation, "genome_fitness": float(best_fitness)})
        return write_replay(path, self.experiment.model, trajectory, self.start_ns)


def replay_path(run_dir, generation: int, trial: int) -> pathlib.Path:
    return pathlib.Path(run_dir) / "replays" / f"gen{generation:05d}_trial{trial:03d}.mcap"
