"""What the engines share: skipping failed simulations, numba's threads, batches in arrays of their own."""

import numba
import numpy as np

from farsa.errors import FarsaError
from farsa.interfaces import Simulation


def running(ids, failed: np.ndarray):
    """The simulations of ids (None: all) that have not failed; None again if that is all."""
    if not failed.any():
        return ids
    ids = np.arange(len(failed)) if ids is None else np.asarray(ids)
    return ids[~failed[ids]]


def numba_threads(requested: int) -> int:
    """numba's threads for a request (0: all it has)."""
    return min(requested or numba.config.NUMBA_NUM_THREADS, numba.config.NUMBA_NUM_THREADS)


class ArraySimulation(Simulation):
    """A batch whose state lives in numpy arrays of its own, stepped by numba kernels (the kinematic engines)."""

    engine_name = "?"

    def __init__(self, model, nsim: int, threads: int):
        self.model, self.nsim, self.threads = model, nsim, threads
        self.qpos = np.tile(model.qpos0, (nsim, 1))
        self.qvel = np.zeros((nsim, model.nv))
        self.ctrl = np.zeros((nsim, model.nu))
        mocap_bodies = np.flatnonzero(model.body_mocapid >= 0)
        mocap_bodies = mocap_bodies[np.argsort(model.body_mocapid[mocap_bodies])]
        self.mocap_pos = np.tile(model.body_pos[mocap_bodies], (nsim, 1, 1))
        self.site_xpos = np.zeros((nsim, model.nsite, 3))
        self.failed = np.zeros(nsim, dtype=bool)
        self._all = np.ones(nsim, dtype=np.bool_)

    def reset(self, qpos0: np.ndarray) -> None:
        numba.set_num_threads(self.threads)  # numba's pool is per process: set it for this batch
        self.qpos[:] = qpos0
        self.qvel[:] = 0
        self.failed[:] = False

    def _active(self, ids) -> np.ndarray:
        if ids is None:
            return self._all
        active = np.zeros(self.nsim, dtype=np.bool_)
        active[ids] = True
        return active

    def field(self, name: str) -> np.ndarray:
        raise FarsaError(f"engine={self.engine_name} has no {name}; use engine=dynamic")
