"""Dataclass schemas: the top-level config, and checking a component's options.

Each component class carries a `Config` dataclass. The config groups' YAML files list
their component's schema first in their defaults (`/schema/<group>/<component>@_here_`,
stored in Hydra's ConfigStore by `store_schemas`), so composition itself rejects unknown
keys and wrong types. Lists of
components (sensors, actuators) are checked here, at compile time, against the schema
of the component each entry names.
"""

from __future__ import annotations

import dataclasses
from typing import Any, List, Optional

from hydra.core.config_store import ConfigStore
from omegaconf import DictConfig, OmegaConf
from omegaconf import errors as oc_errors

from . import registry
from .errors import ConfigKeyError, closest
from .ranges import check_ranges, float_paths, override_text, promote_ints, ranged, undeclared  # noqa: F401 (the schema's API)

GROUP_KINDS = {"robot": "robot", "task": "task", "network": "network", "algorithm": "algorithm", "engine": "engine",
              "evaluator": "evaluator", "logger": "logger"}


@dataclasses.dataclass
class TestConfig:
    run: Optional[str] = None  # the run dir whose best individual to post-evaluate
    engine: Optional[str] = None  # post-evaluate on this engine instead of the run's own
    lesion: List[str] = dataclasses.field(default_factory=list)  # neurons silenced (output 0): hidden.2, motor.0
    clamp: Any = None  # neurons fixed at a value, {motor.3: 0.5} (Any: OmegaConf cannot merge into a None dict)
    # one individual, tested as it is (no selection): generation:K (that generation's champion),
    # candidate:K (the final population's K-th candidate, the workbench's "final candidate K") or result
    # (the genome the run's post-evaluation logged); null: selected again as at the run's end
    genome: Optional[str] = None
    # a quality-diversity run's elite, tested as it is: [i, j] (its grid cell) or best (the fittest elite)
    cell: Any = None
    # the task's settings changed for the test, {table_lowering_steps: 20}: the same individual on a
    # stricter test (the command line's task.* settings are the run's own under action=test)
    task: Any = None


@dataclasses.dataclass
class ReplayConfig:
    # which full trials of the best individual go to <run dir>/replays/ (see farsa/replay.py)
    on_improvement: bool = True  # each generation whose best fitness beats every earlier one
    at_end: bool = True  # the last generation's best
    every: int = ranged(0, ge=0)  # also every N generations; 0: no
    trial: int = ranged(0, ge=0)  # which of the generation's trials


@dataclasses.dataclass
class SelectionConfig:
    # which genome is post-evaluated at the end of a run and in action=test (see farsa/selection.py)
    parents: bool = True  # re-test the final population's candidates (a GA's parents)
    champions: int = ranged(20, ge=0, le=10000)  # and up to this many distinct per-generation champions; with parents=false and 0: the last best
    # the report's figure candidates are ranked by; null: the task's headline (the paper's rule).
    # A task lists the others it offers (Task.ranking_figures), e.g. the grasp's held_long_rate
    rank_by: Optional[str] = None


@dataclasses.dataclass
class LogConfig:
    # every individual's behaviour descriptors and fitness each generation (/farsa/behaviours), where the
    # task declares descriptors: any algorithm's coverage and QD score, measured as a QD run's
    behaviours: bool = False


@dataclasses.dataclass
class FarsaConfig:
    seed: int = ranged(1, ge=0, le=2**32 - 1)  # the run's random seed: the same seed, config and code give the same run
    action: str = "evolve"  # evolve | compile | test
    resume: bool = False
    test: TestConfig = dataclasses.field(default_factory=TestConfig)
    replay: ReplayConfig = dataclasses.field(default_factory=ReplayConfig)
    selection: SelectionConfig = dataclasses.field(default_factory=SelectionConfig)
    log: LogConfig = dataclasses.field(default_factory=LogConfig)
    robot: Any = None
    task: Any = None
    network: Any = None
    algorithm: Any = None
    engine: Any = None
    evaluator: Any = None
    logger: Any = None  # a tracker that mirrors the run log (logger=tensorboard | wandb | mlflow); null: none


ACTIONS = ("evolve", "compile", "test")


def store_schemas() -> None:
    """Put the top-level schema and every group component's schema in the ConfigStore."""
    store = ConfigStore.instance()
    store.store(name="farsa_schema", node=FarsaConfig)
    for group, kind in GROUP_KINDS.items():
        for name in registry.available(kind):
            store.store(group=f"schema/{group}", name=name, node=registry.lookup(kind, name).Config)


def describe_error(err: Exception) -> str | None:
    """One line for an OmegaConf error, naming the key; None if err is not one."""
    if not isinstance(err, oc_errors.OmegaConfBaseException):
        return None
    key = getattr(err, "full_key", None) or ""
    message = str(getattr(err, "msg", "") or err).splitlines()[0]
    if isinstance(err, (oc_errors.ConfigAttributeError, oc_errors.ConfigKeyError)):
        node = getattr(err, "parent_node", None)
        leaf = key.rsplit(".", 1)[-1]
        valid = list(node.keys()) if isinstance(node, DictConfig) else []
        return f"unknown key '{key}'{closest(leaf, valid)}" + (f"; valid keys here: {', '.join(map(str, valid))}" if valid else "")
    if isinstance(err, oc_errors.ValidationError):
        return f"bad value for '{key}': {message}"
    return f"{key}: {message}" if key else message


def component_config(kind: str, entry: Any, where: str) -> tuple[type, DictConfig]:
    """The component class an entry names, and the entry checked against its schema."""
    if not isinstance(entry, (DictConfig, dict)) or "name" not in entry:
        raise ConfigKeyError(f"{where}: each {kind} needs a 'name'; available: {', '.join(registry.available(kind))}")
    cls = registry.lookup(kind, entry["name"])
    schema = OmegaConf.structured(cls.Config)
    # resolve while the entry is still attached to the whole config (interpolations)
    given = OmegaConf.create(OmegaConf.to_container(entry, resolve=True) if isinstance(entry, DictConfig) else entry)
    for key in given.keys():
        if key not in schema:
            raise ConfigKeyError(
                f"unknown key '{where}.{key}' for {kind} '{entry['name']}'{closest(key, schema.keys())}; "
                f"valid keys: {', '.join(map(str, schema.keys()))}"
            )
    try:
        merged = OmegaConf.merge(schema, given)
    except oc_errors.OmegaConfBaseException as err:
        raise ConfigKeyError(f"{where}: {describe_error(err)}") from None
    return cls, merged
