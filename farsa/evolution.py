"""The evolution loop: ask -> evaluate -> tell -> curriculum -> log, then post-evaluate.

All randomness flows from `seed`: the algorithm draws from SeedSequence(seed,
spawn_key=(0,)) and generation g's trials from SeedSequence(seed, spawn_key=(1, g)), so
a run is reproducible whatever the batch size or thread count.
"""

from __future__ import annotations

import contextlib
import logging
import pathlib
import signal
import time

import numpy as np

from .interfaces import Learns, MultiObjective, QualityDiversity, WithObjectives
from .runs import checkpoint, selection
from .errors import FarsaError
from .config import resolved_yaml
from .progress import Progress
from .replay import ReplayPolicy
from .runlog import RunLog
from .runread import RunRecord

log = logging.getLogger("farsa")

ALGORITHM_STREAM, TRIAL_STREAM = 0, 1


def trial_rng(seed: int, generation: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(TRIAL_STREAM, generation)))


class Interrupted(Exception):
    """SIGINT or SIGTERM arrived; the run stopped after a checkpoint."""

    def __init__(self, signum: int):
        super().__init__(f"stopped by {signal.Signals(signum).name}; resume with resume=true")
        self.signum = signum


@contextlib.contextmanager
def _stop_on_signals():
    """Turn SIGINT/SIGTERM into a flag checked between generations (the safe point)."""
    received = []
    handler = lambda signum, frame: received.append(signum)  # noqa: E731
    previous = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield received
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def _log_path(run_dir: pathlib.Path) -> pathlib.Path:
    """run.mcap, or for a resumed run the next run.partNN.mcap: a finished file is never reopened."""
    first = run_dir / "run.mcap"
    if not first.exists():
        return first
    part = 1
    while (run_dir / f"run.part{part:02d}.mcap").exists():
        part += 1
    return run_dir / f"run.part{part:02d}.mcap"


def mirror(cfg, run_dir: pathlib.Path, resumed: bool):
    """The run log's mirror in the tracker cfg.logger names, or None."""
    if not cfg.get("logger"):
        return None
    from omegaconf import OmegaConf

    from .runlog import Mirror
    from .schema import component_config

    cls, logger_cfg = component_config("logger", cfg.logger, "logger")
    name = f"{run_dir.parent.name}/{run_dir.name}" if run_dir.name.isdigit() else run_dir.name  # a sweep's job: sweep/N
    return Mirror(cls(logger_cfg), run_dir, name, OmegaConf.to_container(cfg, resolve=True), resumed)


def evolve(experiment, run_dir=None, overrides=(), post_evaluate: bool = True, resume: bool = False) -> dict:
    """Evolve for algorithm.generations, logging and checkpointing into run_dir if given.

    The loop carries two explicit values: the algorithm's state and the task's curriculum;
    a checkpoint stores both as they are, so a resume continues bit for bit.
    """
    cfg = experiment.cfg
    seed = int(cfg.seed)
    algorithm = experiment.make_algorithm()
    state = algorithm.init(np.random.SeedSequence(seed, spawn_key=(ALGORITHM_STREAM,)))
    curriculum = experiment.task.initial_curriculum()
    generations = int(experiment.algorithm_cfg.generations)
    history, best_records, start = [], [], 0
    run_dir = pathlib.Path(run_dir) if run_dir is not None else None
    if resume:
        stored = checkpoint.load(run_dir)
        state, curriculum = stored["algorithm"], stored["curriculum"]
        start = stored["generation"] + 1
        log.info("resuming %s at generation %d", run_dir, start + 1)
    runlog = replays = None
    if run_dir is not None:
        trials = len(next(iter(experiment.training_trials(trial_rng(seed, start), curriculum).values())))
        if not 0 <= cfg.replay.trial < trials:  # a curriculum only adds trials: the first count is the fewest
            raise FarsaError(f"replay.trial={cfg.replay.trial} is not a trial of this task: it has trials 0..{trials - 1}")
        earlier = RunRecord(run_dir) if resume else None
        first_start = earlier.start_ns if resume else None
        best_records = [b for b in earlier.best if b["generation"] < start] if resume else []
        if resume:  # the generations' records come from the run log, not the checkpoint (which stays small)
            history = [g for g in earlier.generation_stats if g["generation"] < start]
            if len(history) != start:
                log.warning("the run log in %s holds %d of the %d generations before the checkpoint; the rest are not in "
                            "the history", run_dir, len(history), start)
        runlog = RunLog(_log_path(run_dir), resolved_yaml(cfg), list(overrides), experiment.xml, first_start,
                        mirror=mirror(cfg, run_dir, resume))
        replays = ReplayPolicy(cfg.replay, experiment, run_dir, runlog.run_start_ns, generations)
        replays.best = max((h["best"] for h in history), default=-np.inf)  # a resumed run's replays: as if never stopped
    result = {}
    try:
        experiment.start_evaluator()  # before the signal handlers: Ray's start replaces SIGTERM's
        with _stop_on_signals() as received:
            progress = Progress(generations, start)
            log.info("evolving %d parameters for %d generations (%s, %s)", experiment.num_parameters, generations,
                     experiment.algorithm_cfg.name, experiment.task.name)
            for generation in range(start, generations):
                state, curriculum, stats, best = _generation(experiment, algorithm, state, curriculum, seed, generation, runlog,
                                                             replays)
                history.append(stats)
                best_records.append(best)
                if run_dir is not None:
                    checkpoint.save(run_dir, {"generation": generation, "algorithm": state, "curriculum": curriculum,
                                              "config": resolved_yaml(cfg)})
                shown = " ".join(f"{k} {v:.4g}" for k, v in curriculum.items())
                progress.update(generation, stats["best"], stats["mean"], stats["evaluations"], shown)
                if received:
                    log.warning("stopping after generation %d: %s", generation + 1, signal.Signals(received[0]).name)
                    raise Interrupted(received[0])
        result = {"history": history, "best_params": state["best_params"], "best_fitness": state["best_fitness"],
                  "curriculum": curriculum}
        if post_evaluate:
            found = selection.candidates(cfg, algorithm, state, best_records)
            final = experiment.exact()
            log.info("re-testing %d candidates on one fixed set of trials%s", len(found), "" if final is experiment else
                     f" on engine={final.engine.name} (engine={experiment.engine.name} is not bitwise deterministic)")
            chosen, record = selection.select(final, found, curriculum)
            log.info("selected %s (fitness %.4g there)", record["winner_source"], record["candidates"][record["winner"]]["fitness"])
            report = final.post_evaluate(chosen, curriculum=curriculum)
            result |= {"post_evaluation": report, "selection": record, "selected_params": chosen}
            log.info("post-evaluation: %s", summary(report) + ("\n" + tables(report) if tables(report) else ""))
            if runlog:
                runlog.write("/farsa/selection", record | {"generation": generations - 1})
                runlog.write("/farsa/post_evaluation", report | {"generation": generations - 1, "selected": record["winner_source"],
                                                                 "genome": np.asarray(chosen).tolist()})
    finally:
        experiment.evaluator.close()
        if runlog:
            runlog.finish()
    return result


def _generation(experiment, algorithm, state: dict, curriculum: dict, seed: int, generation: int, runlog, replays=None):
    """One generation: (the algorithm's next state, the next curriculum, the generation's record)."""
    started = time.perf_counter()
    trials = experiment.training_trials(trial_rng(seed, generation), curriculum)
    if isinstance(algorithm, Learns):  # it learns from the task's teacher on this generation's trials first
        inputs, targets = experiment.demonstrations(trials, curriculum)
        state = algorithm.learn(state, experiment.network, inputs, targets)
    params, state = algorithm.ask(state)
    fitness, per_trial, details = experiment.evaluate(params, trials, curriculum=curriculum)
    behaviours = experiment.cfg.get("log") and experiment.cfg.log.behaviours
    if isinstance(algorithm, QualityDiversity) or behaviours:  # the task is WithDescriptors: checked at compile time
        task = experiment.task
        space = task.descriptor_space()
        low, high = np.array([s[1] for s in space]), np.array([s[2] for s in space])
        descriptors = np.clip(np.nan_to_num(task.descriptors(per_trial, details), nan=low), low, high)
    if isinstance(algorithm, QualityDiversity):
        state = algorithm.tell_descriptors(state, fitness, descriptors, space)
    elif isinstance(algorithm, MultiObjective):
        task = experiment.task
        objectives = task.objectives(per_trial, details) if isinstance(task, WithObjectives) else {"fitness": fitness}
        state = algorithm.tell_objectives(state, fitness, objectives)
    else:
        state = algorithm.tell(state, fitness)
    wall_s = time.perf_counter() - started
    if replays is not None:  # at the generation's curriculum: the replay scores as the generation did
        replays.after_tell(generation, state["best_params"], state["best_fitness"], trials, curriculum)
    curriculum = experiment.task.next_curriculum(curriculum, fitness, per_trial, details)
    stats = {
        "generation": generation,
        "best": float(fitness.max()),
        "mean": float(fitness.mean()),
        "min": float(fitness.min()),
        "std": float(fitness.std()),
        "evaluations": int(fitness.size),
        "trials_per_individual": int(per_trial.shape[1]),
        "unstable_trials": int(details["unstable"].sum()),
        "wall_s": round(wall_s, 4),
    } | algorithm.logged(state) | curriculum
    champion = int(np.argmax(fitness))  # this generation's best evaluation, trial by trial
    best = {"generation": generation, "fitness": state["best_fitness"], "genome": np.asarray(state["best_params"]).tolist(),
            "trials": {"fitness": per_trial[champion].round(6).tolist()}
            | {k: np.round(v[champion].astype(float), 6).tolist() for k, v in details.items()}}
    front = algorithm.front(state) if isinstance(algorithm, MultiObjective) else None
    if runlog:
        runlog.write("/farsa/generation", stats)
        runlog.write("/farsa/best", best)
        if front is not None:
            runlog.write("/farsa/front", front | {"generation": generation})
        if isinstance(algorithm, QualityDiversity):
            runlog.write("/farsa/archive", algorithm.archive(state) | {"generation": generation})
        if behaviours:
            runlog.write("/farsa/behaviours", {"generation": generation, "names": [n for n, _, _ in space],
                                               "bounds": [[lo, hi] for _, lo, hi in space],
                                               "fitness": np.round(fitness, 6).tolist(), "descriptors": np.round(descriptors, 6).tolist()})
        runlog.flush()
    return state, curriculum, stats, best


def summary(report: dict) -> str:
    return ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                     for k, v in report.items() if not isinstance(v, (list, dict)))


def tables(report: dict, markdown: bool = False) -> str:
    """A report's tables (its values that are lists of rows, e.g. the grasp's by_area), as aligned
    text or as markdown."""
    out = []
    for name, rows in report.items():
        if not (isinstance(rows, list) and rows and all(isinstance(r, dict) for r in rows)):
            continue
        head = list(rows[0])
        cells = [head] + [[str(r.get(k, "")) for k in head] for r in rows]
        if markdown:
            out += [f"**{name}**", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
            out += ["| " + " | ".join(row) + " |" for row in cells[1:]]
            continue
        widths = [max(len(row[i]) for row in cells) for i in range(len(head))]
        out.append(f"{name}:")
        out += ["  " + "  ".join(c.rjust(w) for c, w in zip(row, widths)) for row in cells]
    return "\n".join(out)
