"""Engines: what advances a batch of simulations by one control step."""

import numpy as np


def running(ids, failed: np.ndarray):
    """The simulations of ids (None: all) that have not failed; None again if that is all."""
    if not failed.any():
        return ids
    ids = np.arange(len(failed)) if ids is None else np.asarray(ids)
    return ids[~failed[ids]]


def allocate_state(engine, model, nsim: int) -> None:
    """The batch state of an engine that keeps its own arrays (kinematic, kinematic2d)."""
    engine.model, engine.nsim = model, nsim
    engine.qpos = np.tile(model.qpos0, (nsim, 1))
    engine.qvel = np.zeros((nsim, model.nv))
    engine.ctrl = np.zeros((nsim, model.nu))
    mocap_bodies = np.flatnonzero(model.body_mocapid >= 0)
    mocap_bodies = mocap_bodies[np.argsort(model.body_mocapid[mocap_bodies])]
    engine.mocap_pos = np.tile(model.body_pos[mocap_bodies], (nsim, 1, 1))
    engine.site_xpos = np.zeros((nsim, model.nsite, 3))
    engine.failed = np.zeros(nsim, dtype=bool)
    engine._all = np.ones(nsim, dtype=np.bool_)
