"""`python -m farsa +robot=icub +task=reach [key=value ...]`: the Hydra app.

action=evolve (default) evolves and post-evaluates; action=compile prints the compiled
experiment graph; action=test post-evaluates the best individual of test.run.
"""

from __future__ import annotations

import json
import logging
import os
import pathlib
import sys

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from . import registry, schema
from .config import compose, first_of_sweeps
from .errors import FarsaError

log = logging.getLogger("farsa")

# options of Hydra's own that take a value, so the value is not read as an override
_FLAGS_WITH_VALUE = {"--cfg", "-c", "--package", "-p", "--config-path", "-cp", "--config-name", "-cn",
                     "--config-dir", "-cd", "--info", "-i", "--experimental-rerun"}


def _user_overrides(argv: list[str]) -> list[str] | None:
    """The overrides in argv, or None when Hydra is asked for help or info only."""
    overrides, skip = [], False
    for arg in argv:
        if skip:
            skip = False
            continue
        if arg in ("--help", "-h", "--hydra-help", "--version", "--shell-completion", "-sc"):
            return None
        if arg in _FLAGS_WITH_VALUE:
            skip = True
        elif not arg.startswith("-"):
            overrides.append(arg)
    return overrides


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
    if (run_dir / "run.mcap").exists():
        raise FarsaError(f"{run_dir} already holds a run; choose another hydra.run.dir")
    result = experiment.evolve(run_dir, overrides=overrides)
    log.info("run log: %s", run_dir / "run.mcap")
    return 0 if result else 1


def _test(cfg: DictConfig, run_dir: pathlib.Path) -> int:
    from .config import resolved_yaml
    from .evolution import summary
    from .experiment import Experiment
    from .runlog import RunLog
    from .runread import RunRecord

    if not cfg.test.run:
        raise FarsaError("action=test needs test.run=<run dir of an earlier run>")
    record = RunRecord(cfg.test.run)
    run_cfg = record.config
    if cfg.test.engine:
        run_cfg.engine = engine_config(cfg.test.engine)
    experiment = Experiment(run_cfg)
    report = experiment.post_evaluate(record.best_genome())
    print(f"post-evaluation of {record.path}: {summary(report)}")
    runlog = RunLog(run_dir / "run.mcap", resolved_yaml(record.config), [f"test.run={cfg.test.run}"])
    try:
        runlog.write("/farsa/post_evaluation", report | {"source": str(record.path)})
    finally:
        runlog.finish()
    return 0


def engine_config(name: str) -> DictConfig:
    """The shipped YAML option of the engine group called name."""
    import importlib.resources

    from .config import CONFIG_MODULE, groups
    from .errors import closest

    options = groups()["engine"]
    if name not in options:
        raise FarsaError(f"unknown engine '{name}'{closest(name, options)}; available: {', '.join(options)}")
    cfg = OmegaConf.create((importlib.resources.files(CONFIG_MODULE) / "engine" / f"{name}.yaml").read_text())
    cfg.pop("defaults", None)
    return cfg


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
    lines.append(f"model     {json.dumps(graph['model'])}")
    return "\n".join(lines)


@hydra.main(version_base="1.3", config_path="pkg://farsa.conf", config_name="config")
def app(cfg: DictConfig) -> int:
    try:
        return run(cfg)
    except FarsaError as err:
        print(f"farsa: error: {err}", file=sys.stderr)
        sys.exit(2)


def main() -> None:
    argv = sys.argv[1:]
    overrides = _user_overrides(argv)
    try:
        registry.load_builtins()
        schema.store_schemas()
        if overrides is not None:
            compose(first_of_sweeps(overrides))  # fail fast, with one clear line
    except FarsaError as err:
        print(f"farsa: error: {err}", file=sys.stderr)
        sys.exit(2)
    app()


if __name__ == "__main__":
    main()
