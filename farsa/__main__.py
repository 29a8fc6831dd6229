"""`python -m farsa +robot=icub +task=reach [key=value ...]`: the Hydra app.

action=evolve (default) evolves and post-evaluates; action=compile prints the compiled
experiment graph; action=test post-evaluates the best individual of test.run.
"""

from __future__ import annotations

import json
import logging
import os
import pathlib
import shutil
import sys

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from . import registry, schema
from .config import compose, first_of_sweeps, typed_overrides, with_preset
from .errors import FarsaError
from .evolution import Interrupted
from .sweep_report import FAILED_JOBS, MARKER

log = logging.getLogger("farsa")

# options of Hydra's own that take a value, so the value is not read as an override
_FLAGS_WITH_VALUE = {"--cfg", "-c", "--package", "-p", "--config-path", "-cp", "--config-name", "-cn",
                     "--config-dir", "-cd", "--info", "-i", "--experimental-rerun"}


def _override_positions(argv: list[str]) -> list[int] | None:
    """Where the overrides are in argv, or None when Hydra is asked for help or info only."""
    positions, skip = [], False
    for i, arg in enumerate(argv):
        if skip:
            skip = False
            continue
        if arg in ("--help", "-h", "--hydra-help", "--version", "--shell-completion", "-sc"):
            return None
        if arg in _FLAGS_WITH_VALUE:
            skip = True
        elif not arg.startswith("-"):
            positions.append(i)
    return positions


def _user_overrides(argv: list[str]) -> list[str] | None:
    """The overrides in argv, or None when Hydra is asked for help or info only."""
    positions = _override_positions(argv)
    return None if positions is None else [argv[i] for i in positions]


def _argv_with_preset(argv: list[str]) -> list[str]:
    """argv with +robot=R +task=T replaced by their experiment preset (farsa.config.with_preset)."""
    positions = _override_positions(argv) or []
    flags = [arg for i, arg in enumerate(argv) if i not in positions]
    return flags + typed_overrides(with_preset([argv[i] for i in positions]))


def run(cfg: DictConfig) -> int:
    from .experiment import Experiment

    overrides = list(HydraConfig.get().overrides.task) if HydraConfig.initialized() else []
    run_dir = pathlib.Path(HydraConfig.get().runtime.output_dir) if HydraConfig.initialized() else pathlib.Path.cwd()
    if cfg.action == "test":
        return _test(cfg, run_dir)
    experiment = Experiment(cfg)
    if cfg.action == "compile":
        print(format_graph(experiment.describe()))
        return 0
    if cfg.resume:
        check_resumable(run_dir, cfg)
    elif (run_dir / "run.mcap").exists():
        raise FarsaError(f"{run_dir} already holds a run; resume it with resume=true, or choose another hydra.run.dir")
    try:
        experiment.evolve(run_dir, overrides=overrides, resume=cfg.resume)
    except Interrupted as stop:
        log.warning("%s", stop)
        print(f"farsa: {stop} hydra.run.dir={run_dir}", file=sys.stderr)
        sys.exit(128 + stop.signum)
    log.info("run log: %s (look at it: python -m farsa.analysis fitness|neurons|replay|lesion %s; "
             "python -m farsa.view %s)", run_dir, run_dir, run_dir)
    return 0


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
    from .checkpoint import load
    from .config import resolved_yaml
    from .runread import RunRecord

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


def _test(cfg: DictConfig, run_dir: pathlib.Path) -> int:
    from .evolution import summary, tables
    from .rerun import neuron_clamp, select_and_post_evaluate, write_test_log
    from .runread import RunRecord

    if not cfg.test.run:
        raise FarsaError("action=test needs test.run=<run dir of an earlier run>")
    record = RunRecord(cfg.test.run)
    clamp = neuron_clamp(cfg.test.lesion, cfg.test.clamp)
    report, picked, experiment = select_and_post_evaluate(cfg, record, engine=cfg.test.engine, clamp=clamp,
                                                          threads=int(cfg.engine.threads), genome=cfg.test.genome)
    changes = [f"test.run={cfg.test.run}"] + [f"{k}={v}" for k, v in (("test.engine", cfg.test.engine), ("clamp", clamp),
                                                                      ("test.genome", cfg.test.genome)) if v]
    if cfg.test.genome is not None:
        print(f"testing {picked['winner_source']} (test.genome={cfg.test.genome}: no selection)")
    else:
        print(f"selected {picked['winner_source']} of {len(picked['candidates'])} candidates on {picked['trials']} fixed trials")
    print(f"post-evaluation of {record.path}{' with ' + ', '.join(changes[1:]) if changes[1:] else ''}: {summary(report)}")
    if tables(report):
        print(tables(report))
    write_test_log(run_dir, experiment, changes, record, report, picked, clamp)
    return 0


def format_graph(graph: dict) -> str:
    lines = [f"robot     {graph['robot']['name']}  ({graph['robot']['model']})",
             f"          driven joints: {', '.join(graph['robot']['driven_joints'])}",
             f"          welded joints: {len(graph['robot']['welded_joints'])}",
             f"engine    {json.dumps(graph['engine'])}",
             f"task      {json.dumps(graph['task'])}",
             "sensors"]
    lines += [f"  {s['name']:<20} size {s['size']:<3} {', '.join(s['labels'])}" for s in graph["sensors"]]
    lines.append("actuators")
    lines += [f"  {a['name']:<20} size {a['size']:<3} {', '.join(a['labels'])}" for a in graph["actuators"]]
    lines.append("network   " + graph["network"]["name"])
    lines += [f"  {layer['layer']:<8} {layer['size']:>3} x {layer['neuron']}" for layer in graph["network"]["layers"]]
    lines += [f"  circuit  {c['circuit']}: {c['inputs']} -> {c['outputs']}, hand-set, never evolved "
              f"({c['frozen_weights']} weights, {c['frozen_biases']} biases)" for c in graph["network"].get("circuits", [])]
    lines.append("  parameters: " + ", ".join(f"{k} {v}" for k, v in graph["network"]["parameters"].items()))
    lines.append(f"free parameters: {graph['num_parameters']}")
    lines.append(f"algorithm {json.dumps(graph['algorithm'])}")
    lines.append(f"evaluator {json.dumps(graph['evaluator'])}")
    lines.append(f"model     {json.dumps(graph['model'])}")
    return "\n".join(lines)


def _discard_half_made(run_dir: pathlib.Path) -> None:
    """Remove a run dir this job made and wrote no results into (only Hydra's files)."""
    if run_dir.is_dir() and {p.name for p in run_dir.iterdir()} <= {".hydra", "farsa.log"}:
        shutil.rmtree(run_dir, ignore_errors=True)


@hydra.main(version_base="1.3", config_path="pkg://farsa.conf", config_name="config")
def app(cfg: DictConfig) -> int:
    hydra_cfg = HydraConfig.get()
    run_dir = pathlib.Path(hydra_cfg.runtime.output_dir)
    if hydra_cfg.mode == RunMode.MULTIRUN:
        try:  # one failing job must not stop the sweep: record it, go on, report at the end
            return run(cfg)
        except (Exception, SystemExit) as err:
            log.exception("job failed: %s", err)
            (run_dir / MARKER).write_text(f"{type(err).__name__}: {err}\n")
            return 1
    try:
        return run(cfg)
    except FarsaError as err:
        if not cfg.resume:
            _discard_half_made(run_dir)
        print(f"farsa: error: {err}", file=sys.stderr)
        sys.exit(2)


def _check_resume_target(overrides: list[str]) -> None:
    """Before Hydra makes any dir: resume=true needs hydra.run.dir naming a run with a checkpoint."""
    from .checkpoint import NAME

    given = [o.split("=", 1)[1] for o in overrides if o.startswith("hydra.run.dir=")]
    if not given:
        raise FarsaError("resume=true needs hydra.run.dir=<the run dir to continue>")
    if not (pathlib.Path(given[0]) / NAME).is_file():
        raise FarsaError(f"nothing to resume at {given[0]}: no {NAME} there")


MIN_FREE_BYTES = 64 * 2**20  # a run's log, checkpoint and replays need room: refuse to start with less


def _check_output_dir(overrides: list[str], multirun: bool) -> None:
    """Before Hydra makes any dir: the disk that will hold the run dir must take a file and have room."""
    import errno
    import tempfile

    key = "hydra.sweep.dir=" if multirun else "hydra.run.dir="
    given = [o.split("=", 1)[1] for o in overrides if o.startswith(key)]
    target = pathlib.Path(given[0] if given else "outputs").absolute()
    existing = next(p for p in (target, *target.parents) if p.exists())
    option = key.rstrip("=")
    if not existing.is_dir():
        raise FarsaError(f"{option}={target}: {existing} is a file, not a directory")
    try:
        with tempfile.TemporaryFile(dir=existing) as probe:
            probe.write(b"farsa" * 1024)
            probe.flush()
            os.fsync(probe.fileno())
        free = shutil.disk_usage(existing).free
    except OSError as err:
        reason = {errno.EROFS: "the disk is read-only", errno.ENOSPC: "the disk is full",
                  errno.EACCES: "no permission to write there"}.get(err.errno, err.strerror)
        raise FarsaError(f"cannot write the run dir {target}: {reason} ({existing}); give {option}=<a writable dir>") from None
    if free < MIN_FREE_BYTES:
        raise FarsaError(f"cannot write the run dir {target}: {free // 2**20} MiB free on its disk ({existing}), farsa wants "
                         f"{MIN_FREE_BYTES // 2**20} MiB; free some, or give {option}=<a dir on another disk>")


def main() -> None:
    argv = sys.argv[1:]
    overrides = _user_overrides(argv)
    try:
        registry.load_builtins()
        schema.store_schemas()
        if overrides is not None:
            cfg = compose(first_of_sweeps(overrides))  # fail fast, with one clear line
            if cfg.resume:
                _check_resume_target(overrides)
            if cfg.action != "compile":
                _check_output_dir(overrides, multirun=bool({"-m", "--multirun"} & set(argv)))
            sys.argv = sys.argv[:1] + _argv_with_preset(argv)
    except FarsaError as err:
        print(f"farsa: error: {err}", file=sys.stderr)
        sys.exit(2)
    app()
    if FAILED_JOBS:
        sys.exit(1)


if __name__ == "__main__":
    main()
