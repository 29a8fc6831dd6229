"""Ranges: each numeric key of a component's Config declares the values it takes, in its
dataclass field (`ranged`), and one function checks them all at compose time. The same
declaration gives the rule the workbench's config panel and `python -m farsa.registry --keys`
show. Cross-key rules stay beside the component that needs them (`farsa.errors.require`).
"""

from __future__ import annotations

import dataclasses
import math
import typing
from typing import Any

from omegaconf import DictConfig, OmegaConf

from .errors import RULES, ConfigKeyError


@dataclasses.dataclass(frozen=True)
class Range:
    """The values a numeric key takes; in a list or a dict, each number at any depth."""

    ge: float | None = None  # at least
    gt: float | None = None  # more than
    le: float | None = None  # at most
    lt: float | None = None  # less than
    length: int | None = None  # a list's length, where it has one
    rows: int | None = None  # a list of lists: each inner list's length

    def allows(self, value: float) -> bool:
        return (math.isfinite(value) and (self.ge is None or value >= self.ge) and (self.gt is None or value > self.gt)
                and (self.le is None or value <= self.le) and (self.lt is None or value < self.lt))

    def text(self) -> str:
        bounds = [f"{sign} {int(bound):,}" if float(bound).is_integer() and abs(bound) >= 1e5 else f"{sign} {bound:g}" for sign, bound in ((">=", self.ge), (">", self.gt), ("<=", self.le), ("<", self.lt))
                  if bound is not None]
        rule = " and ".join(bounds) or "a finite number"
        if self.rows:
            shape = f"{self.length} rows of {self.rows} values" if self.length else f"rows of {self.rows} values"
        else:
            shape = f"{self.length} values" if self.length else ""
        return f"{shape}, each {rule}" if shape else rule


def ranged(default=dataclasses.MISSING, *, factory=dataclasses.MISSING, **bounds):
    """A dataclass field with its Range (ge, gt, le, lt, length, rows): `x: float = ranged(0.5, gt=0, le=1)`;
    lists and dicts take `factory`: `ranged(factory=lambda: [1.0, 2.0], ge=0, length=2)`."""
    return dataclasses.field(default=default, default_factory=factory, metadata={"range": Range(**bounds)})


def _numbers(value, where: str):
    """(key, number) for each number in a value, at any depth of its lists and dicts."""
    if isinstance(value, bool) or value is None:
        return
    if isinstance(value, (int, float)):
        yield where, value
    elif isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            yield from _numbers(item, f"{where}[{i}]")
    elif isinstance(value, dict):
        for key, item in value.items():
            yield from _numbers(item, f"{where}.{key}")


def _shown(value) -> str:
    return repr(value) if not isinstance(value, float) or math.isfinite(value) else str(value)


def check_ranges(config_cls: type, values, where: str) -> None:
    """Every declared Range of config_cls (and of its nested dataclasses) against `values` (a
    DictConfig or dict of that component): a FarsaError naming the first key out of range."""
    plain = OmegaConf.to_container(values, resolve=True) if isinstance(values, DictConfig) else dict(values or {})
    hints = typing.get_type_hints(config_cls)
    for field in dataclasses.fields(config_cls):
        key, value = f"{where}.{field.name}" if where else field.name, plain.get(field.name)
        if dataclasses.is_dataclass(hints[field.name]) and isinstance(value, dict):
            check_ranges(hints[field.name], value, key)
            continue
        rule = field.metadata.get("range")
        if rule is None or value is None:
            continue
        RULES[key] = rule.text()
        if rule.length is not None and isinstance(value, list) and len(value) != rule.length:
            raise ConfigKeyError(f"{key} must be {rule.text()}, got {len(value)} values: {_shown(value)}")
        if rule.rows is not None and isinstance(value, list):
            for i, row in enumerate(value):
                if not isinstance(row, list) or len(row) != rule.rows:
                    raise ConfigKeyError(f"{key}[{i}] must be a list of {rule.rows} numbers, got {_shown(row)}")
        for name, number in _numbers(value, key):
            if not rule.allows(float(number)):
                raise ConfigKeyError(f"{name} must be {rule.text()}, got {_shown(number)}")


def undeclared(config_cls: type, where: str = "") -> list[str]:
    """The numeric keys of config_cls (and its nested dataclasses) that declare no Range."""
    hints, missing = typing.get_type_hints(config_cls), []
    for field in dataclasses.fields(config_cls):
        hint = hints[field.name]
        if dataclasses.is_dataclass(hint):
            missing += undeclared(hint, f"{where}{field.name}.")
        elif "range" not in field.metadata and any(t in (int, float) for t in _leaf_types(hint)):
            missing.append(where + field.name)
    return missing


def _leaf_types(hint) -> list:
    args = typing.get_args(hint)
    return [hint] if not args else [t for a in args for t in _leaf_types(a)]


def promote_ints(value):
    """A user's value with every integer, at any depth of its lists and dicts, as a float."""
    if isinstance(value, bool):
        return value
    if isinstance(value, int):
        return float(value)
    if isinstance(value, list):
        return [promote_ints(v) for v in value]
    if isinstance(value, dict):
        return {k: promote_ints(v) for k, v in value.items()}
    return value


def override_text(value) -> str:
    """A Python value as Hydra's override grammar writes it."""
    if isinstance(value, list):
        return "[" + ",".join(override_text(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ",".join(f"{k}:{override_text(v)}" for k, v in value.items()) + "}"
    return repr(value) if isinstance(value, float) else str(value)


def float_paths(config_cls: type, where: str = "") -> dict[str, Any]:
    """Each key of config_cls whose numbers are floats inside lists or dicts, with its type hint
    (for the promotion of integers a user typed: [[-0.3, 0], ...])."""
    hints, found = typing.get_type_hints(config_cls), {}
    for field in dataclasses.fields(config_cls):
        hint = hints[field.name]
        if dataclasses.is_dataclass(hint):
            found |= float_paths(hint, f"{where}{field.name}.")
        elif typing.get_args(hint) and float in _leaf_types(hint) and int not in _leaf_types(hint):
            found[where + field.name] = hint
    return found
