"""The cells of a grid over behaviour descriptors, binned as pyribs's GridArchive bins them:
what the archive heat map, test.cell, novelty search's archive view and the comparison of
any run's coverage (from /farsa/behaviours) share."""

from __future__ import annotations

import numpy as np

EPSILON = 1e-6  # pyribs's: a value on a boundary, after float error, falls in the upper cell


def cell_of(descriptors, bounds, cells: int) -> np.ndarray:
    """(N, D) grid indices of (N, D) descriptors, each within [0, cells - 1]."""
    x = np.asarray(descriptors, dtype=np.float64).reshape(-1, len(bounds))
    low, high = np.asarray(bounds, dtype=np.float64).T
    index = ((cells * (x - low) + EPSILON) / (high - low)).astype(np.int64)
    return np.clip(index, 0, cells - 1)


def best_per_cell(descriptors, fitness, bounds, cells: int) -> np.ndarray:
    """Indices of the highest fitness in each filled cell (the first of equals), in cell order."""
    fitness = np.asarray(fitness, dtype=np.float64)
    if not len(fitness):
        return np.zeros(0, dtype=np.int64)
    flat = np.ravel_multi_index(cell_of(descriptors, bounds, cells).T, [cells] * len(bounds))
    order = np.lexsort((np.arange(len(fitness)), -fitness, flat))  # by cell, then best first
    first = np.ones(len(order), dtype=bool)
    first[1:] = flat[order][1:] != flat[order][:-1]
    return order[first]


def coverage_and_qd_score(descriptors, fitness, bounds, cells: int) -> tuple[float, float]:
    """The share of cells filled and the QD score (the sum of each cell's best fitness)."""
    kept = best_per_cell(descriptors, fitness, bounds, cells)
    return len(kept) / cells ** len(bounds), float(np.sum(np.asarray(fitness, dtype=np.float64)[kept]))
