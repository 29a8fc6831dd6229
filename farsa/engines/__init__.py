"""Engines: what advances a batch of simulations by one control step."""

import os

import numpy as np

# numba's OpenMP threads sleep between kernels instead of spinning: on a shared machine
# spinning threads fight for the cores, and a 2-thread kinematic2d run measured 2x slower
# (35,000x vs 69,000x real time, Khepera discrimination, 2 cores under load). Set before
# any kernel runs; a value already in the environment wins.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")


def running(ids, failed: np.ndarray):
    """The simulations of ids (None: all) that have not failed; None again if that is all."""
    if not failed.any():
        return ids
    ids = np.arange(len(failed)) if ids is None else np.asarray(ids)
    return ids[~failed[ids]]
