"""An on-disk cache for loops compiled around a set of kernels (closures over other compiled
functions), such as the kinematic engine's trial loop: a few seconds of compiling in every
process otherwise (4.8 s of a reach run's start on this project's 2-core machine).

numba caches a closure under a hash of its cells' pickles, and a compiled function's pickle
differs in every process, so its own cache=True never finds an entry again (it adds one per run).
Here the key is what the compiled code is made of: the bytecode and source file of every
function the loop reaches through its cells and globals, and the values of the numbers, arrays
and tuples among them (a network's sizes). A loop whose cells hold anything else is compiled as
before, without a cache."""

from __future__ import annotations

import functools
import hashlib
import inspect
import pathlib
import types

import numpy as np
from numba.core.caching import FunctionCache
from numba.core.dispatcher import Dispatcher

try:  # numba's class of @intrinsic functions (farsa.lane_math's), a private name: kept out of the key if absent
    from numba.core.extending import _Intrinsic
except ImportError:  # pragma: no cover - another numba
    _Intrinsic = ()

_NUMBERS = (bool, int, float, complex, str, bytes, type(None), np.generic)


class _Uncacheable(Exception):
    pass


class _KeyedCache(FunctionCache):
    """numba's cache of compiled functions, under `key` in place of the cells' pickle."""

    def __init__(self, py_func, key: str):
        super().__init__(py_func)
        self._stable_key = key

    def _index_key(self, sig, codegen):
        return sig, codegen.magic_tuple(), self._stable_key


def cache_on_disk(dispatcher: Dispatcher) -> Dispatcher:
    """`dispatcher` (compiled lazily, not yet called) made to load and save its machine code under
    the key of what it is made of; unchanged where that cannot be told."""
    try:
        key = closure_key(dispatcher.py_func)
    except _Uncacheable:
        return dispatcher
    dispatcher._cache = _KeyedCache(dispatcher.py_func, key)
    return dispatcher


def closure_key(func: types.FunctionType) -> str:
    digest = hashlib.sha256()
    _feed_function(digest, func, set())
    return digest.hexdigest()


@functools.lru_cache(maxsize=None)
def _file_digest(path: str) -> bytes:
    return hashlib.sha256(pathlib.Path(path).read_bytes()).digest()


def _feed_function(digest, func, seen: set) -> None:
    if id(func) in seen:
        return
    seen.add(id(func))
    source = inspect.getsourcefile(func)
    if source is None:
        raise _Uncacheable(func)
    digest.update(f"{func.__module__}.{func.__qualname__}".encode())
    digest.update(_file_digest(source))
    for cell in func.__closure__ or ():
        _feed(digest, cell.cell_contents, seen, strict=True)
    for name in sorted(_global_names(func.__code__)):
        if name in func.__globals__:
            digest.update(name.encode())
            _feed(digest, func.__globals__[name], seen, strict=False)


def _global_names(code: types.CodeType) -> set:
    names = set(code.co_names)
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            names |= _global_names(const)
    return names


def _feed(digest, value, seen: set, strict: bool) -> None:
    """A value the compiled code freezes in: a cell's must be known; a global that is none of
    these (a class, a ufunc) comes from a source file already in the key."""
    if isinstance(value, Dispatcher):
        _feed_function(digest, value.py_func, seen)
    elif isinstance(value, types.FunctionType):
        _feed_function(digest, value, seen)
    elif isinstance(value, _Intrinsic):
        _feed_function(digest, value._defn, seen)
    elif isinstance(value, types.ModuleType):
        source = getattr(value, "__file__", None)
        digest.update(value.__name__.encode() + (_file_digest(source) if source else b""))
    elif isinstance(value, _NUMBERS):
        digest.update(repr((type(value).__name__, value)).encode())
    elif isinstance(value, np.ndarray):
        digest.update(repr((value.dtype.str, value.shape)).encode() + np.ascontiguousarray(value).tobytes())
    elif isinstance(value, tuple):
        digest.update(b"(%d" % len(value))
        for item in value:
            _feed(digest, item, seen, strict)
    elif strict:
        raise _Uncacheable(type(value))
