"""Resuming a run: what may change on a resume, and the checks before one (beside checkpoint.py)."""

from __future__ import annotations

import pathlib

from omegaconf import DictConfig, OmegaConf

from .. import schema
from ..errors import FarsaError


# keys that may change on resume: they do not change how the run evolves (selection: only
# which genome its end post-evaluates)
RESUMABLE_CHANGES = ("algorithm.generations", "resume", "engine.threads", "action", "test.run", "test.engine", "test.lesion",
                     "test.clamp", "test.genome", "replay.on_improvement", "replay.at_end", "replay.every", "replay.trial",
                     "selection.parents", "selection.champions", "evaluator")


def _flatten(tree, prefix="") -> dict:
    if isinstance(tree, dict):
        out = {}
        for key, value in tree.items():
            out |= _flatten(value, f"{prefix}{key}.")
        return out
    return {prefix[:-1]: tree}


def _with_new_defaults(config: dict) -> dict:
    """A run's saved config with the keys its components gained since, at their defaults: an
    option added later (algorithm.diagonal) does not stop an older run from resuming."""
    filled = dict(config)
    for group, kind in schema.GROUP_KINDS.items():
        entry = config.get(group)
        if isinstance(entry, dict) and "name" in entry:
            try:
                _, merged = schema.component_config(kind, entry, group)
            except FarsaError:  # a component or key since removed: compared as it was
                continue
            filled[group] = OmegaConf.to_container(merged)
    return filled


def check_resumable(run_dir: pathlib.Path, cfg: DictConfig) -> None:
    """Refuse a resume whose config would change the results, or of a run that is done."""
    from ..config import resolved_yaml
    from ..runread import RunRecord
    from .checkpoint import load

    meta = load(run_dir)
    before = _flatten(_with_new_defaults(OmegaConf.to_container(OmegaConf.create(meta["config"]))))
    now = _flatten(OmegaConf.to_container(OmegaConf.create(resolved_yaml(cfg))))
    changed = sorted(k for k in before.keys() | now.keys() if before.get(k) != now.get(k)
                     and not any(k == free or k.startswith(free + ".") for free in RESUMABLE_CHANGES))
    if changed:
        shown = ", ".join(f"{k} ({before.get(k)!r} -> {now.get(k)!r})" for k in changed[:4])
        raise FarsaError(f"cannot resume {run_dir}: the config differs on {shown}; only "
                         f"{', '.join(RESUMABLE_CHANGES[:1] + RESUMABLE_CHANGES[2:3] + RESUMABLE_CHANGES[-1:])} may change")
    done, wanted = meta["generation"] + 1, int(cfg.algorithm.generations)
    if done >= wanted and RunRecord(run_dir).post_evaluation is not None:
        raise FarsaError(f"{run_dir} already finished {done} generations; raise algorithm.generations to go on")
    if done > wanted:
        raise FarsaError(f"{run_dir} has already run {done} generations; algorithm.generations={wanted} would end it "
                         f"in the past: give {done} or more")


def check_resume_target(overrides: list[str]) -> None:
    """Before Hydra makes any dir: resume=true needs hydra.run.dir naming a run with a checkpoint."""
    from .checkpoint import NAME

    given = [o.split("=", 1)[1] for o in overrides if o.startswith("hydra.run.dir=")]
    if not given:
        raise FarsaError("resume=true needs hydra.run.dir=<the run dir to continue>")
    if not (pathlib.Path(given[0]) / NAME).is_file():
        raise FarsaError(f"nothing to resume at {given[0]}: no {NAME} there")
