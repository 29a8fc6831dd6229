"""A genome cut into named blocks of parameters (weights, biases, ...), shared by the networks."""

from __future__ import annotations

import numpy as np


def layout(blocks: list[tuple[str, tuple]]) -> tuple[dict[str, tuple[slice, tuple]], int]:
    """{name: (slice of the genome, shape)} for blocks laid end to end, and their total size."""
    placed, offset = {}, 0
    for name, shape in blocks:
        size = int(np.prod(shape))
        placed[name] = (slice(offset, offset + size), shape)
        offset += size
    return placed, offset


def view(params: np.ndarray, placed: dict, name: str) -> np.ndarray:
    """(P, *shape): block `name` of P genomes."""
    sl, shape = placed[name]
    return params[:, sl].reshape((len(params),) + shape)
