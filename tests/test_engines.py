"""The kinematic and dynamic engines, and early trial end."""

import os
import subprocess
import sys

import mujoco
import numba
import numpy as np
import pytest

import farsa
from farsa import lane_math

REACH = ["+robot=icub", "+task=reach", "task.trials=24"]


SIMULATION = {"kinematic": "KinematicSimulation", "dynamic": "DynamicSimulation"}


def test_kinematic_frames_match_mujoco_for_any_joint_angles():
    experiment = farsa.compile(farsa.compose(REACH + ["engine=kinematic"]))
    model = experiment.model
    engine = experiment.engine.start(model, 64)
    assert type(engine).__name__ == "KinematicSimulation"
    rng = np.random.default_rng(3)
    engine.qpos[:] = rng.uniform(model.jnt_range[:, 0], model.jnt_range[:, 1], size=(64, model.nq))
    engine.mocap_pos[:] = rng.normal(size=engine.mocap_pos.shape)
    engine.forward()
    data = mujoco.MjData(model)
    for i in range(64):
        data.qpos[:], data.mocap_pos[:] = engine.qpos[i], engine.mocap_pos[i]
        mujoco.mj_kinematics(model, data)
        np.testing.assert_allclose(engine.site_xpos[i], data.site_xpos, atol=1e-12)


@pytest.mark.parametrize("encoding", ["steady", "unsteady"])
@pytest.mark.parametrize("weights", [1.0, 5.0])  # mid-range commands, and saturated ones
def test_engines_agree_on_final_palm_positions(encoding, weights):
    params = np.random.default_rng(0).uniform(-weights, weights, (4, 46))
    palms = []
    for engine in ("kinematic", "dynamic"):
        experiment = farsa.compile(farsa.compose(REACH + ["task.trials=8", f"task.encoding={encoding}", f"engine={engine}"]))
        experiment.evaluate(params, experiment.training_trials(np.random.default_rng(1)))
        assert type(experiment.simulation).__name__ == SIMULATION[engine]  # the engine that ran
        palms.append(experiment.simulation.site_xpos[:, experiment.task.hand_site].copy())
    # ideal servos against servos with 5 ms physics: the final palms, 32 of them, agree within a millimetre
    assert np.linalg.norm(palms[0] - palms[1], axis=1).max() < 0.001
    assert np.ptp(palms[0], axis=0).max() > 0.1  # and the arm went to different places


def test_kinematic_engine_refuses_a_task_with_contacts():
    with pytest.raises(farsa.errors.FarsaError, match="engine=kinematic .* engine=dynamic"):
        farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp", "engine=kinematic"]))


@pytest.mark.parametrize("engine", ["kinematic", "dynamic"])
def test_early_end_changes_nothing_for_a_trial_that_never_settles(engine):
    def restless(step, inputs, sim):  # full speed, alternating direction: never still
        return np.full((len(inputs), 6), 1.0 if (step // 5) % 2 else 0.0)

    results = []
    for steps in (0, 10):
        experiment = farsa.compile(farsa.compose(REACH + [f"engine={engine}", f"task.settle.steps={steps}", "task.duration_s=3"]))
        result = experiment.evaluate(None, experiment.training_trials(np.random.default_rng(0)), controller=restless)
        assert type(experiment.simulation).__name__ == SIMULATION[engine]
        results.append((result.per_trial, result.details["distance"], result.steps_run))
    np.testing.assert_array_equal(results[0][0], results[1][0])
    assert results[0][2] == results[1][2]


def test_early_end_stops_trials_that_settle():
    experiment = farsa.compile(farsa.compose(REACH + ["task.duration_s=3"]))
    hold = lambda step, inputs, sim: np.full((len(inputs), 6), 0.5)  # zero velocity: still at once
    result = experiment.evaluate(None, experiment.training_trials(np.random.default_rng(0)), controller=hold)
    assert result.steps_run == 24 * 10  # 10 still steps, then every trial ended


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("encoding", ["steady", "unsteady"])
def test_fused_trials_compute_what_the_step_loop_does(encoding, threads, monkeypatch):
    """engine.fused runs each reach trial in one compiled loop; the step loop is the reference."""
    params = np.random.default_rng(4).uniform(-5, 5, (5, 46))
    runs = {}
    for fused in (False, True):
        experiment = farsa.compile(farsa.compose(REACH + [f"task.encoding={encoding}", f"engine.fused={fused}",
                                                          f"engine.threads={threads}"]))
        if fused:  # the compiled loop, not the step loop, ran every trial
            monkeypatch.setattr(type(experiment.engine.start(experiment.model, 1)), "step", None)
        result = experiment.evaluate(params, experiment.training_trials(np.random.default_rng(2)))
        sim = experiment.simulation
        runs[fused] = (result.per_trial, result.details["distance"], result.steps_run, sim.qpos.copy(), sim.site_xpos.copy(),
                       experiment.actuators[0].target.copy())
    (per_trial, distance, steps, qpos, sites, _), fused = runs[False], runs[True]
    np.testing.assert_allclose(fused[0], per_trial, rtol=1e-12)  # numpy's matmul and numba's loop round apart
    np.testing.assert_allclose(fused[1], distance, rtol=1e-9, atol=1e-13)
    assert fused[2] == steps < 5 * 24 * experiment.task.trial_steps  # the same early ends, and some
    np.testing.assert_allclose(fused[3], qpos, atol=1e-12)
    np.testing.assert_allclose(fused[4], sites, atol=1e-12)  # every site is current at the end, not only the read ones
    assert np.ptp(distance) > 0.05


def test_fused_trials_give_way_to_the_step_loop_for_a_clamp():
    params = np.random.default_rng(4).uniform(-5, 5, (2, 46))
    results = []
    for fused in (False, True):
        experiment = farsa.compile(farsa.compose(REACH + [f"engine.fused={fused}", "+network.clamp={motor.0: 0.5}"]))
        results.append(experiment.evaluate(params, experiment.training_trials(np.random.default_rng(2)))[1])
    np.testing.assert_array_equal(results[0], results[1])  # both ran the step loop


@pytest.mark.parametrize("task", [["+task=reach", "task.trials=4", "task.duration_s=2"],
                                  ["+task=reach_grasp", "task.trial_steps=40", "task.hold_steps=5"]])
def test_a_persistent_batch_gives_the_same_figures_to_the_last_bit(task):
    """engine.persistent (the default) only skips recomputing the positions the last step left."""
    results = []
    for persistent in (True, False):
        experiment = farsa.compile(farsa.compose(["+robot=icub", *task, "engine=dynamic", f"engine.persistent={persistent}"]))
        assert experiment.engine.describe()["persistent"] is persistent
        params = np.random.default_rng(3).uniform(-5, 5, (3, experiment.num_parameters))
        _, per_trial, details = experiment.evaluate(params, experiment.training_trials(np.random.default_rng(4)))
        assert experiment.simulation.batch.persistent is persistent
        results.append((per_trial, experiment.simulation.qpos.copy()))
    np.testing.assert_array_equal(results[0][0], results[1][0])
    np.testing.assert_array_equal(results[0][1], results[1][1])


@numba.njit
def _lane_math_over(x):
    e, s, c = np.empty_like(x), np.empty_like(x), np.empty_like(x)
    for i in range(x.shape[0]):
        e[i] = lane_math.exp(x[i])
        s[i], c[i] = lane_math.sincos(x[i])
    return e, s, c


def test_the_fused_loops_exp_and_sincos_are_libms_within_2_ulp():
    rng = np.random.default_rng(3)
    x = np.concatenate([rng.uniform(-60, 60, 200_000), np.arange(-40, 41) * np.pi / 4, [0.0, -0.0, 1e-300]])
    e, s, c = _lane_math_over(x)
    assert np.max(np.abs(e - np.exp(x)) / np.spacing(np.exp(x))) <= 2
    for got, want in ((s, np.sin(x)), (c, np.cos(x))):  # absolute near a zero of the function, else in ulp
        assert np.max(np.abs(got - want) / np.maximum(np.spacing(np.abs(want)), 2.3e-16)) <= 2
    e, s, c = _lane_math_over(np.array([np.nan, -800.0, 800.0]))
    assert np.isnan(e[0]) and 0 < e[1] < 1e-307 and 1e307 < e[2] < np.inf  # NaN stays NaN; saturates, never inf


LOOP_USE = """
import sys
import numpy as np
import farsa
from farsa.components.engines import kinematic

made, compile_loop = [], kinematic._trial_loop
kinematic._trial_loop = lambda *kernels: made.append(compile_loop(*kernels)) or made[-1]
experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach", "task.trials=2", "task.duration_s=1", sys.argv[1]]))
genomes = np.random.default_rng(0).normal(size=(8, experiment.num_parameters))
fitness = experiment.evaluate(genomes, experiment.training_trials(np.random.default_rng(0))).fitness
stats = made[0].stats
print(sum(stats.cache_hits.values()), sum(stats.cache_misses.values()), fitness.sum().hex())
"""


def test_the_fused_loop_is_compiled_once_then_loaded_and_a_new_network_is_compiled_afresh(tmp_path):
    """The trial loop kept on disk: the next process loads it (same figures to the bit); a network
    of another size is a new entry, never the old machine code."""
    def use(network):
        done = subprocess.run([sys.executable, "-c", LOOP_USE, network], capture_output=True, text=True, timeout=300,
                              env=os.environ | {"NUMBA_CACHE_DIR": str(tmp_path)})
        assert done.returncode == 0, done.stderr[-2000:]
        hits, misses, fitness = done.stdout.split()
        return int(hits), int(misses), fitness

    first, again, other = use("network.hidden=4"), use("network.hidden=4"), use("network.hidden=3")
    assert first[:2] == (0, 1) and again[:2] == (1, 0) and again[2] == first[2]
    assert other[:2] == (0, 1) and other[2] != first[2]
