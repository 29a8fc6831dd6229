"""Engines: what advances a batch of simulations by one control step."""

import numpy as np


def running(ids, failed: np.ndarray):
    """The simulations of ids (None: all) that have not failed; None again if that is all."""
    if not failed.any():
        return ids
    ids = np.arange(len(failed)) if ids is None else np.asarray(ids)
    return ids[~failed[ids]]
