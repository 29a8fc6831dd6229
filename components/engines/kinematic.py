"""Kinematics only: ideal servos and batched forward kinematics, no dynamics.

Each position servo's target (what the actuators write to ctrl: an integrated velocity
or a speed-limited approach to a desired angle) becomes its joint's angle at once, and
the body and site frames follow from the joint chain extracted from the compiled model.
It serves models whose joints are hinges driven by position actuators and whose props
are mocap bodies: the reach task, not the grasp (which needs contacts).

The chain is walked by a numba kernel, in parallel over simulations: measured here it
is about 25x faster than the same chain in batched numpy (3x3 matrix stacks) and 30x
faster than mujoco.batch's forward(), which also runs collision detection.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numba
import numpy as np

from farsa.errors import FarsaError, require
from farsa.interfaces import ComponentConfig, Engine
from farsa.registry import register

from ._batch import ArraySimulation, numba_threads, running


@dataclasses.dataclass
class KinematicEngineConfig(ComponentConfig):
    name: str = "kinematic"
    threads: int = 0  # 0: every core


def _quat_to_matrix(quat: np.ndarray) -> np.ndarray:
    out = np.empty(9)
    mujoco.mju_quat2Mat(out, quat)
    return out.reshape(3, 3)


@register("engine", "kinematic")
class KinematicEngine(Engine):
    Config = KinematicEngineConfig

    def configure(self, arena, control_dt: float) -> None:
        require(self.cfg.threads >= 0, "engine.threads", "0 (all cores) or more", self.cfg.threads)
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
        return KinematicSimulation(model, nsim, self.threads, self.control_dt)  # check() passed at compile time

    def describe(self) -> dict:
        return {"name": self.name, "servos": "ideal (angle = target)", "kinematics": "numba kernel, parallel over simulations",
                "threads": self.threads}


class KinematicSimulation(ArraySimulation):
    engine_name = "kinematic"

    def __init__(self, model: mujoco.MjModel, nsim: int, threads: int, control_dt: float):
        super().__init__(model, nsim, threads)
        self.control_dt = control_dt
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
        self._arrays = (parent, model.body_pos.copy(), rot, model.body_mocapid.astype(np.int64), joint_adr, axis, anchor,
                        model.site_bodyid.astype(np.int64), model.site_pos.copy())

    def forward(self) -> None:
        self._forward(None)

    def _forward(self, ids) -> None:
        _forward_kinematics(self.qpos, self.mocap_pos, self.xpos, self.xmat, self.site_xpos, self._active(ids), *self._arrays)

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


@numba.njit(parallel=True, cache=True)
def _forward_kinematics(qpos, mocap_pos, xpos, xmat, site_xpos, active, parent, body_pos, body_rot, mocap, joint_adr,
                        axis, anchor, site_body, site_pos):  # pragma: no cover - compiled
    nsim, nbody, nsite = qpos.shape[0], parent.shape[0], site_body.shape[0]
    for b in numba.prange(nsim):
        if not active[b]:
            continue
        for i in range(1, nbody):
            if mocap[i] >= 0:
                xpos[b, i, :] = mocap_pos[b, mocap[i], :]
                xmat[b, i, :, :] = body_rot[i]
                continue
            p = parent[i]
            for r in range(3):
                xpos[b, i, r] = xpos[b, p, r] + xmat[b, p, r, 0] * body_pos[i, 0] + xmat[b, p, r, 1] * body_pos[i, 1] \
                    + xmat[b, p, r, 2] * body_pos[i, 2]
                for c in range(3):
                    xmat[b, i, r, c] = xmat[b, p, r, 0] * body_rot[i, 0, c] + xmat[b, p, r, 1] * body_rot[i, 1, c] \
                        + xmat[b, p, r, 2] * body_rot[i, 2, c]
            if joint_adr[i] < 0:
                continue
            x, y, z = axis[i, 0], axis[i, 1], axis[i, 2]
            angle = qpos[b, joint_adr[i]]
            co, si = np.cos(angle), np.sin(angle)
            t = 1.0 - co
            t00, t01, t02 = t * x * x + co, t * x * y - si * z, t * x * z + si * y
            t10, t11, t12 = t * x * y + si * z, t * y * y + co, t * y * z - si * x
            t20, t21, t22 = t * x * z - si * y, t * y * z + si * x, t * z * z + co
            for r in range(3):
                a0, a1, a2 = xmat[b, i, r, 0], xmat[b, i, r, 1], xmat[b, i, r, 2]
                n0 = a0 * t00 + a1 * t10 + a2 * t20
                n1 = a0 * t01 + a1 * t11 + a2 * t21
                n2 = a0 * t02 + a1 * t12 + a2 * t22
                # a joint anchored off the body origin moves the origin as it turns
                xpos[b, i, r] += (a0 - n0) * anchor[i, 0] + (a1 - n1) * anchor[i, 1] + (a2 - n2) * anchor[i, 2]
                xmat[b, i, r, 0], xmat[b, i, r, 1], xmat[b, i, r, 2] = n0, n1, n2
        for s in range(nsite):
            j = site_body[s]
            for r in range(3):
                site_xpos[b, s, r] = xpos[b, j, r] + xmat[b, j, r, 0] * site_pos[s, 0] + xmat[b, j, r, 1] * site_pos[s, 1] \
                    + xmat[b, j, r, 2] * site_pos[s, 2]
