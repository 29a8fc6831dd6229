"""evaluator=ray on a real Ray cluster on 127.0.0.1: a head and a second node, one CPU each."""

import importlib.util
import os
import pathlib
import signal
import sys

import numpy as np
import pytest

import farsa
from farsa.runs import checkpoint
from conftest import ONE_RAY
from farsa.errors import FarsaError

# Ray's single-machine mode: every Ray server of these tests listens on 127.0.0.1 only (read at import)
os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
os.environ["PATH"] = str(pathlib.Path(sys.executable).parent) + os.pathsep + os.environ["PATH"]  # Ray's `ray stop`

pytestmark = ONE_RAY
needs_ray = pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason='needs pip install -e ".[cluster]"')
REACH = ["+robot=icub", "+task=reach", "task.trials=8", "task.duration_s=2", "algorithm.generations=3"]
GRASP = ["+robot=icub", "+task=reach_grasp", "task.trial_steps=40", "task.post_evaluation_trials=4",
         "algorithm.generations=3"]


@pytest.fixture(scope="module")
def cluster():
    from ray.cluster_utils import Cluster

    nodes = Cluster(initialize_head=True, head_node_args={"num_cpus": 1, "node_ip_address": "127.0.0.1",
                                                          "include_dashboard": False})
    nodes.add_node(num_cpus=1, node_ip_address="127.0.0.1")
    yield nodes.address
    nodes.shutdown()


@pytest.fixture(scope="module")
def grasp_here():
    """The short grasp evolution in this process: what every Ray run must give."""
    return farsa.compile(farsa.compose(GRASP)).evolve(post_evaluate=False)


def _history(result):
    return [{k: v for k, v in g.items() if k != "wall_s"} for g in result["history"]]


def _evolve(overrides, **kwargs):
    experiment = farsa.compile(farsa.compose(overrides))
    return experiment, experiment.evolve(**kwargs)


@pytest.mark.slow
@needs_ray
@pytest.mark.parametrize("overrides", [REACH, GRASP], ids=["reach", "reach_grasp"])
def test_ray_evolution_is_bit_identical_to_local(cluster, overrides):
    _, local = _evolve(overrides)
    experiment, remote = _evolve(overrides + ["evaluator=ray", f"evaluator.address={cluster}"])
    assert _history(remote) == _history(local)
    np.testing.assert_array_equal(remote["best_params"], local["best_params"])
    # the candidates' re-test and the post-evaluation: one individual, its trials split over the workers
    np.testing.assert_array_equal(remote["selected_params"], local["selected_params"])
    assert remote["post_evaluation"] | {"wall_s": 0} == local["post_evaluation"] | {"wall_s": 0}
    assert experiment.evaluator.failures == 0


def _kill_workers_in_generation(monkeypatch, experiment, generation: int, workers):
    """SIGKILL the given workers' processes while generation `generation` is being evaluated."""
    import ray

    evaluator, calls, wait = experiment.evaluator, [], ray.wait

    def killing_wait(refs, **kwargs):
        calls.append(len(refs))
        if len(calls) == 1 and evaluator.evaluations == generation + 1:
            for worker in workers:
                os.kill(evaluator.pids[worker], signal.SIGKILL)
        return wait(refs, **kwargs)

    original = evaluator.evaluate

    def counting_evaluate(*args):
        calls.clear()
        evaluator.evaluations += 1
        return original(*args)

    evaluator.evaluations = 0
    monkeypatch.setattr(ray, "wait", killing_wait)
    monkeypatch.setattr(evaluator, "evaluate", counting_evaluate)


@pytest.mark.slow
@needs_ray
def test_a_killed_worker_costs_time_not_results(cluster, grasp_here, monkeypatch, caplog):
    experiment = farsa.compile(farsa.compose(GRASP + ["evaluator=ray", f"evaluator.address={cluster}"]))
    _kill_workers_in_generation(monkeypatch, experiment, 1, workers=[0])
    with caplog.at_level("WARNING", logger="farsa"):
        remote = experiment.evolve(post_evaluate=False)
    assert _history(remote) == _history(grasp_here)
    assert experiment.evaluator.failures >= 1
    assert "worker 0 died evaluating slice 0" in caplog.text and "evaluating it again on worker 1" in caplog.text


@pytest.mark.slow
@needs_ray
def test_no_worker_left_stops_at_the_last_checkpoint_and_resumes(cluster, grasp_here, monkeypatch, tmp_path):
    experiment = farsa.compile(farsa.compose(GRASP + ["evaluator=ray", f"evaluator.address={cluster}",
                                                      "evaluator.restarts=0", "evaluator.retries=1"]))
    _kill_workers_in_generation(monkeypatch, experiment, 1, workers=[0, 1])
    with pytest.raises(FarsaError, match="no worker left") as stop:
        experiment.evolve(tmp_path, post_evaluate=False)
    assert "\n" not in str(stop.value) and "resume=true" in str(stop.value)
    assert checkpoint.load(tmp_path)["generation"] == 0  # generation 1 never half-written
    resumed = farsa.compile(farsa.compose(GRASP)).evolve(tmp_path, post_evaluate=False, resume=True)
    assert _history(resumed) == _history(grasp_here)


@pytest.mark.slow
@needs_ray
def test_farsas_own_ray_listens_on_loopback_only():
    import psutil

    experiment = farsa.compile(farsa.compose(REACH + ["evaluator=ray"]))
    experiment.start_evaluator()
    try:
        ray_processes = {p.pid for p in psutil.process_iter(["cmdline"])
                         if any("ray" in part for part in p.info["cmdline"] or [])}
        listening = [c.laddr.ip for c in psutil.net_connections("inet")
                     if c.status == psutil.CONN_LISTEN and c.pid in ray_processes]
        assert listening and all(ip in ("127.0.0.1", "::ffff:127.0.0.1", "::1") for ip in listening), listening
        assert os.environ["RAY_AUTH_MODE"] == "token"
    finally:
        experiment.evaluator.close()


def test_ray_missing_gives_one_line(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray raises ImportError
    experiment = farsa.compile(farsa.compose(REACH + ["evaluator=ray"]))
    with pytest.raises(FarsaError, match=r'evaluator=ray needs Ray: pip install -e "\.\[cluster\]"'):
        experiment.evaluate(np.zeros((2, experiment.num_parameters)), experiment.training_trials(np.random.default_rng(0)))


def test_bad_evaluator_settings_name_the_key():
    with pytest.raises(FarsaError, match="evaluator.workers"):
        farsa.compile(farsa.compose(REACH + ["evaluator=ray", "evaluator.workers=0"]))
    with pytest.raises(FarsaError, match="evaluator.adress"):
        farsa.compose(REACH + ["evaluator=ray", "evaluator.adress=auto"])
