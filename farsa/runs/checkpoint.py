"""`<run dir>/checkpoint.npz`: everything a run needs to continue, bit for bit.

A checkpoint is one nested dict (the algorithm's state, the curriculum, the generation, ...)
stored as it is: every numpy array is an array of the npz, named by its path
("algorithm/parents"), and the rest is one JSON tree in which each array is a reference
{"__array__": path}. Written to a temporary file, fsynced, then os.replace'd, so a kill
at any moment leaves the previous checkpoint or the new one, never half of one. Read with
allow_pickle=False: opening someone else's checkpoint cannot run code.
"""

from __future__ import annotations

import json
import os
import pathlib

import numpy as np

from ..errors import FarsaError

NAME = "checkpoint.npz"
FORMAT = 3
# 1: before the algorithms' state became an explicit value (farsa 0.1); 2: with the run's history of
# generations, rewritten every generation (5 MB by generation 4700 of a reach run), which the run log holds
READABLE = (2, 3)
ARRAY = "__array__"


def _split(tree, path: str, arrays: dict):
    if isinstance(tree, np.ndarray):
        arrays[path] = tree
        return {ARRAY: path}
    if isinstance(tree, dict):
        return {str(k): _split(v, f"{path}/{k}" if path else str(k), arrays) for k, v in tree.items()}
    if isinstance(tree, (list, tuple)):
        return [_split(v, f"{path}/{i}", arrays) for i, v in enumerate(tree)]
    if isinstance(tree, np.generic):
        return tree.item()
    return tree


def _join(tree, arrays: dict):
    if isinstance(tree, dict):
        if set(tree) == {ARRAY}:
            return arrays[tree[ARRAY]]
        return {k: _join(v, arrays) for k, v in tree.items()}
    if isinstance(tree, list):
        return [_join(v, arrays) for v in tree]
    return tree


def save(run_dir, state: dict) -> None:
    path = pathlib.Path(run_dir) / NAME
    tmp = path.with_name(f".{NAME}.{os.getpid()}.tmp")
    arrays: dict[str, np.ndarray] = {}
    meta = _split({"format": FORMAT} | state, "", arrays)
    with open(tmp, "wb") as stream:
        np.savez(stream, __meta__=np.array(json.dumps(meta)), **arrays)
        stream.flush()
        os.fsync(stream.fileno())
    os.replace(tmp, path)


def load(run_dir) -> dict:
    path = pathlib.Path(run_dir) / NAME
    if not path.is_file():
        raise FarsaError(f"nothing to resume in {run_dir}: it has no {NAME} (was the run started there?)")
    try:
        with np.load(path, allow_pickle=False) as stored:
            arrays = {k: stored[k] for k in stored.files if k != "__meta__"}
            meta = json.loads(str(stored["__meta__"]))
    except (ValueError, OSError, KeyError) as err:
        raise FarsaError(f"{path} is unreadable ({err}); it cannot be resumed") from None
    if meta.get("format") not in READABLE:
        raise FarsaError(f"{path} is a checkpoint of another farsa (format {meta.get('format', 1)}, this one reads "
                         f"{' and '.join(map(str, READABLE))}); start the run again, or resume it with the farsa that wrote it")
    return _join(meta, arrays)
