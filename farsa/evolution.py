"""The evolution loop: ask -> evaluate -> tell -> curriculum -> log, then post-evaluate.

All randomness flows from `seed`: the algorithm draws from SeedSequence(seed,
spawn_key=(0,)) and generation g's trials from SeedSequence(seed, spawn_key=(1, g)), so
a run is reproducible whatever the batch size or thread count.
"""

from __future__ import annotations

import logging
import pathlib
import time

import numpy as np

from .config import resolved_yaml
from .progress import Progress
from .runlog import RunLog

log = logging.getLogger("farsa")

ALGORITHM_STREAM, TRIAL_STREAM = 0, 1


def trial_rng(seed: int, generation: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(TRIAL_STREAM, generation)))


def evolve(experiment, run_dir=None, overrides=(), post_evaluate: bool = True) -> dict:
    """Evolve for algorithm.generations; log to run_dir/run.mcap if run_dir is given."""
    cfg = experiment.cfg
    seed = int(cfg.seed)
    algorithm = experiment.make_algorithm(np.random.SeedSequence(seed, spawn_key=(ALGORITHM_STREAM,)))
    generations = int(experiment.algorithm_cfg.generations)
    runlog = None
    if run_dir is not None:
        runlog = RunLog(pathlib.Path(run_dir) / "run.mcap", resolved_yaml(cfg), list(overrides), experiment.xml)
    history, result = [], {}
    try:
        progress = Progress(generations)
        log.info("evolving %d parameters for %d generations (%s, %s)", experiment.num_parameters, generations,
                 experiment.algorithm_cfg.name, experiment.task.name)
        for generation in range(generations):
            started = time.perf_counter()
            params = algorithm.ask()
            trials = experiment.task.training_trials(trial_rng(seed, generation))
            fitness, per_trial, details = experiment.evaluate(params, trials)
            algorithm.tell(fitness)
            experiment.task.end_generation(fitness, per_trial, details)
            stats = {
                "generation": generation,
                "best": float(fitness.max()),
                "mean": float(fitness.mean()),
                "min": float(fitness.min()),
                "std": float(fitness.std()),
                "evaluations": int(fitness.size),
                "trials_per_individual": int(per_trial.shape[1]),
                "unstable_trials": int(details["unstable"].sum()),
                "wall_s": round(time.perf_counter() - started, 4),
            } | experiment.task.curriculum_state()
            history.append(stats)
            if runlog:
                champion = int(np.argmax(fitness))  # this generation's best evaluation, trial by trial
                runlog.write("/farsa/generation", stats)
                runlog.write("/farsa/best", {
                    "generation": generation, "fitness": algorithm.best_fitness, "genome": algorithm.best_params.tolist(),
                    "trials": {"fitness": per_trial[champion].round(6).tolist()}
                    | {k: np.round(v[champion].astype(float), 6).tolist() for k, v in details.items()},
                })
                runlog.flush()
            curriculum = " ".join(f"{k} {v:.4g}" for k, v in experiment.task.curriculum_state().items())
            progress.update(generation, stats["best"], stats["mean"], stats["evaluations"], curriculum)
        result = {"history": history, "best_params": algorithm.best_params, "best_fitness": algorithm.best_fitness}
        if post_evaluate:
            report = experiment.post_evaluate(algorithm.best_params)
            result["post_evaluation"] = report
            log.info("post-evaluation: %s", summary(report))
            if runlog:
                runlog.write("/farsa/post_evaluation", report | {"generation": generations - 1})
    finally:
        if runlog:
            runlog.finish()
    return result


def summary(report: dict) -> str:
    return ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                     for k, v in report.items() if not isinstance(v, (list, dict)))
