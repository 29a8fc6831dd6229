"""Which genome is a run's result: its candidates re-tested on one fixed set of trials.

A generation's best is the top of one draw of trials, a lucky draw as often as a good
genome. So at the end of a run, and in action=test, the final population's candidates
(`Algorithm.candidates`: a GA's parents) and the distinct per-generation champions logged
in /farsa/best (those with the best logged fitness per trial, up to `selection.champions`)
are all evaluated on the same trials (`Task.selection_trials`, drawn from the run's seed),
and the best there is post-evaluated: the best headline (the task's reported figure:
the grasp's success rate, reaching's % within 5 cm; the lowest where lower is better, as
aggregation's final spread), then the highest fitness. Fitness
alone is not enough: a grasp genome that touches and squeezes every ball outscores one
that lifts a fifth of them. `selection.rank_by` ranks by another figure the task offers
instead (the grasp: held_long_rate, the ball still held 5 s, on trials with that hold).
/farsa/selection logs them all.
"""

from __future__ import annotations

import numpy as np

SELECTION_STREAM = 2


def champions(best_records: list[dict], limit: int) -> list[tuple[str, np.ndarray]]:
    """The distinct genomes of /farsa/best records with the best fitness per trial, at most limit."""
    distinct: dict[bytes, tuple[float, int, np.ndarray]] = {}
    for record in best_records:
        genome = np.asarray(record["genome"], dtype=float)
        per_trial = record["fitness"] / max(len(record["trials"]["fitness"]), 1)
        key = genome.tobytes()
        if key not in distinct or per_trial > distinct[key][0]:
            distinct[key] = (per_trial, int(record["generation"]), genome)
    ranked = sorted(distinct.values(), key=lambda entry: (-entry[0], -entry[1]))[:max(limit, 0)]
    return [(f"champion of generation {generation}", genome) for _, generation, genome in ranked]


def candidates(cfg, algorithm, state: dict, best_records: list[dict]) -> list[tuple[str, np.ndarray]]:
    """(source, genome) pairs to re-test: the final parents (if asked) and the champions."""
    found = []
    if cfg.selection.parents and state.get("best_params") is not None:
        found = [(f"final parent {i}", genome) for i, genome in enumerate(algorithm.candidates(state))]
    found += champions(best_records, cfg.selection.champions)
    if not found and best_records:
        found = [("last best", np.asarray(best_records[-1]["genome"], dtype=float))]
    return found


def select(experiment, found: list[tuple[str, np.ndarray]], curriculum: dict, chunk: int = 40) -> tuple[np.ndarray, dict]:
    """(the winning genome, the /farsa/selection record): every candidate on the same trials."""
    rng = np.random.default_rng(np.random.SeedSequence(int(experiment.cfg.seed), spawn_key=(SELECTION_STREAM,)))
    task, rank_by = experiment.task, experiment.cfg.selection.get("rank_by")
    trials = task.selection_trials(rng, curriculum, rank_by)
    genomes = np.stack([genome for _, genome in found])
    scores, headlines = [], []
    headline = rank_by or task.headline
    for start in range(0, len(genomes), chunk):  # the population's batch size: memory stays as in evolution
        fitness, _, details = experiment.evaluate(genomes[start:start + chunk], trials, curriculum=curriculum)
        scores += fitness.tolist()
        headlines += [experiment.task.report({k: v[i] for k, v in details.items()})[headline] for i in range(len(fitness))]
    sign = 1.0 if rank_by or task.headline_higher_is_better else -1.0  # ranking figures: higher is better
    winner = max(range(len(found)), key=lambda i: (sign * headlines[i], scores[i], -i))  # the first of equals
    record = {"trials": len(next(iter(trials.values()))), "rank_by": headline, "winner": winner, "winner_source": found[winner][0],
              "candidates": [{"source": source, "fitness": round(score, 6), headline: round(float(h), 6)}
                             for (source, _), score, h in zip(found, scores, headlines)]}
    return genomes[winner], record
