"""`python -m farsa +robot=icub +task=reach [key=value ...]`: the Hydra app.

action=evolve (default) evolves and post-evaluates; action=compile prints the compiled
experiment graph; action=test post-evaluates the best individual of test.run.
"""

from __future__ import annotations

import logging
import pathlib
import sys

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

from . import registry, schema
from .config import compose, first_of_sweeps, typed_overrides, with_preset
from .errors import FarsaError
from .runs.resume import check_resume_target
from .runs.run import check_output_dir, discard_half_made, run
from .runs.sweep_report import FAILED_JOBS, MARKER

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
            discard_half_made(run_dir)
        print(f"farsa: error: {err}", file=sys.stderr)
        sys.exit(2)


def main() -> None:
    argv = sys.argv[1:]
    overrides = _user_overrides(argv)
    try:
        registry.load_builtins()
        schema.store_schemas()
        if overrides is not None:
            cfg = compose(first_of_sweeps(overrides))  # fail fast, with one clear line
            if cfg.resume:
                check_resume_target(overrides)
            if cfg.action != "compile":
                check_output_dir(overrides, multirun=bool({"-m", "--multirun"} & set(argv)))
            sys.argv = sys.argv[:1] + _argv_with_preset(argv)
    except FarsaError as err:
        print(f"farsa: error: {err}", file=sys.stderr)
        sys.exit(2)
    app()
    if FAILED_JOBS:
        sys.exit(1)


if __name__ == "__main__":
    main()
