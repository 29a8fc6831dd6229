"""Algorithms and the evolution loop."""

import json
import subprocess
import sys

import numba
import numpy as np
import pytest

import farsa
from farsa.components.algorithms.steady_state import SteadyStateGA, SteadyStateConfig

QUICK = ["+robot=icub", "+task=reach", "task.trials=12", "task.duration_s=3"]


def test_gene_decoding_and_mutation_rate():
    ga = SteadyStateGA(SteadyStateConfig(parents=20, mutation_rate=0.05, initial_mutation_rate=0.05), 1000)
    state = ga.init(np.random.SeedSequence(0))
    np.testing.assert_allclose(ga.decode(np.array([0, 255, 51], dtype=np.uint8)), [5.0, -5.0, 3.0])
    _, asked = ga.ask(state)
    flipped = np.unpackbits(asked["offspring"] ^ state["parents"]).mean()
    assert flipped == pytest.approx(0.05, abs=0.003)


def test_mutation_rate_falls_from_half_to_five_percent_as_in_evoga():
    ga = SteadyStateGA(SteadyStateConfig(parents=20), 1000)  # FARSA's defaults: 0.5, -0.01 per generation, 0.05
    state, flipped, logged = ga.init(np.random.SeedSequence(0)), [], []
    for _ in range(50):
        _, asked = ga.ask(state)
        flipped.append(np.unpackbits(asked["offspring"] ^ asked["parents"]).mean())
        state = ga.tell(asked, np.zeros(40))
        logged.append(ga.logged(state)["mutation_rate"])
    np.testing.assert_allclose(logged, [max(0.05, 0.5 - 0.01 * g) for g in range(50)], atol=1e-9)
    assert flipped[0] == pytest.approx(0.5, abs=0.01) and flipped[20] == pytest.approx(0.3, abs=0.01)
    assert flipped[49] == pytest.approx(0.05, abs=0.004)


def test_a_parent_keeps_the_mean_of_its_lifetime_and_offspring_win_ties():
    ga = SteadyStateGA(SteadyStateConfig(parents=2), 3)
    _, asked = ga.ask(ga.init(np.random.SeedSequence(1)))
    lucky, other = asked["parents"]
    told = ga.tell(asked, np.array([10.0, 1.0, 0.0, 0.0]))  # parents 10 and 1, offspring 0 and 0
    np.testing.assert_array_equal(told["parents"], [lucky, other])
    # one unlucky draw: the lucky parent's mean is (10 + 0) / 2 = 5, still above offspring at 4
    _, asked = ga.ask(told)
    told = ga.tell(asked, np.array([0.0, 1.0, 4.0, 1.0]))
    np.testing.assert_array_equal(told["parents"][0], lucky)
    assert told["best_fitness"] == 5.0 and told["evaluations"].tolist() == [2, 1]
    # the other parent's mean is 1, tied with its offspring's 1: the offspring survives
    np.testing.assert_array_equal(told["parents"][1], asked["offspring"][0])
    # without averaging, the lucky parent's last draw (0) loses to both offspring
    plain = SteadyStateGA(SteadyStateConfig(parents=2, average_parent_fitness=False), 3)
    _, asked = plain.ask(plain.init(np.random.SeedSequence(1)))
    _, asked = plain.ask(plain.tell(asked, np.array([10.0, 1.0, 0.0, 0.0])))
    told = plain.tell(asked, np.array([0.0, 1.0, 4.0, 1.0]))
    assert told["best_fitness"] == 4.0 and not (told["parents"] == lucky).all(axis=1).any()


def test_offspring_that_beat_parents_replace_the_worst_parents():
    ga = SteadyStateGA(SteadyStateConfig(parents=4), 3)
    _, asked = ga.ask(ga.init(np.random.SeedSequence(1)))
    parents, offspring = asked["parents"], asked["offspring"]
    # parent fitness 10, 1, 5, 3; offspring 4, 0, 7, 2: offspring 2 and 0 beat parents 3 and 1
    told = ga.tell(asked, np.array([10, 1, 5, 3, 4, 0, 7, 2], dtype=float))
    np.testing.assert_array_equal(told["parents"], np.stack([parents[0], offspring[2], parents[2], offspring[0]]))
    assert told["best_fitness"] == 10 and "offspring" not in told


@pytest.mark.parametrize("algorithm", ["steady_state", "cmaes", "generational", "xnes", "openai_es", "nsga2"])
def test_same_seed_same_fitness(algorithm):
    overrides = QUICK + [f"algorithm={algorithm}", "algorithm.generations=2", "seed=7"]
    first = farsa.compile(farsa.compose(overrides)).evolve(post_evaluate=False)
    second = farsa.compile(farsa.compose(overrides)).evolve(post_evaluate=False)
    assert [g["best"] for g in first["history"]] == [g["best"] for g in second["history"]]
    np.testing.assert_array_equal(first["best_params"], second["best_params"])
    other = farsa.compile(farsa.compose(overrides[:-1] + ["seed=8"])).evolve(post_evaluate=False)
    assert [g["best"] for g in other["history"]] != [g["best"] for g in first["history"]]


THREADED = {
    "dynamic": QUICK + ["engine=dynamic"],
    "kinematic": QUICK + ["engine=kinematic"],
    "kinematic2d": ["+robot=epuck", "+task=obstacle_avoidance", "task.trials=3", "task.duration_s=4"],
}


def _threads_used(sim) -> int:
    """The threads the batch really stepped on: mujoco.batch's pool, or numba's."""
    return sim.batch.nthread if hasattr(sim, "batch") else numba.get_num_threads()


@pytest.mark.parametrize("engine", THREADED)
def test_thread_count_does_not_change_results(engine):
    if engine != "dynamic" and numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("numba has one thread here: 1 against 2 would compare a run with itself")
    results = []
    for threads in (1, 2):
        experiment = farsa.compile(farsa.compose(THREADED[engine] + [f"engine.threads={threads}"]))
        params = np.random.default_rng(0).uniform(-5, 5, (6, experiment.num_parameters))
        _, per_trial, details = experiment.evaluate(params, experiment.training_trials(np.random.default_rng(1)))
        assert _threads_used(experiment.simulation) == threads
        results.append((per_trial, {k: v.copy() for k, v in details.items()}, experiment.simulation.qpos.copy()))
    (fitness_1, details_1, state_1), (fitness_2, details_2, state_2) = results
    np.testing.assert_array_equal(fitness_1, fitness_2)  # every trial of every individual, bit for bit
    for key in details_1:
        np.testing.assert_array_equal(details_1[key], details_2[key])
    np.testing.assert_array_equal(state_1, state_2)  # and where every simulation ended
    assert np.ptp(state_1, axis=0).max() > 0.05


# post-evaluation gain (on all 2304 targets), and the generation mean's gain on the training targets
@pytest.mark.parametrize("algorithm,generations,gain,mean_gain", [("steady_state", 60, 1.3, 2), ("cmaes", 30, 1.3, 2),
                                                                   ("generational", 20, 1.1, 2)])
def test_short_evolution_raises_best_fitness(algorithm, generations, gain, mean_gain):
    # FARSA's GA flips 50 % of the bits at first, 20 % at generation 30: a random search until then
    overrides = ["+robot=icub", "+task=reach", "task.trials=20", "task.duration_s=5", f"algorithm={algorithm}"]
    first = farsa.compile(farsa.compose(overrides + ["algorithm.generations=1"]))
    start = first.evolve(post_evaluate=False)
    experiment = farsa.compile(farsa.compose(overrides + [f"algorithm.generations={generations}"]))
    result = experiment.evolve(post_evaluate=False)
    assert result["history"][0]["best"] == start["history"][0]["best"]  # the same first generation
    # the best individual after the last generation against the first generation's, on all 2304 targets
    before = experiment.post_evaluate(start["best_params"])["fitness"]
    after = experiment.post_evaluate(result["best_params"])["fitness"]
    assert after > gain * before
    mean = [g["mean"] for g in result["history"]]
    assert np.mean(mean[-3:]) > mean_gain * mean[0]


@pytest.mark.parametrize("algorithm", ["xnes", "openai_es", "nsga2"])
def test_the_evolution_strategies_improve_in_the_issues_budget(algorithm):
    """20 generations on 20 targets: the training fitness rises (xNES evaluates 15 a generation, so
    300 in all; a post-evaluated gain needs more than that)."""
    overrides = ["+robot=icub", "+task=reach", "task.trials=20", "task.duration_s=5", f"algorithm={algorithm}",
                 "algorithm.generations=20"]
    history = farsa.compile(farsa.compose(overrides)).evolve(post_evaluate=False)["history"]
    best, mean = [g["best"] for g in history], [g["mean"] for g in history]
    assert max(best[-3:]) > 1.3 * best[0] and np.mean(mean[-3:]) > 1.3 * mean[0]


# -- the algorithms of FARSA's and evorobotpy2's libraries ------------------------------


def test_generational_ga_truncates_to_the_best_parents_and_elitism_keeps_one_copy_unmutated():
    from farsa.components.algorithms.generational import GenerationalConfig, GenerationalGA

    ga = GenerationalGA(GenerationalConfig(parents=2, offspring=3, mutation_rate=0.05, elitism=True), 400)
    state = ga.init(np.random.SeedSequence(0))
    params, asked = ga.ask(state)
    assert params.shape == (6, 400)
    told = ga.tell(asked, np.array([1.0, 9.0, 3.0, 9.0, 0.0, 2.0]))  # ties: the earlier one ranks first
    population = asked["population"]
    np.testing.assert_array_equal(told["selected"], population[[1, 3]])
    children = told["population"]
    np.testing.assert_array_equal(children[0], population[1])  # the elite, as it was
    for child, parent in zip(children[1:], [1, 1, 3, 3, 3]):
        flipped = np.unpackbits(child ^ population[parent]).mean()
        assert 0.02 < flipped < 0.08  # a mutated copy of its own parent
    assert told["best_fitness"] == 9.0 and np.array_equal(told["best_params"], params[1])
    np.testing.assert_array_equal(ga.candidates(told), params[[1, 3]])


def test_xnes_uses_the_papers_population_utilities_and_learning_rates():
    from farsa.components.algorithms.xnes import Xnes, XnesConfig

    d = 46
    es = Xnes(XnesConfig(), d)
    assert es.population == 4 + int(np.floor(3 * np.log(d))) == 15
    assert es.scale_rate == pytest.approx(3 * (3 + np.log(d)) / (5 * d * np.sqrt(d)))
    assert es.utilities.sum() == pytest.approx(0.0, abs=1e-12) and np.all(np.diff(es.utilities) <= 0)
    assert np.count_nonzero(np.isclose(es.utilities, -1 / 15)) == 7  # the worse half pushes alike: max(0, ...) - 1/lambda
    # on a sphere the scale shrinks and the covariance stays symmetric positive definite
    es = Xnes(XnesConfig(), 5)
    state = es.init(np.random.SeedSequence(2))
    for _ in range(200):
        params, state = es.ask(state)
        state = es.tell(state, -np.square(params - 1.0).sum(axis=1))
    assert state["sigma"] < 0.5 and np.abs(state["centre"] - 1.0).max() < 0.2
    cov = state["B"] @ state["B"].T
    assert np.all(np.linalg.eigvalsh(cov) > 0)


def test_openai_es_mirrors_its_samples_and_steps_by_adam_along_centred_ranks():
    from farsa.components.algorithms.openai_es import OpenaiEs, OpenaiEsConfig, centred_ranks

    np.testing.assert_allclose(centred_ranks(np.array([3.0, -1.0, 7.0, 0.0])), [1 / 6, -0.5, 0.5, -1 / 6])
    es = OpenaiEs(OpenaiEsConfig(samples=4, noise_std=0.1, step_size=0.01), 3)
    params, asked = es.ask(es.init(np.random.SeedSequence(1)))
    np.testing.assert_allclose(params[0::2] + params[1::2], 0.0, atol=1e-15)  # pairs around the centre 0
    np.testing.assert_allclose(params[0::2], 0.1 * asked["eps"])
    target = np.array([1.0, -1.0, 0.5])
    told = es.tell(asked, -np.square(params - target).sum(axis=1))
    # Adam's first step moves every coordinate by the step size, along the gradient's sign
    step = told["centre"] - asked["centre"]
    np.testing.assert_allclose(np.abs(step), 0.01, rtol=1e-5)
    ranks = centred_ranks(-np.square(params - target).sum(axis=1))
    np.testing.assert_array_equal(np.sign(step), np.sign((ranks[0::2] - ranks[1::2]) @ asked["eps"]))
    np.testing.assert_array_equal(es.candidates(told)[1], told["centre"])


@pytest.mark.parametrize("population, diagonal", [(8, True), (4, False)])  # 4: pycma keeps a range (mirrors)
def test_separable_and_small_cmaes_resume_bit_for_bit(tmp_path, population, diagonal):
    from farsa.runs import checkpoint
    from farsa.components.algorithms.cmaes import Cmaes, CmaesConfig

    cfg = CmaesConfig(population=population, diagonal=diagonal)

    def run(resume_at):
        es = Cmaes(cfg, 30)
        state, asked_all = es.init(np.random.SeedSequence(4)), []
        for generation in range(6):
            if generation == resume_at:
                checkpoint.save(tmp_path, {"algorithm": state})
                es, state = Cmaes(cfg, 30), checkpoint.load(tmp_path)["algorithm"]
            params, state = es.ask(state)
            state = es.tell(state, -np.square(params - 1).sum(axis=1))
            asked_all.append(params)
        return es, state, asked_all

    es, state, whole = run(None)
    if diagonal:
        assert es.describe()["covariance"] == "diagonal (separable)"
        live = es._live[0]  # pycma's separable model: a constant sampler, the scaling per coordinate adapted
        assert type(live.sm).__name__ == "GaussStandardConstant" and np.ptp(live.sigma_vec.scaling) > 0
        assert not any(np.shape(v) == (30, 30) for v in state["es"].values())  # no covariance matrix to keep
    _, _, resumed = run(3)
    for a, b in zip(whole, resumed):
        np.testing.assert_array_equal(a, b)


def test_nsga2_keeps_a_spread_non_dominated_front_of_two_conflicting_objectives():
    """Maximise -x0^2 and -(x0 - 2)^2: the Pareto set is x0 in [0, 2], every trade-off between them."""
    from farsa.components.algorithms.nsga2 import Nsga2, Nsga2Config

    nsga2 = Nsga2(Nsga2Config(population=20, generations=40), 3)
    state = nsga2.init(np.random.SeedSequence(3))
    for _ in range(40):
        x, state = nsga2.ask(state)
        a, b = -x[:, 0] ** 2, -(x[:, 0] - 2) ** 2
        state = nsga2.tell_objectives(state, a + b, {"left": a, "right": b})
    front = nsga2.front(state)
    assert front["objectives"] == ["left", "right"]
    values = np.array(front["front"])
    # no member of the front is dominated by another, and it spans the trade-off
    for v in values:
        assert not np.any(np.all(values >= v, axis=1) & np.any(values > v, axis=1))
    x0 = nsga2.candidates(state)[:, 0]
    assert len(x0) == len(values) >= 10 and np.all((x0 > -0.1) & (x0 < 2.1)) and np.ptp(x0) > 1.5
    np.testing.assert_allclose(values[:, 0], -x0 ** 2, rtol=1e-5, atol=1e-6)


def test_nsga2_evolves_the_grasp_over_its_six_fitness_terms_and_logs_each_front(tmp_path):
    from farsa.analysis import open_run

    overrides = ["+robot=icub", "+task=reach_grasp", "task.trial_steps=40", "algorithm=nsga2", "algorithm.population=6",
                 "algorithm.generations=2", "engine.threads=1"]
    experiment = farsa.compile(farsa.compose(overrides))
    experiment.evolve(run_dir=tmp_path, post_evaluate=False)
    fronts = open_run(tmp_path).fronts
    assert [f["generation"] for f in fronts] == [0, 1]
    assert fronts[-1]["objectives"] == ["D", "T", "O", "C", "Q", "G"]
    assert all(len(v) == 6 and all(0.0 <= x <= 1.0 for x in v) for v in fronts[-1]["front"])
    # `python -m farsa.analysis fitness` draws each pair of objectives' fronts beside the curves
    done = subprocess.run([sys.executable, "-m", "farsa.analysis", "fitness", str(tmp_path)], capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    panels = json.loads((tmp_path / "analysis" / "fitness-front.json").read_text())
    assert len(panels) == 15 and panels[0]["xlabel"] == "D" and panels[0]["ylabel"] == "T"
    assert [len(points) for points in panels[0]["points"]] == [len(f["front"]) for f in fronts]
    np.testing.assert_allclose(panels[-1]["points"][-1], np.array(fronts[-1]["front"])[:, [4, 5]])



# -- supervised learning ------------------------------------------------------------------
REACH = ["+robot=icub", "+task=reach", "engine.threads=1"]


def test_the_jacobian_transpose_teacher_reaches_every_target_it_is_given():
    experiment = farsa.compile(farsa.compose(REACH))
    trials = {"targets": experiment.task.reachable_targets[::8]}  # 288 of the 2304, across the grid
    _, _, details = experiment.evaluate(None, trials, controller=experiment.task.scripted_controller(trials, experiment.actuators))
    assert np.mean(details["distance"][0] < 0.05) >= 0.99


def test_backprop_learns_the_teachers_reach_from_its_demonstrations():
    experiment = farsa.compile(farsa.compose(REACH + ["task.trials=40", "algorithm=backprop", "algorithm.generations=12"]))
    inputs, targets = experiment.demonstrations(experiment.training_trials(np.random.default_rng(0)))
    assert inputs.shape[1] == 3 and targets.shape[1] == 6 and len(inputs) == 40 * experiment.task.trial_steps
    result = experiment.evolve(post_evaluate=False)
    losses = [g["loss"] for g in result["history"]]
    assert losses[-1] < 0.5 * losses[0]
    trials = {"targets": experiment.task.reachable_targets[::8]}
    before = farsa.compile(farsa.compose(REACH + ["algorithm=backprop", "algorithm.generations=1"])).make_algorithm()
    untrained = before.init(np.random.SeedSequence((farsa.compose(REACH).seed,)))["params"]
    reached = [np.mean(experiment.evaluate(p, trials)[2]["distance"][0] < 0.05) for p in (untrained, result["best_params"])]
    assert reached[0] < 0.1 and reached[1] > 0.8  # measured: 1 % and 95 %


def test_a_checkpoint_stays_small_and_a_resumed_run_reads_its_history_from_the_log(tmp_path):
    """The checkpoint is rewritten every generation: it holds the state to continue from, not the run's
    history (5 MB of JSON by generation 4700 of a reach run, once), which the run log keeps."""
    from farsa.runs import checkpoint

    run = QUICK + ["engine.threads=1"]
    (tmp_path / "whole").mkdir()
    (tmp_path / "run").mkdir()
    whole = farsa.compile(farsa.compose(run + ["algorithm.generations=6"])).evolve(tmp_path / "whole", post_evaluate=False)
    farsa.compile(farsa.compose(run + ["algorithm.generations=2"])).evolve(tmp_path / "run", post_evaluate=False)
    early = (tmp_path / "run" / checkpoint.NAME).stat().st_size
    resumed = farsa.compile(farsa.compose(run + ["algorithm.generations=6"])).evolve(tmp_path / "run", post_evaluate=False,
                                                                                      resume=True)
    assert abs((tmp_path / "run" / checkpoint.NAME).stat().st_size - early) < 64  # the same size 4 generations on
    assert "history" not in checkpoint.load(tmp_path / "run")
    untimed = [[{k: v for k, v in g.items() if k != "wall_s"} for g in r["history"]] for r in (whole, resumed)]
    assert untimed[0] == untimed[1] and len(untimed[1]) == 6
