"""The tutorial "Adding a sensor, a task, a network, an engine" (docs/tutorials/adding-a-component.md): its examples, written into a copy of the checkout, run as printed.

Each example block starts with a comment naming its file (components/... or conf/...);
only those files are added: nothing in farsa/ or pyproject.toml changes.
"""

import re
import subprocess
import sys

import pytest
from conftest import ROOT, copy_checkout, run_farsa

BLOCK = re.compile(r"```(?:python|yaml)\n# ((?:components|conf)/\S+\.(?:py|yaml))\n(.*?)```", re.S)


def examples() -> dict[str, str]:
    page = (ROOT / "docs" / "tutorials" / "adding-a-component.md").read_text()
    return {path: text for path, text in BLOCK.findall(page)}


@pytest.fixture(scope="module")
def checkout(tmp_path_factory):
    where = tmp_path_factory.mktemp("checkout")
    copy_checkout(where)
    for path, text in examples().items():
        assert not (where / path).exists(), f"{path} would replace a shipped file"
        (where / path).write_text(text)
    return where


def test_the_tutorial_shows_a_sensor_a_task_a_network_and_an_engine():
    assert sorted(examples()) == ["components/engines/serial.py", "components/networks/perceptron.py",
                                  "components/sensors/joint_speed.py", "components/tasks/raise_hand.py",
                                  "conf/engine/serial.yaml", "conf/network/perceptron.yaml", "conf/task/raise_hand.yaml"]


def test_the_new_components_are_registered_and_compile_together(checkout):
    result = run_farsa(["+robot=icub", "+task=raise_hand", "network=perceptron", "engine=serial", "action=compile"], cwd=checkout)
    assert result.returncode == 0, result.stderr[-2000:]
    # 2 joint positions + 2 joint speeds -> 2 motors: (4 + 1) x 2 parameters
    for expected in ["joint_speed", "size 2", "free parameters: 10", '"name": "serial"']:
        assert expected in result.stdout, expected


def test_the_new_task_evolves_on_the_new_network_and_engine(checkout):
    run_dir = checkout / "run"
    result = run_farsa(["+robot=icub", "+task=raise_hand", "network=perceptron", "engine=serial", "algorithm.generations=4",
                        "task.duration_s=1", f"hydra.run.dir={run_dir}"], cwd=checkout)
    assert result.returncode == 0, result.stderr[-2000:]
    assert "mean_height_m" in result.stdout  # the post-evaluation's report, in the log
    script = f"""
from farsa.analysis import open_run
run = open_run({str(run_dir)!r})
best = run.generations["best"].tolist()
assert len(best) == 4 and best[-1] >= best[0], best   # the same trials every generation: the GA keeps its best
print(run.post_evaluation["mean_height_m"])
"""
    checked = subprocess.run([sys.executable, "-c", script], cwd=checkout, capture_output=True, text=True)
    assert checked.returncode == 0, checked.stderr[-2000:]
    assert 0.0 < float(checked.stdout) < 1.5  # metres: a hand, not a fault


def test_the_new_engine_is_the_same_physics_as_the_batched_one(checkout):
    script = """
import numpy as np, farsa
runs = []
for engine in ("dynamic", "serial"):
    e = farsa.compile(farsa.compose(["+robot=icub", "+task=reach", "task.trials=4", "task.duration_s=2", f"engine={engine}"]))
    genomes = np.random.default_rng(0).uniform(-5, 5, (3, e.num_parameters))
    result = e.evaluate(genomes, e.training_trials(np.random.default_rng(1)))
    runs.append((result.per_trial, result.details["distance"], result.steps_run))
assert type(e.simulation).__name__ == "SerialSimulation"
(a, da, sa), (b, db, sb) = runs
assert np.array_equal(a, b) and np.array_equal(da, db) and sa == sb, (a, b)
print(float(da.min()), float(da.max()))
"""
    checked = subprocess.run([sys.executable, "-c", script], cwd=checkout, capture_output=True, text=True)
    assert checked.returncode == 0, checked.stderr[-2000:]
    low, high = map(float, checked.stdout.split())
    assert high - low > 0.05  # the genomes took the palm to different places: a real comparison
