"""Kinematics only: ideal servos and batched forward kinematics, no dynamics.

Each position servo's target (what the actuators write to ctrl: an integrated velocity
or a speed-limited approach to a desired angle) becomes its joint's angle at once, and
the body and site frames follow from the joint chain extracted from the compiled model.
It serves models whose joints are hinges driven by position actuators and whose props
are mocap bodies: the reach task, not the grasp (which needs contacts).

The chain is walked by a numba kernel, in parallel over simulations: measured here it
is about 25x faster than the same chain in batched numpy (3x3 matrix stacks) and 30x
faster than mujoco.batch's forward(), which also runs collision detection.

Where the sensor, network, actuator and task each offer a kernel (the reach task does),
`run_trials` runs each simulation's whole trial in one compiled loop (`fused`): no numpy
temporaries between the parts, and a trial that ends early costs nothing after. Inside it only
the sites the parts read are computed, each carried point-wise from its body to the world
through frames turned so every hinge is about z (`_folded_chain`): 2x faster than the body
frames, equal to them within 1e-15 m; every frame is recomputed once the trials end.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import functools

import mujoco
import numba
import numpy as np

from farsa.errors import FarsaError
from farsa.interfaces import KERNEL_OPTIONS, ComponentConfig, Engine, kernel_function
from farsa.registry import register

from ._batch import ArraySimulation, numba_threads, running
from farsa.ranges import ranged


@dataclasses.dataclass
class KinematicEngineConfig(ComponentConfig):
    name: str = "kinematic"
    threads: int = ranged(0, ge=0, le=1024)  # 0: every core
    fused: bool = True  # whole trials in one compiled loop where every part has a kernel


def _quat_to_matrix(quat: np.ndarray) -> np.ndarray:
    out = np.empty(9)
    mujoco.mju_quat2Mat(out, quat)
    return out.reshape(3, 3)


@register("engine", "kinematic")
class KinematicEngine(Engine):
    Config = KinematicEngineConfig

    def configure(self, arena, control_dt: float) -> None:
        self.control_dt = control_dt

    @property
    def threads(self) -> int:
        return numba_threads(self.cfg.threads)

    def check(self, model: mujoco.MjModel, fields=()) -> None:
        """Refuse, at compile time, a world this engine cannot run."""
        if fields:
            raise FarsaError(f"engine=kinematic computes frames only, not {', '.join(sorted(fields))}; use engine=dynamic")
        if np.any(model.jnt_type != mujoco.mjtJoint.mjJNT_HINGE):
            names = [model.joint(j).name for j in np.flatnonzero(model.jnt_type != mujoco.mjtJoint.mjJNT_HINGE)]
            raise FarsaError(f"engine=kinematic moves hinges only; {', '.join(names)} need engine=dynamic")
        if model.nu and (np.any(model.actuator_trntype != mujoco.mjtTrn.mjTRN_JOINT)
                         or np.any(model.actuator_biastype != mujoco.mjtBias.mjBIAS_AFFINE)):
            raise FarsaError("engine=kinematic needs every actuator to be a joint position servo; use engine=dynamic")
        for body in range(1, model.nbody):
            if np.count_nonzero(model.jnt_bodyid == body) > 1:
                raise FarsaError(f"engine=kinematic takes one hinge per body; body {model.body(body).name} has "
                                 f"{np.count_nonzero(model.jnt_bodyid == body)}")

    def start(self, model: mujoco.MjModel, nsim: int, fields=()) -> "KinematicSimulation":
        return KinematicSimulation(model, nsim, self.threads, self.control_dt, self.cfg.fused)  # check() passed at compile time

    def describe(self) -> dict:
        return {"name": self.name, "servos": "ideal (angle = target)", "kinematics": "numba kernel, parallel over simulations",
                "threads": self.threads, "fused": self.cfg.fused}


class KinematicSimulation(ArraySimulation):
    engine_name = "kinematic"

    def __init__(self, model: mujoco.MjModel, nsim: int, threads: int, control_dt: float, fused: bool = True):
        super().__init__(model, nsim, threads)
        self.control_dt, self.fused = control_dt, fused
        self.xpos = np.zeros((nsim, model.nbody, 3))
        self.xmat = np.tile(np.eye(3), (nsim, model.nbody, 1, 1))
        self.servo_qpos = model.jnt_qposadr[model.actuator_trnid[:, 0]]
        self.servo_dof = model.jnt_dofadr[model.actuator_trnid[:, 0]]
        parent = model.body_parentid.astype(np.int64)
        rot = np.array([_quat_to_matrix(q) for q in model.body_quat])
        joint_adr = np.full(model.nbody, -1, dtype=np.int64)
        axis, anchor = np.zeros((model.nbody, 3)), np.zeros((model.nbody, 3))
        for joint in range(model.njnt):
            body = model.jnt_bodyid[joint]
            joint_adr[body] = model.jnt_qposadr[joint]
            axis[body] = model.jnt_axis[joint] / np.linalg.norm(model.jnt_axis[joint])
            anchor[body] = model.jnt_pos[joint]
        self._chain = (parent, model.body_pos.copy(), rot, model.body_mocapid.astype(np.int64), joint_adr, axis, anchor)
        self._sites = (np.arange(model.nsite), model.site_bodyid.astype(np.int64), model.site_pos.copy())
        self._folded = _folded_chain(model, rot)

    def forward(self) -> None:
        self._forward(None)

    def _forward(self, ids) -> None:
        _forward_kinematics(self.qpos, self.mocap_pos, self.xpos, self.xmat, self.site_xpos, self._active(ids), self._chain,
                            self._sites)

    def step(self, ids=None) -> None:
        """One control step of the simulations `ids` (None: all); the others stay as they are."""
        ids = running(ids, self.failed)
        previous = self.qpos[:, self.servo_qpos].copy()
        if ids is None:
            self.qpos[:, self.servo_qpos] = self.ctrl
        else:
            self.qpos[np.ix_(ids, self.servo_qpos)] = self.ctrl[ids]
        self.qvel[:, self.servo_dof] = (self.qpos[:, self.servo_qpos] - previous) / self.control_dt
        self.failed |= ~np.isfinite(self.qpos).all(axis=1)  # a NaN command ends only its own trial
        self.qpos[self.failed] = np.nan_to_num(self.qpos[self.failed])
        self._forward(ids)

    def _site_paths(self, read: np.ndarray) -> tuple:
        """(read, starts, bodies, start points, trig): each read site's bodies up to the world (or a mocap
        body, whose frame is its own), as _sites_one walks them, and the site in its body's folded frame."""
        model, turn = self.model, self._folded[-1]
        starts, bodies, points = [0], [], []
        for site in read:
            body = model.site_bodyid[site]
            points.append(turn[body].T @ model.site_pos[site])
            while body != 0:
                bodies.append(body)
                body = 0 if model.body_mocapid[body] >= 0 else model.body_parentid[body]
            starts.append(len(bodies))
        trig = np.full((self.nsim, model.nbody, 3), np.nan)  # each hinge's last (angle, cos, sin); NaN: none yet
        return (read, np.array(starts, dtype=np.int64), np.array(bodies, dtype=np.int64), np.array(points).reshape(-1, 3),
                trig)

    def run_trials(self, steps, sensor, network, actuator, task, inputs, outputs):
        if not self.fused or self.failed.any():
            return None
        steps_run = np.zeros(self.nsim, dtype=np.int64)
        read = np.array(sorted({*sensor.sites, *task.sites}), dtype=np.int64)  # the sites kept current in the loop
        run = _trial_loop(sensor.function, network.function, actuator.function, task.function)
        args = (steps, self.qpos, self.qvel, self.ctrl, self.mocap_pos, self.site_xpos, self.failed, self.servo_qpos,
                self.servo_dof, self.control_dt, self._site_paths(read), self._folded, inputs, outputs, sensor.args,
                network.args, actuator.args, task.args, steps_run)
        if self.threads == 1:
            run(0, 1, *args)
        else:
            with concurrent.futures.ThreadPoolExecutor(self.threads) as pool:
                list(pool.map(lambda first: run(first, self.threads, *args), range(self.threads)))
        self._forward(None)  # every site, as the step loop leaves them
        return int(steps_run.sum())


@numba.njit(parallel=True, cache=True)
def _forward_kinematics(qpos, mocap_pos, xpos, xmat, site_xpos, active, chain, sites):  # pragma: no cover - compiled
    for b in numba.prange(qpos.shape[0]):
        if active[b]:
            _forward_one(b, qpos, mocap_pos, xpos, xmat, site_xpos, chain, sites)


@functools.lru_cache(maxsize=None)
def _trial_loop(sense, think, act, goes_on):
    """The trials of simulations first, first + stride, ..., as the step loop runs them (read, network,
    write, step, task), compiled with these kernels inlined. Once a process for each set of kernels
    (a few seconds; not cacheable, since the kernels are its constants); it holds no GIL, so threads
    run it on interleaved simulations."""

    @numba.njit(nogil=True, error_model=KERNEL_OPTIONS["error_model"])
    def run(first, stride, steps, qpos, qvel, ctrl, mocap_pos, site_xpos, failed, servo_qpos, servo_dof, control_dt, paths,
            folded, inputs, outputs, sense_args, think_args, act_args, task_args, steps_run):  # pragma: no cover - compiled
        for b in range(first, qpos.shape[0], stride):
            for step in range(steps):
                sense(b, site_xpos, inputs, sense_args)
                think(b, inputs, outputs, think_args)
                act(b, outputs, ctrl, act_args)
                for j in range(len(servo_qpos)):  # ideal servos: the angle is the target
                    previous = qpos[b, servo_qpos[j]]
                    qpos[b, servo_qpos[j]] = ctrl[b, j]
                    qvel[b, servo_dof[j]] = (qpos[b, servo_qpos[j]] - previous) / control_dt
                for j in range(qpos.shape[1]):
                    if not np.isfinite(qpos[b, j]):
                        failed[b] = True
                if failed[b]:  # a NaN command ends only its own trial
                    for j in range(qpos.shape[1]):
                        qpos[b, j] = np.nan_to_num(qpos[b, j])
                _sites_one(b, qpos, mocap_pos, site_xpos, paths, folded)
                steps_run[b] += 1
                if failed[b] or not goes_on(b, qpos, step, task_args):
                    break

    return run


def _folded_chain(model: mujoco.MjModel, rot: np.ndarray) -> tuple:
    """Each body's placement in its parent, in frames turned (`turn`) so that the body's hinge is
    about z: a point w of body i is, in its parent's turned frame, shift[i] + place[i] Rz(q) (w - anchor[i])."""
    turn = np.tile(np.eye(3), (model.nbody, 1, 1))
    hinge, anchor_at = np.full(model.nbody, -1, dtype=np.int64), np.zeros((model.nbody, 3))
    for joint in range(model.njnt):
        body, quat, mat = model.jnt_bodyid[joint], np.zeros(4), np.zeros(9)
        mujoco.mju_quatZ2Vec(quat, model.jnt_axis[joint])
        mujoco.mju_quat2Mat(mat, quat)
        turn[body], hinge[body], anchor_at[body] = mat.reshape(3, 3), model.jnt_qposadr[joint], model.jnt_pos[joint]
    place, shift, anchor = np.zeros((model.nbody, 3, 3)), np.zeros((model.nbody, 3)), np.zeros((model.nbody, 3))
    for i in range(1, model.nbody):
        parent = turn[model.body_parentid[i]]
        place[i] = parent.T @ rot[i] @ turn[i]
        shift[i] = parent.T @ (model.body_pos[i] + rot[i] @ anchor_at[i])
        anchor[i] = turn[i].T @ anchor_at[i]
    return place, shift, anchor, hinge, model.body_mocapid.astype(np.int64), turn


@kernel_function
def _sites_one(b, qpos, mocap_pos, site_xpos, paths, folded):  # pragma: no cover - compiled
    """The world positions of simulation b's read sites (paths: _site_paths), without the body frames."""
    read, starts, bodies, points, trig = paths
    place, shift, anchor, hinge, mocap, _ = folded
    for k in range(read.shape[0]):
        w0, w1, w2 = points[k, 0], points[k, 1], points[k, 2]
        for n in range(starts[k], starts[k + 1]):
            i = bodies[n]
            if mocap[i] >= 0:  # a mocap body: placed at mocap_pos, turned as the model has it
                x0 = mocap_pos[b, mocap[i], 0]
                x1 = mocap_pos[b, mocap[i], 1]
                x2 = mocap_pos[b, mocap[i], 2]
            else:
                x0, x1, x2 = shift[i, 0], shift[i, 1], shift[i, 2]
            if hinge[i] >= 0:
                w0, w1, w2 = w0 - anchor[i, 0], w1 - anchor[i, 1], w2 - anchor[i, 2]
                angle = qpos[b, hinge[i]]
                if angle != trig[b, i, 0]:  # a joint held still (at a limit, say) keeps its cosine and sine
                    trig[b, i, 0], trig[b, i, 1], trig[b, i, 2] = angle, np.cos(angle), np.sin(angle)
                co, si = trig[b, i, 1], trig[b, i, 2]
                w0, w1 = co * w0 - si * w1, si * w0 + co * w1
            w0, w1, w2 = (x0 + place[i, 0, 0] * w0 + place[i, 0, 1] * w1 + place[i, 0, 2] * w2,
                          x1 + place[i, 1, 0] * w0 + place[i, 1, 1] * w1 + place[i, 1, 2] * w2,
                          x2 + place[i, 2, 0] * w0 + place[i, 2, 1] * w1 + place[i, 2, 2] * w2)
        s = read[k]
        site_xpos[b, s, 0], site_xpos[b, s, 1], site_xpos[b, s, 2] = w0, w1, w2


@numba.njit(cache=True)
def _forward_one(b, qpos, mocap_pos, xpos, xmat, site_xpos, chain, sites):  # pragma: no cover - compiled
    """Body frames of simulation b, and the frames of the sites listed in sites[0]."""
    parent, body_pos, body_rot, mocap, joint_adr, axis, anchor = chain
    which, site_body, site_pos = sites
    for i in range(1, parent.shape[0]):
        if mocap[i] >= 0:
            for r in range(3):
                xpos[b, i, r] = mocap_pos[b, mocap[i], r]
                for c in range(3):
                    xmat[b, i, r, c] = body_rot[i, r, c]
            continue
        p, hinge = parent[i], joint_adr[i] >= 0
        if hinge:
            x, y, z = axis[i, 0], axis[i, 1], axis[i, 2]
            angle = qpos[b, joint_adr[i]]
            co, si = np.cos(angle), np.sin(angle)
            t = 1.0 - co
            t00, t01, t02 = t * x * x + co, t * x * y - si * z, t * x * z + si * y
            t10, t11, t12 = t * x * y + si * z, t * y * y + co, t * y * z - si * x
            t20, t21, t22 = t * x * z - si * y, t * y * z + si * x, t * z * z + co
        for r in range(3):
            m0, m1, m2 = xmat[b, p, r, 0], xmat[b, p, r, 1], xmat[b, p, r, 2]
            position = xpos[b, p, r] + m0 * body_pos[i, 0] + m1 * body_pos[i, 1] + m2 * body_pos[i, 2]
            a0 = m0 * body_rot[i, 0, 0] + m1 * body_rot[i, 1, 0] + m2 * body_rot[i, 2, 0]
            a1 = m0 * body_rot[i, 0, 1] + m1 * body_rot[i, 1, 1] + m2 * body_rot[i, 2, 1]
            a2 = m0 * body_rot[i, 0, 2] + m1 * body_rot[i, 1, 2] + m2 * body_rot[i, 2, 2]
            if hinge:
                n0 = a0 * t00 + a1 * t10 + a2 * t20
                n1 = a0 * t01 + a1 * t11 + a2 * t21
                n2 = a0 * t02 + a1 * t12 + a2 * t22
                # a joint anchored off the body origin moves the origin as it turns
                position += (a0 - n0) * anchor[i, 0] + (a1 - n1) * anchor[i, 1] + (a2 - n2) * anchor[i, 2]
                a0, a1, a2 = n0, n1, n2
            xpos[b, i, r] = position
            xmat[b, i, r, 0], xmat[b, i, r, 1], xmat[b, i, r, 2] = a0, a1, a2
    for s in which:
        j = site_body[s]
        for r in range(3):
            site_xpos[b, s, r] = xpos[b, j, r] + xmat[b, j, r, 0] * site_pos[s, 0] + xmat[b, j, r, 1] * site_pos[s, 1] \
                + xmat[b, j, r, 2] * site_pos[s, 2]
