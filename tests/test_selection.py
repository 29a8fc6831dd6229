"""The end-of-run candidate selection: the genome post-evaluated is the best of the final
parents and the logged champions on one fixed set of trials, whatever the last draw was."""

import numpy as np
import pytest

import farsa
from farsa.runs import checkpoint
from farsa.errors import FarsaError
from farsa.runread import RunRecord
from farsa.runs.selection import SELECTION_STREAM

REACH = ["+robot=icub", "+task=reach", "task.trials=8", "task.duration_s=3", "algorithm.generations=4", "engine.threads=1"]
GRASP = ["+robot=icub", "+task=reach_grasp", "task.trial_steps=100", "algorithm.generations=3", "selection.champions=3"]


def _check_selection(overrides, run_dir):
    experiment = farsa.compile(farsa.compose(overrides))
    run_dir.mkdir()
    result = experiment.evolve(run_dir=run_dir)
    record = RunRecord(run_dir)
    picked = record.messages["/farsa/selection"][-1]
    state = checkpoint.load(run_dir)["algorithm"]
    parents = experiment.make_algorithm().candidates(state)
    assert [c["source"] for c in picked["candidates"][:len(parents)]] == [f"final parent {i}" for i in range(len(parents))]
    champions = picked["candidates"][len(parents):]
    assert 1 <= len(champions) <= experiment.cfg.selection.champions
    # every candidate again, on the same fixed trials, by hand
    genomes = {f"final parent {i}": g for i, g in enumerate(parents)}
    genomes |= {f"champion of generation {b['generation']}": np.array(b["genome"]) for b in record.best}
    rng = np.random.default_rng(np.random.SeedSequence(experiment.cfg.seed, spawn_key=(SELECTION_STREAM,)))
    trials = experiment.task.selection_trials(rng, result["curriculum"], experiment.cfg.selection.rank_by)
    assert picked["rank_by"] == (experiment.cfg.selection.rank_by or experiment.task.headline)
    headline, scores, headlines = experiment.cfg.selection.rank_by or experiment.task.headline, [], []
    for c in picked["candidates"]:
        fitness, _, details = experiment.evaluate(genomes[c["source"]][None], trials, curriculum=result["curriculum"])
        scores.append(fitness[0])
        headlines.append(experiment.task.report({k: v[0] for k, v in details.items()})[headline])
    np.testing.assert_allclose(scores, [c["fitness"] for c in picked["candidates"]], atol=1e-5)
    np.testing.assert_allclose(headlines, [c[headline] for c in picked["candidates"]], atol=1e-5)
    # the best headline (success rate, % reached), then the best fitness
    higher = experiment.cfg.selection.rank_by is not None or experiment.task.headline_higher_is_better
    best = max(headlines) if higher else min(headlines)
    assert headlines[picked["winner"]] == best
    assert scores[picked["winner"]] == max(s for s, h in zip(scores, headlines) if h == best)
    post = record.post_evaluation
    assert post["selected"] == picked["winner_source"]
    np.testing.assert_array_equal(post["genome"], genomes[picked["winner_source"]])
    return experiment, picked, trials


def test_the_best_candidate_on_fixed_trials_is_post_evaluated(tmp_path):
    _, picked, trials = _check_selection(REACH, tmp_path / "run")
    assert picked["trials"] == len(trials["targets"]) == 8


@pytest.mark.slow
def test_grasp_selection_picks_the_best_fixed_set_score(tmp_path):
    experiment, picked, trials = _check_selection(GRASP, tmp_path / "run")
    assert picked["trials"] == len(trials["ball"]) == 28  # the curriculum's last level, from the first generation
    assert {"success_rate"} <= set(picked["candidates"][0])


def test_a_run_continued_in_chunks_post_evaluates_each_chunk(tmp_path):
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    farsa.compile(farsa.compose(REACH)).evolve(run_dir=run_dir)
    farsa.compile(farsa.compose(REACH[:-2] + ["algorithm.generations=6", "engine.threads=1"])).evolve(run_dir=run_dir, resume=True)
    record = RunRecord(run_dir)
    assert [p["generation"] for p in record.post_evaluations] == [3, 5]
    assert [s["generation"] for s in record.messages["/farsa/selection"]] == [3, 5]
    # the second selection saw the first chunk's champions too, read back from the first log part
    generations = {int(c["source"].rsplit(" ", 1)[1]) for c in record.messages["/farsa/selection"][1]["candidates"]
                   if c["source"].startswith("champion")}
    assert generations and min(generations) < 4


@pytest.mark.slow
def test_grasp_selection_can_rank_by_the_long_hold(tmp_path):
    """selection.rank_by=held_long_rate: the candidates hold each ball 5 s, and the best holder wins."""
    experiment, picked, trials = _check_selection(GRASP + ["selection.rank_by=held_long_rate"], tmp_path / "run")
    assert (trials["hold_steps"] == experiment.cfg.task.long_hold_steps).all()
    assert {"held_long_rate"} <= set(picked["candidates"][0])


def test_an_unknown_ranking_figure_is_refused_naming_the_offered_ones():
    with pytest.raises(FarsaError, match=r"selection.rank_by=held_long_rate: task=reach ranks candidates by null \(null: its"):
        farsa.compile(farsa.compose(REACH + ["selection.rank_by=held_long_rate"]))
    with pytest.raises(FarsaError, match=r"selection.rank_by=held: task=reach_grasp ranks candidates by null \| held_long_rate \| lifted_rate"):
        farsa.compile(farsa.compose(GRASP + ["selection.rank_by=held"]))
