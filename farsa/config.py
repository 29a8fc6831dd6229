"""Composing the Hydra config, with errors a user can act on."""

from __future__ import annotations

import dataclasses
import difflib

import importlib.resources
import inspect
import typing
from typing import Iterable

from hydra import compose as hydra_compose
from hydra import initialize_config_module
from hydra.core.global_hydra import GlobalHydra
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException, MissingConfigException
from omegaconf import DictConfig, OmegaConf

from . import registry, schema
from .errors import ConfigKeyError, FarsaError, closest

CONFIG_MODULE = "farsa.conf"
CONFIG_NAME = "config"
PRESET_GROUP = "experiment"  # conf/experiment/<robot>_<task>.yaml: a robot and a task wired together


def groups() -> dict[str, list[str]]:
    """Each config group and its options, read from the installed conf package."""
    root = importlib.resources.files(CONFIG_MODULE)
    found = {}
    for entry in root.iterdir():
        if entry.is_dir() and not entry.name.startswith(("_", ".")):
            found[entry.name] = sorted(p.name[:-5] for p in entry.iterdir() if p.name.endswith(".yaml"))
    return found


def preset_name(robot: str, task: str) -> str:
    return f"{robot}_{task}"


def robots_for(task: str, known: dict[str, list[str]]) -> list[str]:
    """The robots that `task` has an experiment preset for."""
    return [r for r in known.get("robot", []) if preset_name(r, task) in known.get(PRESET_GROUP, [])]


def with_preset(overrides: list[str]) -> list[str]:
    """+robot=R +task=T (sweeps too) become their experiment preset(s), +experiment=R_T.

    A preset (conf/experiment/R_T.yaml) selects the robot and the task, wires the task to
    the robot (joint, site and device names) and sets the experiment's defaults (engine,
    network, algorithm). Anything else given on the command line still wins. A task with
    no preset at all carries its own wiring and runs as it is.
    """
    known = groups()
    parsed = OverridesParser.create().parse_overrides(list(overrides))
    chosen, kept = {}, []
    for line, override in zip(overrides, parsed):
        key = override.get_key_element().lstrip("+~")
        if key in ("robot", "task") and not line.startswith("~"):
            values = list(override.sweep_string_iterator()) if override.is_sweep_override() else [override.value()]
            chosen[key] = [str(v) for v in values]
        else:
            kept.append(line)
    if PRESET_GROUP in {o.get_key_element().lstrip("+~") for o in parsed} or not {"robot", "task"} <= chosen.keys():
        return list(overrides)  # an explicit preset, or a robot or task missing (check() names it)
    names = []
    for task in chosen["task"]:
        for robot in chosen["robot"]:
            if preset_name(robot, task) not in known.get(PRESET_GROUP, []):
                supported = robots_for(task, known)
                if task not in known.get("task", []) or robot not in known.get("robot", []) or not supported:
                    return list(overrides)  # an unknown name (_check_group_choices says which), or no presets
                raise ConfigKeyError(
                    f"task '{task}' has no preset for robot '{robot}'; it runs on: {', '.join(supported) or 'no robot yet'} "
                    f"(add conf/{PRESET_GROUP}/{preset_name(robot, task)}.yaml to wire it to {robot})")
            names.append(preset_name(robot, task))
    return kept + [f"+{PRESET_GROUP}={','.join(names)}"]


def first_of_sweeps(overrides: Iterable[str]) -> list[str]:
    """A multirun's overrides with each sweep replaced by its first value."""
    parsed = OverridesParser.create().parse_overrides(list(overrides))
    out = []
    for override in parsed:
        if override.is_sweep_override():
            value = next(iter(override.sweep_string_iterator()))
            out.append(f"{override.get_key_element()}={value}")
        else:
            out.append(override.input_line)
    return out


def _check_group_choices(overrides: list[str], known: dict[str, list[str]]) -> None:
    for line in overrides:
        key, _, value = line.lstrip("+~").partition("=")
        if key in known and value and value not in known[key]:
            raise ConfigKeyError(
                f"unknown {key} '{value}'{closest(value, known[key])}; available: {', '.join(known[key])}"
            )


def _check_value_keys(cfg: DictConfig, overrides: list[str], known: dict[str, list[str]]) -> None:
    """Name the first override key that the composed config lacks, with the closest one."""
    for line in overrides:
        if line.startswith(("+", "~")):
            continue
        key = line.partition("=")[0]
        if key in known:
            continue
        node, path = cfg, []
        for part in key.split("."):
            if not isinstance(node, DictConfig):
                break
            if part not in node:
                options = [str(k) for k in node.keys()]
                match = difflib.get_close_matches(part, options, n=1, cutoff=0.5)
                hint = f" (did you mean '{'.'.join(path + match)}'?)" if match else ""
                where = f" in '{'.'.join(path)}'" if path else ""
                raise ConfigKeyError(f"unknown key '{key}'{hint}; valid keys{where}: {', '.join(options)}")
            node = node[part]
            path.append(part)


def compose(overrides: list[str] | None = None, validate: bool = True) -> DictConfig:
    """The composed, checked config for these overrides (as on the command line)."""
    overrides = list(overrides or [])
    registry.load_builtins()
    schema.store_schemas()
    known = groups()
    user = [o for o in overrides if not o.lstrip("+~").startswith("hydra")]
    _check_group_choices(user, known)
    user = with_preset(user)
    group_lines = [o for o in user if o.lstrip("+~").partition("=")[0] in known]
    if GlobalHydra.instance().is_initialized():
        GlobalHydra.instance().clear()
    with initialize_config_module(config_module=CONFIG_MODULE, version_base="1.3"):
        try:
            base = hydra_compose(CONFIG_NAME, overrides=group_lines)
            _check_value_keys(base, user, known)
            user = [_floats_as_typed(line, base) for line in user]
            cfg = hydra_compose(CONFIG_NAME, overrides=user)
        except MissingConfigException as err:
            raise ConfigKeyError(str(err).splitlines()[0]) from None
        except HydraException as err:
            raise ConfigKeyError(_hydra_message(err)) from None
    if validate:
        check(cfg)
    return cfg


def _floats_as_typed(line: str, base: DictConfig) -> str:
    """An override of a list or dict of floats with its integers written as floats: OmegaConf refuses
    an int inside a nested list of floats ([[-0.3, 0], ...]), though a user types it so."""
    key, _, text = line.partition("=")
    group, _, rest = key.lstrip("+~").partition(".")
    kind = schema.GROUP_KINDS.get(group)
    if not kind or not rest or not text or not isinstance(base.get(group), DictConfig) or "name" not in base[group]:
        return line
    try:
        paths = schema.float_paths(registry.lookup(kind, base[group].name).Config)
        if rest not in paths:
            return line
        [override] = OverridesParser.create().parse_overrides([line])
    except Exception:  # noqa: BLE001 - a line Hydra cannot parse is left for Hydra to report
        return line
    if override.is_sweep_override():
        return line
    value = override.value()
    return f"{key}={schema.override_text(schema.promote_ints(value))}" if isinstance(value, (list, dict)) else line


def typed_overrides(overrides: list[str]) -> list[str]:
    """Overrides (a preset's already chosen) with the integers of float lists written as floats,
    for Hydra's own composition of a command line (see _floats_as_typed)."""
    known = groups()
    group_lines = [o for o in overrides if o.lstrip("+~").partition("=")[0] in known]
    if GlobalHydra.instance().is_initialized():
        GlobalHydra.instance().clear()
    with initialize_config_module(config_module=CONFIG_MODULE, version_base="1.3"):
        base = hydra_compose(CONFIG_NAME, overrides=first_of_sweeps(group_lines))
    return [_floats_as_typed(line, base) for line in overrides]


def _hydra_message(err: Exception) -> str:
    cause = err
    while cause is not None:
        line = schema.describe_error(cause)
        if line:
            return line
        cause = cause.__cause__ or cause.__context__
    return str(err).splitlines()[0]


def check(cfg: DictConfig) -> None:
    """What composition cannot see: the action, and that a robot and a task are chosen."""
    known = {f.name for f in dataclasses.fields(schema.FarsaConfig)} | {"hydra"}
    for key in cfg.keys():
        if key not in known:
            raise ConfigKeyError(f"unknown top-level key '{key}'{closest(key, known)}; farsa builds components only "
                                 f"from its registry (no _target_), from the keys: {', '.join(sorted(known - {'hydra'}))}")
    if cfg.action not in schema.ACTIONS:
        raise ConfigKeyError(f"unknown action '{cfg.action}'{closest(cfg.action, schema.ACTIONS)}; use one of {', '.join(schema.ACTIONS)}")
    for group in ("robot", "task"):
        if cfg.get(group) is None:
            options = ", ".join(groups().get(group, []))
            raise FarsaError(f"no {group} chosen: add +{group}=<name> (available: {options})")
    check_ranges(cfg)
    _check_devices(cfg)


def check_ranges(cfg: DictConfig) -> None:
    """Every numeric key against the range its component declares (farsa.ranges)."""
    top = {f.name: cfg.get(f.name) for f in dataclasses.fields(schema.FarsaConfig) if f.name not in schema.GROUP_KINDS}
    schema.check_ranges(schema.FarsaConfig, OmegaConf.create(top), "")
    for group, kind in schema.GROUP_KINDS.items():
        if cfg.get(group) is not None and cfg[group].get("name"):
            schema.check_ranges(registry.lookup(kind, cfg[group].name).Config, cfg[group], group)


def _check_devices(cfg: DictConfig) -> None:
    """The task's device entries against their components' schemas and ranges, before anything is built."""
    task_cls, task_cfg = schema.component_config("task", cfg.task, "task")
    sensors, actuators = task_cls(task_cfg).devices()
    for kind, entries in (("sensor", sensors), ("actuator", actuators)):
        for i, entry in enumerate(entries):
            cls, merged = schema.component_config(kind, entry, f"{kind}s[{i}]")
            schema.check_ranges(cls.Config, merged, f"task.{kind}s[{i}]")


def resolved_yaml(cfg: DictConfig) -> str:
    plain = OmegaConf.to_container(cfg, resolve=True)
    plain.pop("hydra", None)
    return OmegaConf.to_yaml(plain)


def schema_help(cls, prefix: str = "") -> dict[str, str]:
    """Each field's help from its dataclass's source (and its bases' and nested dataclasses'): the
    comment beside the field, or else the comment lines just above it."""
    found: dict[str, str] = {}
    for base in reversed(cls.__mro__):
        if not dataclasses.is_dataclass(base):
            continue
        try:
            lines = inspect.getsource(base).splitlines()
        except (OSError, TypeError):  # no source (a frozen build): no help from it
            continue
        names, above, in_block = {f.name for f in dataclasses.fields(base)}, [], False
        for line in lines[1:]:
            text = line.strip()
            if text.startswith("#"):  # a comment block: the help of the fields under it, up to a blank line
                above = (above if in_block else []) + [text.lstrip("#").strip()]
                in_block = True
                continue
            in_block = False
            if not text:
                above = []
                continue
            name = text.split(":", 1)[0].strip()
            code, _, beside = text.partition("  #")
            if ":" in code and name in names and (beside.strip() or above):
                found[prefix + name] = beside.strip() or " ".join(above)
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        if dataclasses.is_dataclass(hints.get(f.name)):
            found |= schema_help(hints[f.name], f"{prefix}{f.name}.")
    return found


def key_help(cfg) -> dict[str, str]:
    """Each key's help: the comment beside it in the shipped YAML ({"task.trial_steps": "15 s of ..."}),
    else its schema's (the component's Config dataclass), for the top-level config and the options
    `cfg` chose (cfg.robot.name, cfg.task.name, ...)."""
    found = schema_help(schema.FarsaConfig)
    for group, kind in schema.GROUP_KINDS.items():
        name = (cfg.get(group) or {}).get("name")
        try:
            found |= schema_help(registry.lookup(kind, name).Config, f"{group}.") if name else {}
        except FarsaError:  # an unknown component: its error comes from the compiler
            pass
    root = importlib.resources.files(CONFIG_MODULE)
    sources = [("", root / f"{CONFIG_NAME}.yaml")]
    robot, task = (cfg.get("robot") or {}).get("name"), (cfg.get("task") or {}).get("name")
    if (root / PRESET_GROUP / f"{robot}_{task}.yaml").is_file():  # the preset's keys are global (@package _global_)
        sources.append(("", root / PRESET_GROUP / f"{robot}_{task}.yaml"))
    for group in ("robot", "task", "network", "algorithm", "engine", "evaluator", "logger"):
        name = (cfg.get(group) or {}).get("name")
        if name and (root / group / f"{name}.yaml").is_file():
            sources.append((f"{group}.", root / group / f"{name}.yaml"))
    for prefix, path in sources:
        stack: list[tuple[int, str]] = []  # (indent, key) of the mappings around a line
        for line in path.read_text().splitlines():
            text, _, comment = line.partition(" #")
            if not text.strip() or text.lstrip().startswith(("#", "-")) or ":" not in text:
                continue
            indent = len(text) - len(text.lstrip())
            key = text.strip().split(":", 1)[0]
            stack = [(i, k) for i, k in stack if i < indent] + [(indent, key)]
            if comment.strip():
                found[prefix + ".".join(k for _, k in stack)] = comment.strip().lstrip("#").strip()
    return found


def engine_config(name: str) -> DictConfig:
    """The shipped YAML option of the engine group called name."""
    options = groups()["engine"]
    if name not in options:
        raise FarsaError(f"unknown engine '{name}'{closest(name, options)}; available: {', '.join(options)}")
    cfg = OmegaConf.create((importlib.resources.files(CONFIG_MODULE) / "engine" / f"{name}.yaml").read_text())
    cfg.pop("defaults", None)
    return cfg
