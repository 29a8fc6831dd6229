"""Running a logged run's individuals again: for action=test, replays and analysis.

The experiment is rebuilt from the run's own resolved config, optionally on another
engine or with neurons lesioned (output 0) or clamped (output fixed), FARSA's lesion
and mixer tools. A generation's training trials are drawn again from the run's seed,
with the curriculum as it stood when that generation was evaluated.
"""

from __future__ import annotations

import numpy as np
from omegaconf import OmegaConf

from ..config import engine_config
from ..errors import FarsaError
from ..runread import RunRecord


def neuron_clamp(lesion=(), clamp=None) -> dict[str, float]:
    """Lesions (neurons silenced: output 0) and clamps (output fixed) as one label -> value map."""
    merged = {str(label): 0.0 for label in lesion or ()}
    for label, value in dict(clamp or {}).items():
        if str(label) in merged:
            raise FarsaError(f"neuron '{label}' is both lesioned and clamped; give it in one of test.lesion, test.clamp")
        merged[str(label)] = float(value)
    return merged


def rebuild(run: RunRecord, engine: str | None = None, clamp: dict | None = None, threads: int = 0,
            task: dict | None = None):
    """The run's experiment, as compiled for it, on `engine` if given, with `clamp` on the network,
    `task`'s settings changed on its task, on `threads` of this machine (0: every core) whatever
    the run used: results do not depend on it."""
    from ..experiment import Experiment

    cfg = run.config
    if task:
        import dataclasses

        from ..registry import lookup

        settings = {f.name for f in dataclasses.fields(lookup("task", cfg.task.name).Config)}  # today's, for an older run too
        unknown = sorted(set(task) - settings)
        if unknown:
            raise FarsaError(f"test.task: the task {cfg.task.name} has no setting {', '.join(unknown)} "
                             f"(its settings: {', '.join(sorted(settings))})")
        cfg.task = OmegaConf.merge(cfg.task, task)
    cfg.evaluator = {"name": "local"}  # a test or replay runs here, wherever the run evolved
    if engine:
        cfg.engine = engine_config(engine)
    cfg.engine.threads = threads
    if clamp:
        cfg.network.clamp = {**(cfg.network.get("clamp") or {}), **clamp}
    return Experiment(cfg)


def generation_trials(run: RunRecord, experiment, generation: int) -> tuple[dict, dict]:
    """Generation `generation`'s training trials, drawn as the run drew them, and the curriculum they were drawn at."""
    from ..evolution import trial_rng

    done = run.generations
    if not len(done) or generation not in set(done["generation"]):
        last = int(done["generation"].iloc[-1]) if len(done) else -1
        raise FarsaError(f"{run.dir} has no generation {generation}; it has 0..{last}")
    curriculum = experiment.task.initial_curriculum()
    before = done[done["generation"] == generation - 1]
    if curriculum and len(before):  # the curriculum the previous generation left (its record is logged after it)
        curriculum = {k: before[k].iloc[0].item() for k in curriculum}
    return experiment.training_trials(trial_rng(int(run.config.seed), generation), curriculum), curriculum


def trajectory(run: RunRecord, generation: int | None = None, trial: int = 0, experiment=None):
    """The best individual's trial at `generation` (default: the last): its replay log if the run
    recorded one, else simulated again now (and the same, as the run is deterministic)."""
    from ..replay import read_replay, record_trial, replay_path

    best = run.best
    if not best:
        raise FarsaError(f"{run.path} has no best individual yet (no generation finished)")
    generation = best[-1]["generation"] if generation is None else generation
    logged = replay_path(run.dir, generation, trial)
    if logged.is_file() and experiment is None:
        return read_replay(logged)
    experiment = experiment or rebuild(run)
    trials, curriculum = generation_trials(run, experiment, generation)
    return record_trial(experiment, run.best_genome(generation), trials, trial, curriculum=curriculum,
                        info={"generation": generation, "source": str(run.dir)})


def fixed_genome(spec: str, record: RunRecord, experiment, state: dict) -> tuple[str, np.ndarray]:
    """test.genome: (its source, the genome) for generation:K, candidate:K or result."""
    if str(spec) == "result":
        logged = record.post_evaluation
        if not logged or "genome" not in logged:
            raise FarsaError(f"test.genome=result: {record.path} has no post-evaluated genome yet; use generation:K")
        return "the run's post-evaluated result", np.asarray(logged["genome"], dtype=float)
    kind, _, index = str(spec).partition(":")
    if kind not in ("generation", "candidate") or not index.strip().isdigit():
        raise FarsaError(f"test.genome={spec}: give generation:K (that generation's champion), candidate:K "
                         f"(the final population's K-th candidate, K a whole number) or result (the genome the run's "
                         f"post-evaluation logged); or null to select as the run did")
    k = int(index)
    if kind == "generation":
        return f"generation {k} champion", record.best_genome(k)
    found = experiment.make_algorithm().candidates(state) if state.get("best_params") is not None else []
    if not 0 <= k < len(found):
        have = f"candidates 0..{len(found) - 1}" if len(found) else "no checkpoint with a final population"
        raise FarsaError(f"test.genome={spec}: {record.dir} has {have}; or use generation:K")
    return f"final candidate {k}", np.asarray(found[k], dtype=float)


def cell_elites(algorithm, state: dict) -> list[tuple[tuple[int, ...], float, np.ndarray]]:
    """A quality-diversity run's elites by cell, fittest first: (grid cell, fitness, genome)."""
    from ..grid import cell_of
    from ..interfaces import QualityDiversity

    if not isinstance(algorithm, QualityDiversity) or not state.get("space"):
        return []
    archive = algorithm.archive(state)
    cells = cell_of(archive["descriptors"], archive["bounds"], archive["cells"])
    found = [(tuple(int(i) for i in cell), float(f), g) for cell, f, g in zip(cells, archive["fitness"], algorithm.elites(state))]
    return sorted(found, key=lambda e: -e[1])


def cell_genome(spec, record: RunRecord, experiment, state: dict) -> tuple[str, np.ndarray]:
    """test.cell: (its source, the genome) for a cell's elite, [i, j] (grid indices), or best."""
    algorithm = experiment.make_algorithm()
    elites = cell_elites(algorithm, state)
    if not elites:
        why = "has no archive in its checkpoint yet" if state else "has no checkpoint"
        raise FarsaError(f"test.cell={spec}: {record.dir} {why}; test.cell needs a quality-diversity run "
                         f"(algorithm=map_elites, cma_me or novelty; this run's is {algorithm.name})")
    if str(spec) == "best":
        cell, fitness, genome = elites[0]
        return f"the best elite (cell {list(cell)}, fitness {fitness:.4g})", np.asarray(genome, dtype=float)
    dims, cells = len(elites[0][0]), algorithm.archive(state)["cells"]
    try:
        wanted = tuple(int(i) for i in spec)
    except (TypeError, ValueError):
        wanted = ()
    if len(wanted) != dims or not all(0 <= i < cells for i in wanted):
        raise FarsaError(f"test.cell={spec}: give best, or {dims} grid indices in 0..{cells - 1}, e.g. test.cell=[{','.join(['0'] * dims)}]")
    for cell, fitness, genome in elites:
        if cell == wanted:
            return f"the elite of cell {list(cell)} (fitness {fitness:.4g})", np.asarray(genome, dtype=float)
    filled = ", ".join(str(list(cell)) for cell, _, _ in elites[:8])
    raise FarsaError(f"test.cell={spec}: that cell is empty; the fittest filled ones: {filled}"
                     f"{' ...' if len(elites) > 8 else ''} (or test.cell=best)")
