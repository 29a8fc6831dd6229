"""Algorithms and the evolution loop."""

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


@pytest.mark.parametrize("algorithm", ["steady_state", "cmaes"])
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


@pytest.mark.parametrize("algorithm,generations", [("steady_state", 60), ("cmaes", 30)])
def test_short_evolution_raises_best_fitness(algorithm, generations):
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
    assert after > 1.3 * before
    mean = [g["mean"] for g in result["history"]]
    assert np.mean(mean[-3:]) > 2 * mean[0]
