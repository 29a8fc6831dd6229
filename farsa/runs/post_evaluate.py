"""action=test: a finished run's result re-selected and post-evaluated, and logged as a run."""

from __future__ import annotations

import pathlib

from omegaconf import DictConfig, OmegaConf

from ..errors import FarsaError
from ..runread import RunRecord
from .rerun import cell_genome, fixed_genome, neuron_clamp, rebuild


def post_evaluate_run(cfg: DictConfig, run_dir: pathlib.Path) -> int:
    from ..evolution import summary, tables

    if not cfg.test.run:
        raise FarsaError("action=test needs test.run=<run dir of an earlier run>")
    record = RunRecord(cfg.test.run)
    clamp = neuron_clamp(cfg.test.lesion, cfg.test.clamp)
    report, picked, experiment = select_and_post_evaluate(cfg, record, engine=cfg.test.engine, clamp=clamp,
                                                          threads=int(cfg.engine.threads), genome=cfg.test.genome,
                                                          cell=cfg.test.cell, task=cfg.test.task)
    changes = [f"test.run={cfg.test.run}"] + [f"{k}={v}" for k, v in (("test.engine", cfg.test.engine), ("clamp", clamp),
                                                                      ("test.genome", cfg.test.genome),
                                                                      ("test.cell", cfg.test.cell),
                                                                      ("test.task", cfg.test.task)) if v]
    fixed = next((f"{k}={v}" for k, v in (("test.genome", cfg.test.genome), ("test.cell", cfg.test.cell)) if v is not None), None)
    if fixed:
        print(f"testing {picked['winner_source']} ({fixed}: no selection)")
    else:
        print(f"selected {picked['winner_source']} of {len(picked['candidates'])} candidates on {picked['trials']} fixed trials")
    print(f"post-evaluation of {record.path}{' with ' + ', '.join(changes[1:]) if changes[1:] else ''}: {summary(report)}")
    if tables(report):
        print(tables(report))
    write_test_log(run_dir, experiment, changes, record, report, picked, clamp)
    return 0


def select_and_post_evaluate(cfg, record: RunRecord, engine: str | None = None, clamp: dict | None = None,
                             threads: int = 0, genome: str | None = None, cell=None, task=None):
    """action=test's figures: the run's candidates (its checkpoint's population and its champions,
    as cfg.selection says) re-tested with `clamp` on the network, the best post-evaluated, on
    `threads` (0: every core); with `genome` (test.genome) or `cell` (test.cell: a quality-diversity
    run's elite of that cell, or the best), that one individual, not selected; `task` (test.task):
    settings of the run's task changed for the test.
    Returns (the post-evaluation report, the /farsa/selection record, the experiment)."""
    from . import checkpoint, selection

    experiment = rebuild(record, engine=engine, clamp=clamp, threads=threads,
                         task=OmegaConf.to_container(task) if isinstance(task, DictConfig) else task)
    stored = checkpoint.load(record.dir) if (record.dir / checkpoint.NAME).exists() else None
    state = stored["algorithm"] if stored else {}
    curriculum = stored["curriculum"] if stored else experiment.task.initial_curriculum()
    if genome is not None and cell is not None:
        raise FarsaError(f"test.genome={genome} and test.cell={cell} each name the individual to test: give one")
    if genome is not None or cell is not None:
        source, chosen = fixed_genome(genome, record, experiment, state) if genome is not None else \
            cell_genome(cell, record, experiment, state)
        picked = {"trials": 0, "winner": 0, "winner_source": source, "candidates": [{"source": source}]}
    else:
        found = selection.candidates(cfg, experiment.make_algorithm(), state, record.best)
        chosen, picked = selection.select(experiment, found, curriculum)
    return experiment.post_evaluate(chosen, curriculum=curriculum) | {"genome": [float(x) for x in chosen]}, picked, experiment


def write_test_log(run_dir, experiment, changes: list[str], record: RunRecord, report: dict, picked: dict | None,
                   clamp: dict) -> None:
    """A test's run log, as action=test writes it: <run_dir>/run.mcap with its selection and post-evaluation."""
    import pathlib

    from ..config import resolved_yaml
    from ..runlog import RunLog

    runlog = RunLog(pathlib.Path(run_dir) / "run.mcap", resolved_yaml(experiment.cfg), changes)
    try:
        if picked is not None:
            runlog.write("/farsa/selection", picked)
        runlog.write("/farsa/post_evaluation", report | {"source": str(record.path), "clamp": clamp,
                                                         "selected": picked["winner_source"] if picked else "workbench"})
    finally:
        runlog.finish()
