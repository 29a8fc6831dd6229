"""engine=warp (MuJoCo Warp): clear errors everywhere, and on warp's CPU device the physics of engine=dynamic."""

import importlib.util
import json
import sys

import mujoco
import numpy as np
import pytest
from test_reach_grasp import placements, scripted_grasp

import farsa
from farsa.errors import FarsaError

needs_warp = pytest.mark.skipif(importlib.util.find_spec("mujoco_warp") is None, reason='needs pip install -e ".[gpu]"')
GRASP = ["+robot=icub", "+task=reach_grasp"]
ON_CPU = ["engine=warp", "engine.device=cpu"]


def test_warp_missing_gives_one_line(monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco_warp", None)
    with pytest.raises(FarsaError, match=r'engine=warp needs MuJoCo Warp: pip install -e "\.\[gpu\]"'):
        farsa.compile(farsa.compose(GRASP + ["engine=warp"]))


@needs_warp
def test_no_gpu_gives_one_line_naming_the_way_out():
    import warp

    if warp.is_cuda_available():
        pytest.skip("this machine has a CUDA GPU")
    with pytest.raises(FarsaError, match="no CUDA GPU here; use engine=dynamic .*engine.device=cpu"):
        farsa.compile(farsa.compose(GRASP + ["engine=warp"]))


@needs_warp
def test_a_feature_mujoco_warp_lacks_is_refused_by_name():
    experiment = farsa.compile(farsa.compose(GRASP + ["engine=dynamic"]))
    model = experiment.model
    model.opt.solver = mujoco.mjtSolver.mjSOL_PGS
    warp_engine = farsa.compile(farsa.compose(GRASP + ON_CPU)).engine
    with pytest.raises(FarsaError, match="MuJoCo Warp cannot run this world: mjSOL_PGS is unsupported. Use engine=dynamic"):
        warp_engine.check(model)


@pytest.mark.slow
@needs_warp
def test_scripted_grasp_on_mujoco_warp_holds_as_on_mujoco():
    results = {}
    for engine in (["engine=dynamic"], ON_CPU):
        experiment = farsa.compile(farsa.compose(GRASP + engine))
        _, per_trial, details = scripted_grasp(experiment, placements(experiment.task)[:5])
        results[engine[0]] = per_trial[0], details
    (reference, exact), (fitness, details) = results["engine=dynamic"], results["engine=warp"]
    assert details["success"][0].all() and (details["o_z"][0] > 0.05).all()
    np.testing.assert_allclose(fitness, reference, atol=1e-4)  # float32 physics (2.7e-6 measured)


@pytest.mark.slow
@needs_warp
def test_a_warp_run_logs_its_post_evaluation_from_mujoco(tmp_path):
    overrides = GRASP + ON_CPU + ["algorithm.generations=1", "task.trial_steps=20", "task.post_evaluation_trials=4",
                                  "selection.parents=false"]
    experiment = farsa.compile(farsa.compose(overrides))
    result = experiment.evolve(post_evaluate=True)
    assert experiment.exact().engine.name == "dynamic"
    again = experiment.exact().post_evaluate(result["selected_params"])
    assert again | {"wall_s": 0} == result["post_evaluation"] | {"wall_s": 0}


@needs_warp
def test_deterministic_is_handed_to_mujoco_warp():
    import mujoco_warp

    for flag, expected in (("true", int(mujoco_warp.DeterminismType.ALL)), ("false", 0)):
        experiment = farsa.compile(farsa.compose(GRASP + ON_CPU + [f"engine.deterministic={flag}"]))
        simulation = experiment.engine.start(experiment.model, 2)
        assert int(simulation.m.opt.deterministic) == expected


@pytest.mark.slow
@needs_warp
def test_the_bench_row_compares_warp_with_dynamic_on_the_same_batch():
    from farsa.bench import warp_rate

    (row,) = warp_rate(quick=True, device="cpu", trial_steps=5)
    assert row["case"] == "reach_grasp-dynamic+warp" and row["batch"] == 160 and row["ratio_vs_dynamic"] > 0


@pytest.mark.slow
@needs_warp
def test_a_buffer_overflow_stops_with_one_line_naming_the_key():
    experiment = farsa.compile(farsa.compose(GRASP + ON_CPU + ["engine.njmax=2"]))
    simulation = experiment.engine.start(experiment.model, 2, experiment.fields)
    simulation.reset(experiment.qpos0)
    simulation.forward()
    with pytest.raises(FarsaError, match=r"engine=warp: 2 world\(s\) overflowed MuJoCo Warp's NEFC buffer; raise engine.njmax \(now 2\)"):
        for _ in range(20):  # the ball settles on the table: contact rows
            simulation.step()


def test_buffers_have_room_for_what_random_genomes_meet():
    from components.engines.warp import WarpEngineConfig, buffers

    model = farsa.compile(farsa.compose(GRASP)).model
    nconmax, njmax = buffers(model, WarpEngineConfig())
    assert nconmax >= 2 * 27 and njmax >= 2 * 116  # twice what MuJoCo C met under random motors (600 steps)
    assert buffers(model, WarpEngineConfig(nconmax=10, njmax=20)) == (10, 20)


@pytest.mark.slow
@needs_warp
def test_the_gpu_check_script_runs_on_the_cpu_device():
    import subprocess

    result = subprocess.run([sys.executable, "tests/gpu_check.py", "--device", "cpu", "--quick"], capture_output=True, text=True)
    rows = [json.loads(line) for line in result.stdout.splitlines() if line.startswith("{")]
    assert result.returncode == 0, result.stdout + result.stderr
    assert [row["check"] for row in rows] == ["scripted grasp", "reach post-evaluation", "bench"]
    assert rows[0]["held_warp"] == rows[0]["placements"] == 2 and rows[1]["max_distance_difference_m"] < 0.005
