"""Quality-diversity: MAP-Elites and CMA-ME through pyribs, and novelty search, over the behaviour
descriptors a task declares; test.cell, the workbench's elites, and any run's coverage (log.behaviours)."""

import json

import numpy as np
import pytest
from conftest import run_farsa

import farsa
from farsa.analysis import open_run
from farsa.errors import FarsaError

PHOTOTAXIS = ["+robot=khepera", "+task=phototaxis", "algorithm=map_elites", "algorithm.generations=6", "task.duration_s=4",
              "log.behaviours=true"]


@pytest.fixture(scope="module")
def phototaxis_run(tmp_path_factory):
    where = tmp_path_factory.mktemp("qd")
    result = run_farsa(PHOTOTAXIS + [f"hydra.run.dir={where / 'run'}"], cwd=where)
    assert result.returncode == 0, result.stderr[-2000:]
    return where / "run"


def test_the_archive_is_logged_each_generation_and_only_grows(phototaxis_run):
    run = open_run(phototaxis_run)
    archives = run.archives
    assert [a["generation"] for a in archives] == list(range(6))
    sizes = [len(a["fitness"]) for a in archives]
    assert sizes == sorted(sizes) and 1 < sizes[-1] <= 100  # MAP-Elites never empties a cell
    assert run.archive["names"] == ["end_x", "end_y"] and run.archive["cells"] == 10
    best = [max(a["fitness"]) for a in archives]
    assert best == sorted(best)  # the archive keeps its best elite
    (xlo, xhi), (ylo, yhi) = run.archive["bounds"]
    ends = np.asarray(run.archive["descriptors"])
    assert (ends[:, 0] >= xlo).all() and (ends[:, 0] <= xhi).all() and (ends[:, 1] >= ylo).all() and (ends[:, 1] <= yhi).all()
    generations = run.generations
    assert generations["archive_size"].tolist() == sizes
    assert generations["coverage"].iloc[-1] == pytest.approx(sizes[-1] / 100)
    assert generations["qd_score"].iloc[-1] == pytest.approx(sum(archives[-1]["fitness"]), rel=1e-5)
    assert run.post_evaluation is not None  # the best elites re-tested, the winner post-evaluated


def test_the_heat_map_draws_every_filled_cell(phototaxis_run, tmp_path):
    import json
    import subprocess
    import sys

    out = tmp_path / "archive.png"
    result = subprocess.run([sys.executable, "-m", "farsa.analysis", "archive", str(phototaxis_run), "--out", str(out)],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[-2000:]
    assert out.is_file() and out.stat().st_size > 10_000
    heat, curve, _ = json.loads(out.with_suffix(".json").read_text())  # the heat map, coverage, QD score
    archive = open_run(phototaxis_run).archive
    assert len(heat["points"][0]) == len(archive["fitness"]) and heat["xlabel"] == "end_x"  # a dot per elite
    [coverage] = curve["lines"]
    assert coverage["x"] == [1, 2, 3, 4, 5, 6] and coverage["y"][-1] == pytest.approx(len(archive["fitness"]))


def test_every_task_declares_descriptors_and_one_without_is_refused_by_name(monkeypatch):
    """Every shipped task describes its behaviour; a task that did not would be refused by name at
    compile time (here an ability no task has stands in for WithDescriptors)."""
    import abc

    from farsa import experiment, interfaces, registry

    assert all(issubclass(registry.lookup("task", name), interfaces.WithDescriptors) for name in registry.available("task"))
    for args in (["+robot=epuck", "+task=obstacle_avoidance"], ["+robot=icub", "+task=reach"], ["+robot=marxbot", "+task=aggregation"]):
        compiled = farsa.compile(farsa.compose(args))
        names = [name for name, _, _ in compiled.task.descriptor_space()]
        assert names in (["end_x", "end_y"], ["palm_x", "palm_z"]), names
    monkeypatch.setattr(experiment, "WithDescriptors", type("Unheard", (abc.ABC,), {}))
    with pytest.raises(FarsaError, match=r"^algorithm=map_elites keeps an archive over behaviour descriptors; "
                                         r"task=obstacle_avoidance declares none \(tasks with them: \)$"):
        farsa.compile(farsa.compose(["+robot=epuck", "+task=obstacle_avoidance", "algorithm=map_elites"]))
    with pytest.raises(FarsaError, match=r"^log.behaviours=true logs each individual's behaviour descriptors; task=reach declares none"):
        farsa.compile(farsa.compose(["+robot=icub", "+task=reach", "log.behaviours=true"]))


def test_the_reach_and_the_group_tasks_are_described_by_where_they_end(tmp_path):
    """The reach: where the palm ends (x and z, over the targets' box); aggregation: the group's centre."""
    reach = run_farsa(["+robot=icub", "+task=reach", "algorithm=map_elites", "algorithm.generations=2", "algorithm.batch_size=5",
                       "task.trials=4", "task.duration_s=1", f"hydra.run.dir={tmp_path / 'reach'}"], cwd=tmp_path)
    assert reach.returncode == 0, reach.stderr[-2000:]
    archive = open_run(tmp_path / "reach").archive
    (xlo, xhi), (zlo, zhi) = archive["bounds"]
    assert archive["names"] == ["palm_x", "palm_z"] and xlo < -0.4 < 0.28 < xhi and zlo < -0.18 < 0.46 < zhi
    assert len(archive["fitness"]) >= 2
    group = run_farsa(["+robot=marxbot", "+task=aggregation", "algorithm=novelty", "algorithm.generations=2", "algorithm.population=6",
                       "task.trials=2", "task.duration_s=2", f"hydra.run.dir={tmp_path / 'group'}"], cwd=tmp_path)
    assert group.returncode == 0, group.stderr[-2000:]
    assert open_run(tmp_path / "group").archive["names"] == ["end_x", "end_y"]


@pytest.mark.slow
def test_map_elites_on_the_grasp(tmp_path):
    """The issue's must-show: three generations of MAP-Elites on the grasp log an archive over where the palm ends."""
    result = run_farsa(["+robot=icub", "+task=reach_grasp", "algorithm=map_elites", "algorithm.generations=3",
                        f"hydra.run.dir={tmp_path / 'run'}"], cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-2000:]
    archive = open_run(tmp_path / "run").archive
    assert archive["names"] == ["palm_x", "palm_y"] and archive["generation"] == 2 and len(archive["fitness"]) >= 2


# -- the algorithms on problems whose answer is known ------------------------------------------

SPACE = [["x", -5.0, 5.0], ["y", -5.0, 5.0]]


def _evolve(algorithm, generations: int, fitness_of, seed: int = 3) -> dict:
    """Ask and tell `generations` times; each genome's first two genes are its behaviour."""
    state = algorithm.init(np.random.SeedSequence(seed))
    for _ in range(generations):
        x, state = algorithm.ask(state)
        state = algorithm.tell_descriptors(state, fitness_of(x), x[:, :2], SPACE)
    return state


def test_the_grid_bins_descriptors_as_pyribs_does():
    from ribs.archives import GridArchive

    from farsa.grid import best_per_cell, cell_of

    points = np.random.default_rng(0).uniform(-5, 5, (500, 2))
    points[:3] = [[-5, -5], [5, 5], [0, 0]]  # the bounds and a boundary
    archive = GridArchive(solution_dim=2, dims=[7, 7], ranges=[(-5, 5), (-5, 5)])
    expected = np.stack(np.unravel_index(archive.index_of(points), (7, 7)), axis=1)
    np.testing.assert_array_equal(cell_of(points, [(-5, 5), (-5, 5)], 7), expected)
    fitness = -np.abs(points).sum(axis=1)
    kept = best_per_cell(points, fitness, [(-5, 5), (-5, 5)], 7)
    archive.add(points, fitness, points)
    assert len(kept) == len(archive) and sorted(fitness[kept]) == sorted(archive.data("objective"))


def test_novelty_is_the_mean_distance_to_the_nearest_behaviours():
    from farsa.components.algorithms.novelty import Novelty, NoveltyConfig

    novelty = Novelty(NoveltyConfig(neighbours=1), 2)
    points = np.array([[0.0], [1.0], [3.0]])
    np.testing.assert_allclose(novelty.novelty(points, points, [["x", 0.0, 10.0]]), [0.1, 0.1, 0.2])
    two = Novelty(NoveltyConfig(neighbours=2), 2).novelty(points, np.concatenate([points, [[2.0]]]), [["x", 0.0, 10.0]])
    np.testing.assert_allclose(two, [0.15, 0.1, 0.15])  # the archive's behaviour [2] counts as a neighbour


def test_novelty_search_ignores_fitness_and_spreads_where_fitness_would_gather():
    """Fitness pulls every genome to the origin; novelty search covers the plane, whatever the fitness says."""
    from farsa.components.algorithms.novelty import Novelty, NoveltyConfig
    from farsa.grid import coverage_and_qd_score

    algorithm = Novelty(NoveltyConfig(population=20, archive_add=3), 4)
    gather = _evolve(algorithm, 25, lambda x: -np.square(x).sum(axis=1))
    scatter = _evolve(algorithm, 25, lambda x: np.square(x).sum(axis=1))
    np.testing.assert_array_equal(gather["parents"], scatter["parents"])  # the same behaviours, the same search
    assert len(gather["archive_fitness"]) == 25 * 3
    kept = np.concatenate([gather["archive_descriptors"], gather["parent_descriptors"]])
    assert algorithm.logged(gather)["coverage"] == coverage_and_qd_score(kept, np.zeros(len(kept)), [(-5, 5), (-5, 5)], 10)[0] > 0.5
    both = Novelty(NoveltyConfig(population=20, archive_add=3, objectives="novelty_fitness"), 4)
    pulled = _evolve(both, 25, lambda x: -np.square(x).sum(axis=1))
    distance = {name: np.linalg.norm(s["parents"][:, :2], axis=1) for name, s in (("novelty", gather), ("both", pulled))}
    assert distance["novelty"].mean() > 2.5 and distance["novelty"].mean() > distance["both"].mean() + 0.5  # fitness now pulls
    assert distance["both"].min() < 0.5 < distance["novelty"].min()


def test_cma_me_adapts_each_emitters_cma_es_and_restarts_it_when_it_stops_adding():
    from farsa.components.algorithms.cma_me import CmaMe, CmaMeConfig
    from farsa.components.algorithms.map_elites import MapElites, MapElitesConfig

    fitness_of = lambda x: -np.square(x[:, 2:]).sum(axis=1)  # noqa: E731 (the genes beyond the behaviour should be 0)
    cma = CmaMe(CmaMeConfig(emitters=2, batch_size=10), 6)
    state = _evolve(cma, 40, fitness_of)
    assert state["es_cov"].shape == (2, 6, 6) and state["es_mean"].shape == (2, 6)
    assert not np.allclose(state["es_cov"][0], np.eye(6)) and state["es_itrs"].tolist() == [39, 39]
    assert state["es_restarts"].sum() >= 1 and (state["es_sigma"] != 1.5).all()
    logged = cma.logged(state)
    assert logged["restarts"] == state["es_restarts"].sum() and logged["archive_size"] == len(state["fitness"])
    me = _evolve(MapElites(MapElitesConfig(emitters=2, batch_size=10), 6), 40, fitness_of)
    assert len(state["fitness"]) > 40 and state["fitness"].mean() > me["fitness"].mean()  # CMA-ES drives the rest to 0
    halfway = _evolve(cma, 20, fitness_of)  # 20 more from the state's arrays alone give the same archive
    for _ in range(20):
        x, halfway = cma.ask({k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in halfway.items()})
        halfway = cma.tell_descriptors(halfway, fitness_of(x), x[:, :2], SPACE)
    np.testing.assert_array_equal(halfway["solutions"], state["solutions"])


# -- on a task, from the command line ----------------------------------------------------------

@pytest.mark.parametrize("name", ["cma_me", "novelty"])
def test_cma_me_and_novelty_log_an_archive_and_post_evaluate_its_best(tmp_path, name):
    result = run_farsa(PHOTOTAXIS[:2] + [f"algorithm={name}", "algorithm.generations=5", "task.duration_s=4",
                                         f"hydra.run.dir={tmp_path / 'run'}"], cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-2000:]
    run = open_run(tmp_path / "run")
    assert [a["generation"] for a in run.archives] == list(range(5)) and run.archive["names"] == ["end_x", "end_y"]
    generations = run.generations
    assert generations["coverage"].iloc[-1] == pytest.approx(len(run.archive["fitness"]) / 100)
    assert generations["qd_score"].iloc[-1] == pytest.approx(sum(run.archive["fitness"]), rel=1e-5)
    if name == "cma_me":
        assert generations["sigma"].iloc[-1] != 1.5 and "restarts" in generations
    else:
        assert generations["archive_size"].tolist() == [4, 8, 12, 16, 20]  # archive_add a generation
    assert run.post_evaluation is not None


def _test(run_dir, tmp_path, *extra):
    where = tmp_path / f"test{len(list(tmp_path.glob('test*')))}"  # each test its own log
    return run_farsa(PHOTOTAXIS[:2] + ["action=test", f"test.run={run_dir}", *extra, f"hydra.run.dir={where}"], cwd=tmp_path)


def test_action_test_takes_a_cells_elite_or_the_best_and_says_which(phototaxis_run, tmp_path):
    from farsa.grid import cell_of

    archive = open_run(phototaxis_run).archive
    best = int(np.argmax(archive["fitness"]))
    cell = cell_of([archive["descriptors"][best]], archive["bounds"], 10)[0].tolist()
    by_best = _test(phototaxis_run, tmp_path, "test.cell=best")
    assert by_best.returncode == 0, by_best.stderr[-2000:]
    assert f"testing the best elite (cell {cell}, fitness {archive['fitness'][best]:.4g}) (test.cell=best: no selection)" in by_best.stdout
    by_cell = _test(phototaxis_run, tmp_path, f"test.cell=[{cell[0]},{cell[1]}]")
    assert by_cell.returncode == 0 and f"testing the elite of cell {cell}" in by_cell.stdout
    figures = [open_run(sorted(tmp_path.glob("test*"))[k]).post_evaluation for k in (0, 1)]
    assert figures[0]["genome"] == figures[1]["genome"] and figures[0]["fitness"] == figures[1]["fitness"]
    filled = {tuple(c) for c in cell_of(archive["descriptors"], archive["bounds"], 10).tolist()}
    empty = next((i, j) for i in range(10) for j in range(10) if (i, j) not in filled)
    refused = _test(phototaxis_run, tmp_path, f"test.cell=[{empty[0]},{empty[1]}]")
    assert refused.returncode == 2 and f"test.cell=[{empty[0]}, {empty[1]}]: that cell is empty; the fittest filled ones: {cell}" in refused.stderr
    assert refused.stderr.count("\n") == 1
    outside = _test(phototaxis_run, tmp_path, "test.cell=[3,10]")
    assert outside.returncode == 2 and "give best, or 2 grid indices in 0..9" in outside.stderr
    both = _test(phototaxis_run, tmp_path, "test.cell=best", "test.genome=generation:1")
    assert both.returncode == 2 and "each name the individual to test: give one" in both.stderr


def test_test_cell_on_a_run_without_an_archive_names_the_algorithms_that_keep_one(tmp_path):
    ga = run_farsa(PHOTOTAXIS[:2] + ["algorithm.generations=2", "task.duration_s=4", f"hydra.run.dir={tmp_path / 'ga'}"], cwd=tmp_path)
    assert ga.returncode == 0, ga.stderr[-2000:]
    refused = _test(tmp_path / "ga", tmp_path, "test.cell=best")
    assert refused.returncode == 2 and refused.stderr.count("\n") == 1
    assert "test.cell needs a quality-diversity run (algorithm=map_elites, cma_me or novelty; this run's is steady_state)" in refused.stderr


def test_any_runs_coverage_is_measured_on_the_grid_map_elites_keeps(phototaxis_run, tmp_path):
    """Every individual MAP-Elites evaluated, binned again: exactly its archive's cells and QD score."""
    import subprocess
    import sys

    ga = run_farsa(PHOTOTAXIS[:2] + ["algorithm.generations=6", "task.duration_s=4", "log.behaviours=true",
                                     f"hydra.run.dir={tmp_path / 'ga'}"], cwd=tmp_path)
    assert ga.returncode == 0, ga.stderr[-2000:]
    out = tmp_path / "coverage.png"
    done = subprocess.run([sys.executable, "-m", "farsa.analysis", "coverage", str(phototaxis_run), str(tmp_path / "ga"),
                           "--out", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    rows = [line.split(" | ") for line in out.with_suffix(".md").read_text().splitlines()[2:4]]
    me = open_run(phototaxis_run)
    assert rows[0][0] == "| map_elites" and rows[1][0] == "| steady_state"
    assert rows[0][3] == rows[1][3] == "240"  # 40 evaluations a generation each
    assert float(rows[0][5]) == pytest.approx(100 * me.generations["coverage"].iloc[-1], abs=0.5)
    assert float(rows[0][6]) == pytest.approx(me.generations["qd_score"].iloc[-1], rel=1e-3)
    coverage, qd = json.loads(out.with_suffix(".json").read_text())
    assert len(coverage["lines"]) == 2 and coverage["lines"][0]["x"] == [40, 80, 120, 160, 200, 240]
    missing = subprocess.run([sys.executable, "-m", "farsa.analysis", "coverage", str(tmp_path / "test_missing")],
                             capture_output=True, text=True)
    assert missing.returncode == 2


def test_the_workbench_lists_the_elites_by_cell_and_tests_the_one_on_screen(phototaxis_run):
    import socket

    import viser

    from farsa.gui.app import Workbench

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = viser.ViserServer(host="127.0.0.1", port=port, verbose=False)
    try:
        bench = Workbench(phototaxis_run, server)
        labels = [label for label in bench.individuals() if label.startswith("elite of cell ")]
        assert len(labels) == len(open_run(phototaxis_run).archive["fitness"])
        fitness = [float(label.rsplit("fitness ", 1)[1].rstrip(")")) for label in labels]
        assert fitness == sorted(fitness, reverse=True)  # the fittest first
        bench.pick.value = labels[0]
        bench.load()
        cell = labels[0].split("[")[1].split("]")[0].replace(" ", "")
        assert f"test.cell=[{cell}]" in bench.changes.content, bench.changes.content
        bench.live.close()
    finally:
        server.stop()
