"""pycma's evolving state as plain arrays and JSON values, without pickle.

`export` walks a live CMAEvolutionStrategy's attributes, recursing into pycma's own
classes, and keeps the arrays, numbers, strings and lists of them; `load` writes them back
into a fresh strategy built with the same options (the template). Skipped are what the
constructor sets once and never changes (options, the genotype-phenotype map, the
bounds) and what is not state (loggers, timers, caches, bound functions); the strategy
parameters are kept, since the first tell finalises their negative weights. pycma draws
from NumPy's global RandomState, whose state goes with it. tests/test_contracts.py
checks that a run resumed from a checkpoint asks exactly what an uninterrupted one does.
"""

from __future__ import annotations

import copy

import numpy as np

SKIP = frozenset({"opts", "inopts", "inputargs", "logger", "timer", "gp", "boundary_handler", "const",
                  "more_to_write", "_stopdict", "callbackstop", "adapt_sigma._es_opts",
                  "sm._parameters", "sm._mueff", "sm._lam",  # a cache: the fresh strategy's own stays consistent
                  "sigma_vec._parameters", "_round_integer_variables",
                  "_tell2_args"})  # _tell2_args: the last tell's arguments, kept for debugging only
# key suffixes: a list of arrays; a numpy scalar; a list of floats, some of them numpy's (the mask
# says which: arithmetic on np.float64 and on float can differ in the last bit, as pow does)
ARRAY_LIST, SCALAR, FLOATS, NUMPY_MASK, ITEMS, RANGE = "#arrays", "#scalar", "#floats", "#numpy", "#items", "#range"


def _json(value) -> bool:
    """A value JSON keeps as it is (exact types: pycma's dict and list subclasses carry state of their own)."""
    if value is None or isinstance(value, (bool, int, float, str)):  # np.float64 is a float
        return True
    if type(value) is list:
        return all(_json(v) for v in value)
    if type(value) is dict:
        return all(type(k) is str and _json(v) for k, v in value.items())
    return False


def export(obj, prefix: str = "") -> dict:
    """{attribute path: array or JSON value} of obj's state."""
    out = {}
    for key, value in vars(obj).items():
        path = prefix + key
        if path in SKIP or callable(value) and not type(value).__module__.startswith("cma"):
            continue
        if isinstance(value, np.ndarray):
            out[path] = value.copy()
        elif isinstance(value, np.generic):
            out[path + SCALAR] = np.asarray(value)
        elif type(value) is list and value and all(isinstance(v, float) for v in value) \
                and any(isinstance(v, np.generic) for v in value):
            out[path + FLOATS] = np.array(value, dtype=np.float64)
            out[path + NUMPY_MASK] = np.array([isinstance(v, np.generic) for v in value])
        elif _json(value):
            out[path] = copy.deepcopy(value)  # pycma goes on changing its own lists and dicts
        elif type(value) is range:  # small populations: the selective mirrors' indices
            out[path + RANGE] = [value.start, value.stop, value.step]
        elif type(value) is list and all(isinstance(v, np.ndarray) for v in value):
            out[path + ARRAY_LIST] = np.array(value) if value else np.zeros(0)
        elif type(value).__module__.startswith("cma"):
            if isinstance(value, list):  # a list of pycma's own (recombination weights): its items too
                out[path + ITEMS] = [float(v) for v in value]
            out |= export(value, path + ".")
        else:
            raise TypeError(f"pycma state {path}: cannot store a {type(value).__name__} without pickle")
    return out


def load(obj, state: dict) -> None:
    """Write an export back into obj (a fresh strategy with the same options)."""
    for path, value in state.items():
        if path.endswith(NUMPY_MASK):
            continue
        if path.endswith(ITEMS):
            _attribute(obj, path[: -len(ITEMS)])[:] = value
            continue
        if path.endswith(FLOATS):
            mask = state[path[: -len(FLOATS)] + NUMPY_MASK]
            path, value = path[: -len(FLOATS)], [np.float64(v) if m else float(v) for v, m in zip(value, mask)]
        elif path.endswith(SCALAR):
            path, value = path[: -len(SCALAR)], np.asarray(value)[()]
        elif path.endswith(ARRAY_LIST):
            path, value = path[: -len(ARRAY_LIST)], [np.array(v) for v in value]
        elif path.endswith(RANGE):
            path, value = path[: -len(RANGE)], range(*value)
        elif isinstance(value, np.ndarray):
            value = value.copy()
        else:
            value = copy.deepcopy(value)
        owner, _, name = path.rpartition(".")
        setattr(_attribute(obj, owner), name, value)


def _attribute(obj, path: str):
    """obj.a.b for path "a.b" (obj itself for "")."""
    for part in filter(None, path.split(".")):
        obj = getattr(obj, part)
    return obj


def global_random_state() -> dict:
    kind, keys, pos, has_gauss, gauss = np.random.get_state()
    return {"kind": kind, "keys": keys.copy(), "pos": int(pos), "has_gauss": int(has_gauss), "gauss": float(gauss)}


def set_global_random_state(state: dict) -> None:
    np.random.set_state((state["kind"], np.asarray(state["keys"], dtype=np.uint32), state["pos"], state["has_gauss"],
                         state["gauss"]))
