"""One run, as `python -m farsa` makes it: evolve (and post-evaluate), compile, or test; the run dir's checks."""

from __future__ import annotations

import json
import logging
import os
import pathlib
import shutil
import sys

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from ..errors import FarsaError
from ..evolution import Interrupted
from .post_evaluate import post_evaluate_run
from .resume import check_resumable

log = logging.getLogger("farsa")


def run(cfg: DictConfig) -> int:
    from ..experiment import Experiment

    overrides = list(HydraConfig.get().overrides.task) if HydraConfig.initialized() else []
    run_dir = pathlib.Path(HydraConfig.get().runtime.output_dir) if HydraConfig.initialized() else pathlib.Path.cwd()
    if cfg.action == "test":
        return post_evaluate_run(cfg, run_dir)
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


def discard_half_made(run_dir: pathlib.Path) -> None:
    """Remove a run dir this job made and wrote no results into (only Hydra's files)."""
    if run_dir.is_dir() and {p.name for p in run_dir.iterdir()} <= {".hydra", "farsa.log"}:
        shutil.rmtree(run_dir, ignore_errors=True)


MIN_FREE_BYTES = 64 * 2**20  # a run's log, checkpoint and replays need room: refuse to start with less


def check_output_dir(overrides: list[str], multirun: bool) -> None:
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
