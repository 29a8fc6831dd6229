"""Quality-diversity: MAP-Elites through pyribs over the behaviour descriptors a task declares."""

import numpy as np
import pytest
from conftest import run_farsa

import farsa
from farsa.analysis import open_run
from farsa.errors import FarsaError

PHOTOTAXIS = ["+robot=khepera", "+task=phototaxis", "algorithm=map_elites", "algorithm.generations=6", "task.duration_s=4"]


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


def test_a_task_without_descriptors_is_refused_by_name():
    with pytest.raises(FarsaError, match="task=obstacle_avoidance declares none .tasks with them: phototaxis, reach_grasp."):
        farsa.compile(farsa.compose(["+robot=epuck", "+task=obstacle_avoidance", "algorithm=map_elites"]))


@pytest.mark.slow
def test_map_elites_on_the_grasp(tmp_path):
    """The issue's must-show: three generations of MAP-Elites on the grasp log an archive over where the palm ends."""
    result = run_farsa(["+robot=icub", "+task=reach_grasp", "algorithm=map_elites", "algorithm.generations=3",
                        f"hydra.run.dir={tmp_path / 'run'}"], cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-2000:]
    archive = open_run(tmp_path / "run").archive
    assert archive["names"] == ["palm_x", "palm_y"] and archive["generation"] == 2 and len(archive["fitness"]) >= 2
