"""`<run dir>/checkpoint.npz`: everything a run needs to continue, bit for bit.

Arrays are stored as arrays; everything else (RNG states, curriculum, history) as one
JSON string. Written to a temporary file, fsynced, then os.replace'd, so a kill at any
moment leaves the previous checkpoint or the new one, never half of one. Read with
allow_pickle=False: opening someone else's checkpoint cannot run code.
"""

from __future__ import annotations

import json
import os
import pathlib

import numpy as np

from .errors import FarsaError

NAME = "checkpoint.npz"


def save(run_dir, arrays: dict[str, np.ndarray], meta: dict) -> None:
    path = pathlib.Path(run_dir) / NAME
    tmp = path.with_name(f".{NAME}.{os.getpid()}.tmp")
    with open(tmp, "wb") as stream:
        np.savez(stream, __meta__=np.array(json.dumps(meta)), **arrays)
        stream.flush()
        os.fsync(stream.fileno())
    os.replace(tmp, path)


def load(run_dir) -> tuple[dict[str, np.ndarray], dict]:
    path = pathlib.Path(run_dir) / NAME
    if not path.is_file():
        raise FarsaError(f"nothing to resume in {run_dir}: it has no {NAME} (was the run started there?)")
    try:
        with np.load(path, allow_pickle=False) as stored:
            arrays = {k: stored[k] for k in stored.files if k != "__meta__"}
            meta = json.loads(str(stored["__meta__"]))
    except (ValueError, OSError, KeyError) as err:
        raise FarsaError(f"{path} is unreadable ({err}); it cannot be resumed") from None
    return arrays, meta
