"""Damped least-squares inverse kinematics of a site, for scripted controllers and checks."""

from __future__ import annotations

import mujoco
import numpy as np


def solve(model: mujoco.MjModel, qpos0: np.ndarray, site: str, joints: list[str], target_pos: np.ndarray,
          target_z: np.ndarray | None = None, iterations: int = 300, damping: float = 1e-3,
          orientation_weight: float = 0.3) -> tuple[np.ndarray, float]:
    """Joint angles (qpos) that put `site` at target_pos, with its z axis along target_z if given.

    Only `joints` move, within their limits. Returns (qpos, position error in metres).
    """
    data = mujoco.MjData(model)
    data.qpos[:] = qpos0
    site_id = model.site(site).id
    ids = [model.joint(j) for j in joints]
    qadr = np.array([j.qposadr[0] for j in ids])
    dadr = np.array([j.dofadr[0] for j in ids])
    low, high = np.array([j.range[0] for j in ids]), np.array([j.range[1] for j in ids])
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    for _ in range(iterations):
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        error = target_pos - data.site_xpos[site_id]
        mujoco.mj_jacSite(model, data, jacp, jacr, site_id)
        rows, residual = [jacp[:, dadr]], [error]
        if target_z is not None:
            z = data.site_xmat[site_id].reshape(3, 3)[:, 2]
            rows.append(orientation_weight * jacr[:, dadr])
            residual.append(orientation_weight * np.cross(z, target_z))
        jac, res = np.vstack(rows), np.concatenate(residual)
        step = jac.T @ np.linalg.solve(jac @ jac.T + damping * np.eye(len(res)), res)
        data.qpos[qadr] = np.clip(data.qpos[qadr] + step, low, high)
    mujoco.mj_kinematics(model, data)
    return data.qpos.copy(), float(np.linalg.norm(target_pos - data.site_xpos[site_id]))
