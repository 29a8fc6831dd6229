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
`run_trials` runs the whole trials in one compiled loop (`fused`): no numpy temporaries between
the parts. The simulations go in blocks of LANES, within one genome, in lockstep: every array is
lane-major (simulations last) and every kernel loops over the block's simulations innermost, so
the compiler lays them across SIMD lanes, with farsa.lane_math's exp and sincos (libm's calls
would keep a loop scalar) and fused multiply-adds. A block runs until its last trial ends; a trial
that has ended keeps its joints. Inside the loop only the sites the parts read are computed, each
carried point-wise from its body to the world through frames turned so every hinge is about z
(`_folded_chain`), equal to the body frames within 1e-15 m; every frame is recomputed once the
trials end. Against farsa's step loop (numpy, `engine.fused=false`, the reference) the fitness
agrees to rounding (tests/test_engines.py; the bench prints the difference).
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import functools

import mujoco
import numba
import numpy as np

from farsa import lane_math
from farsa.errors import FarsaError
from farsa.interfaces import KERNEL_OPTIONS, ComponentConfig, Engine, kernel_function
from farsa.kernel_cache import cache_on_disk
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
        """(read, starts, bodies, start points): each read site's bodies up to the world (or a mocap
        body, whose frame is its own), as _sites_lanes walks them, and the site in its body's folded frame."""
        model, turn = self.model, self._folded[-1]
        starts, bodies, points = [0], [], []
        for site in read:
            body = model.site_bodyid[site]
            points.append(turn[body].T @ model.site_pos[site])
            while body != 0:
                bodies.append(body)
                body = 0 if model.body_mocapid[body] >= 0 else model.body_parentid[body]
            starts.append(len(bodies))
        return read, np.array(starts, dtype=np.int64), np.array(bodies, dtype=np.int64), np.array(points).reshape(-1, 3)

    def run_trials(self, steps, sensor, network, actuator, task, inputs, outputs):
        if not self.fused or self.failed.any():
            return None
        read = np.array(sorted({*sensor.sites, *task.sites}), dtype=np.int64)  # the sites kept current in the loop
        group = next((k.group for k in (sensor, network, actuator, task) if k.group), self.nsim)
        blocks = np.array([(lo, min(lo + LANES, start + group, self.nsim)) for start in range(0, self.nsim, group)
                           for lo in range(start, min(start + group, self.nsim), LANES)], dtype=np.uint64)
        lanes = {name: np.ascontiguousarray(np.moveaxis(array, 0, -1)) for name, array in
                 (("qpos", self.qpos), ("qvel", self.qvel), ("ctrl", self.ctrl), ("mocap_pos", self.mocap_pos),
                  ("site_xpos", self.site_xpos), ("inputs", inputs), ("outputs", outputs))}
        # flags as int64, not bool: a thread's block then fills whole cache lines, which another's never shares
        steps_run, going, failing = (np.zeros(self.nsim, dtype=np.int64) for _ in range(3))
        corner = np.zeros((3, self.nsim))
        run = _trial_loop(sensor.function, network.function, actuator.function, task.function)
        args = (blocks, steps, lanes["qpos"], lanes["qvel"], lanes["ctrl"], lanes["mocap_pos"], lanes["site_xpos"], failing,
                going, self.servo_qpos, self.servo_dof, self.control_dt, self._site_paths(read), self._folded, corner,
                lanes["inputs"], lanes["outputs"], sensor.args, network.args, actuator.args, task.args, steps_run)
        if self.threads == 1:
            run(0, 1, *args)
        else:
            with concurrent.futures.ThreadPoolExecutor(self.threads) as pool:
                list(pool.map(lambda first: run(first, self.threads, *args), range(self.threads)))
        for name, array in (("qpos", self.qpos), ("qvel", self.qvel), ("ctrl", self.ctrl), ("inputs", inputs), ("outputs", outputs)):
            array[...] = np.moveaxis(lanes[name], -1, 0)
        self.failed |= failing.astype(bool)
        self._forward(None)  # every site, as the step loop leaves them
        return int(steps_run.sum())


@numba.njit(parallel=True, cache=True)
def _forward_kinematics(qpos, mocap_pos, xpos, xmat, site_xpos, active, chain, sites):  # pragma: no cover - compiled
    for b in numba.prange(qpos.shape[0]):
        if active[b]:
            _forward_one(b, qpos, mocap_pos, xpos, xmat, site_xpos, chain, sites)


LANES = 32  # simulations run in lockstep, across SIMD lanes


@functools.lru_cache(maxsize=None)
def _trial_loop(sense, think, act, goes_on):
    """The trials of the blocks first, first + stride, ..., as the step loop runs them (read, network,
    write, step, task), compiled with these kernels inlined. A block's simulations run in lockstep,
    lane-major, until all have ended; one that has ended keeps its joints (and its steps run) while
    the rest go on. Compiled once for each set of kernels (a few seconds) and kept on disk under
    what it is made of (farsa.kernel_cache); it holds no GIL, so threads run it on interleaved blocks."""

    @numba.njit(nogil=True, error_model=KERNEL_OPTIONS["error_model"], fastmath={"contract"})
    def run(first, stride, blocks, steps, qpos, qvel, ctrl, mocap_pos, site_xpos, failed, going, servo_qpos, servo_dof,
            control_dt, paths, folded, corner, inputs, outputs, sense_args, think_args, act_args, task_args,
            steps_run):  # pragma: no cover - compiled
        for n in range(first, blocks.shape[0], stride):
            lo, hi = blocks[n, 0], blocks[n, 1]
            for b in range(lo, hi):
                going[b] = 1
            for step in range(steps):
                sense(lo, hi, site_xpos, inputs, sense_args)
                think(lo, hi, inputs, outputs, think_args)
                act(lo, hi, outputs, ctrl, act_args)
                for j in range(len(servo_qpos)):  # ideal servos: the angle is the target
                    q, d = servo_qpos[j], servo_dof[j]
                    for b in range(lo, hi):
                        previous = qpos[q, b]
                        angle = ctrl[j, b] if going[b] != 0 else previous
                        finite = np.isfinite(angle)  # a NaN command ends only its own trial; no other joint moves
                        failed[b] = failed[b] if finite else 1
                        qpos[q, b] = angle if finite else np.nan_to_num(angle)
                        qvel[d, b] = np.divide(angle - previous, control_dt) if going[b] != 0 else qvel[d, b]
                _sites_lanes(lo, hi, qpos, mocap_pos, site_xpos, paths, folded, corner)
                for b in range(lo, hi):
                    steps_run[b] += going[b]
                    going[b] = 0 if failed[b] != 0 else going[b]
                goes_on(lo, hi, qpos, step, going, task_args)
                running = 0
                for b in range(lo, hi):
                    running |= going[b]
                if running == 0:
                    break

    return cache_on_disk(run)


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
def _sites_lanes(lo, hi, qpos, mocap_pos, site_xpos, paths, folded, w):  # pragma: no cover - compiled
    """The world positions of the read sites (paths: _site_paths) of simulations lo..hi, without the
    body frames; w (3, nsim): each simulation's point on its way up the chain."""
    read, starts, bodies, points = paths
    place, shift, anchor, hinge, mocap, _ = folded
    for k in range(read.shape[0]):
        for b in range(lo, hi):
            w[0, b], w[1, b], w[2, b] = points[k, 0], points[k, 1], points[k, 2]
        for n in range(starts[k], starts[k + 1]):
            i = bodies[n]
            h, m = hinge[i], mocap[i]
            turn = (place[i, 0, 0], place[i, 0, 1], place[i, 0, 2], place[i, 1, 0], place[i, 1, 1], place[i, 1, 2],
                    place[i, 2, 0], place[i, 2, 1], place[i, 2, 2])  # read once, kept in registers
            if h >= 0:  # each branch outside its loop over simulations, so that the loop vectorises
                a0, a1, a2 = anchor[i, 0], anchor[i, 1], anchor[i, 2]
                for b in range(lo, hi):
                    w0, w1 = w[0, b] - a0, w[1, b] - a1
                    si, co = lane_math.sincos(qpos[h, b])
                    w[0, b], w[1, b], w[2, b] = co * w0 - si * w1, si * w0 + co * w1, w[2, b] - a2
            if m >= 0:  # a mocap body: placed at mocap_pos, turned as the model has it
                for b in range(lo, hi):
                    _place(w, b, mocap_pos[m, 0, b], mocap_pos[m, 1, b], mocap_pos[m, 2, b], turn)
            else:
                x0, x1, x2 = shift[i, 0], shift[i, 1], shift[i, 2]
                for b in range(lo, hi):
                    _place(w, b, x0, x1, x2, turn)
        s = read[k]
        for b in range(lo, hi):
            site_xpos[s, 0, b], site_xpos[s, 1, b], site_xpos[s, 2, b] = w[0, b], w[1, b], w[2, b]


@kernel_function
def _place(w, b, x0, x1, x2, turn):  # pragma: no cover - compiled
    """Simulation b's point w in its body's folded frame, carried to the parent's: x + turn w."""
    w0, w1, w2 = w[0, b], w[1, b], w[2, b]
    w[0, b] = x0 + turn[0] * w0 + turn[1] * w1 + turn[2] * w2
    w[1, b] = x1 + turn[3] * w0 + turn[4] * w1 + turn[5] * w2
    w[2, b] = x2 + turn[6] * w0 + turn[7] * w1 + turn[8] * w2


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
