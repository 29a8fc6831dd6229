"""The command line: compile, errors, sweeps, post-evaluation."""

import pytest
from conftest import QUICK, RAY_LAUNCHER, SUBMITIT, run_farsa

from farsa.runread import RunRecord

BASE = ["+robot=icub", "+task=reach"]


def test_compile_prints_the_graph_and_exits_0(tmp_path):
    result = run_farsa(BASE + ["action=compile"], cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    for expected in ["robot     icub", "engine", "relative_position", "size 3", "joint_velocity", "size 6",
                     "hidden     4 x logistic", "free parameters: 46", "steady_state"]:
        assert expected in out, expected
    assert not list(tmp_path.glob("outputs/**/run.mcap"))  # nothing evolved


@pytest.mark.parametrize(
    "override, message",
    [
        ("task.trails=3", "unknown key 'task.trails' (did you mean 'task.trials'?)"),
        ("task.trials=abc", "bad value for 'task.trials'"),
        ("algorithm=cma", "unknown algorithm 'cma' (did you mean 'cmaes'?); available: backprop, cma_me, cmaes, generational, map_elites, novelty, nsga2, openai_es, steady_state, xnes"),
        ("task.encodings.unsteady.sensors.0.name=sonar",
         "unknown sensor 'sonar'; available: ground, image_offset, infrared, joint_position, light, linear_camera, "
         "relative_position, signal_receiver, touch, traction, wheel_speed"),
        ("network.neuron=spiking", "unknown neuron 'spiking'; available: gaussian, leaky_integrator, logistic, periodic, ramp, threshold, winner_take_all"),
        ("task.encodings.unsteady.actuators.0.joints=[torso_yaw,l_wrist_twist]",
         "task 'reach' needs joints that robot 'icub' lacks: l_wrist_twist"),
        ("task.encoding=stedy", "unknown task.encoding 'stedy' (did you mean 'steady'?)"),
        ("action=evolv", "unknown action 'evolv' (did you mean 'evolve'?)"),
        ("algorithm.parents=-20", "algorithm.parents must be >= 1 and <= 10000, got -20"),
        ("algorithm.mutation_rate=1.5", "algorithm.mutation_rate must be >= 0 and <= 1, got 1.5"),
        ("task.trials=0", "task.trials must be >= 1 and <= 100,000, got 0"),
        ("algorithm=cmaes algorithm.population=0", "algorithm.population must be >= 2 and <= 100,000, got 0"),
        ("robot.urdf_model=iCubGenova1", "icub-models has no model 'iCubGenova1' (robot.urdf_model) (did you mean"),
        ("+task=reach_grasp engine=kinematic", None),
        ("resume=true", "nothing to resume at"),
        ("+_target_=os.system", "unknown top-level key '_target_'"),
        ("+task._target_=os.system", "unknown key 'task._target_' for task 'reach'"),
        ("network.circuits=[{sensor:eyes,actuator:neck,weights:[[1.0]],biases:[0.0]}]", "network.circuits: no sensor tagged 'eyes'"),
        ("+task.encodings.unsteady.sensors.0.pont=target",
         "unknown key 'sensors[0].pont' for sensor 'relative_position' (did you mean 'point'?)"),
        ("replay.trial=400", "replay.trial=400 is not a trial of this task: it has trials 0..399"),
        ("+robot=marxbot +task=reach_grasp", "task 'reach_grasp' has no preset for robot 'marxbot'; it runs on: icub"),
        # the four cases of the bad-input issue: each a named key, its value and its range
        ("+task=reach_grasp task.control_hz=0", "task.control_hz must be > 0 and <= 10000, got 0"),
        ("+task=reach_grasp engine.timestep=0", "engine.timestep must be > 0 and <= 1, got 0"),
        ("+task=reach_grasp task.area_side=-1", "task.area_side must be >= 0 and <= 10, got -1"),
        ("+task=reach_grasp task.ball_radius=0", "task.ball_radius must be > 0 and <= 1, got 0"),
        ("+task=reach_grasp task.table_centre=[-0.36]", "task.table_centre must be 2 values, each >= -10 and <= 10, got 1 values"),
        ("+task=reach_grasp task.ball_radius=nan", "task.ball_radius must be > 0 and <= 1, got nan"),
        ("+task=reach_grasp task.arm_body=r_sholder_1",
         "task.arm_body=r_sholder_1: the robot has no such body (did you mean 'r_shoulder_1'?)"),
    ],
)
def test_bad_input_gives_one_line_and_exit_2(tmp_path, override, message):
    run_dir = tmp_path / "never"
    extra = override.split(" ")
    base = [b for b in BASE if not any(o.split("=")[0] == b.split("=")[0] for o in extra)]
    result = run_farsa(base + extra + [f"hydra.run.dir={run_dir}"], cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    if message:
        assert message in result.stderr
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    assert not run_dir.exists()  # no half-made run dir


def test_unknown_robot_lists_the_available_ones(tmp_path):
    result = run_farsa(["+robot=icb", "+task=reach"], cwd=tmp_path)
    assert result.returncode == 2
    assert "unknown robot 'icb' (did you mean 'icub'?); available: epuck, icub, khepera, marxbot" in result.stderr


def test_missing_task_says_how_to_add_one(tmp_path):
    result = run_farsa(["+robot=icub"], cwd=tmp_path)
    assert result.returncode == 2 and "add +task=<name>" in result.stderr


@pytest.mark.parametrize("launcher", [[], ["hydra/launcher=joblib"], SUBMITIT, RAY_LAUNCHER])
def test_sweep_of_2_jobs_gives_2_run_dirs_with_valid_logs(tmp_path, launcher):
    result = run_farsa(["-m"] + BASE + QUICK + ["algorithm.generations=1", "task.encoding=steady,unsteady"] + launcher,
                       cwd=tmp_path, env={"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"})  # the Ray launcher's Ray: on 127.0.0.1
    assert result.returncode == 0, result.stderr[-2000:]
    logs = sorted(tmp_path.glob("outputs/multirun/*/*/*/run.mcap"))
    assert len(logs) == 2
    encodings = set()
    for log in logs:
        record = RunRecord(log.parent)
        assert len(record.generations) == 1 and record.post_evaluation["targets"] == 2304
        assert record.best_genome().shape == (46,)
        encodings.add(record.config.task.encoding)
    assert encodings == {"steady", "unsteady"}


def test_run_log_then_action_test_post_evaluates_the_best(tmp_path):
    run_dir = tmp_path / "run"
    result = run_farsa(BASE + QUICK + [f"hydra.run.dir={run_dir}"], cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-2000:]
    record = RunRecord(run_dir)
    assert record.metadata["farsa.versions"]["mujoco"].startswith("4")
    assert "encoding: unsteady" in record.metadata["farsa.config"]["yaml"]
    gens = record.generations
    assert gens["generation"].tolist() == [0, 1]
    for key in ("best", "mean", "min", "std", "evaluations", "wall_s"):
        assert key in gens.columns
    assert gens["evaluations"].iloc[0] == 40
    logged = record.post_evaluation
    assert 0.0 <= logged["reached_percent"] <= 100.0 and len(logged["distances_m"]) == 2304

    again = run_farsa(BASE + QUICK + [f"hydra.run.dir={run_dir}"], cwd=tmp_path)
    assert again.returncode == 2 and "already holds a run" in again.stderr

    test_dir = tmp_path / "test"
    tested = run_farsa(BASE + ["action=test", f"test.run={run_dir}", f"hydra.run.dir={test_dir}"], cwd=tmp_path)
    assert tested.returncode == 0, tested.stderr[-2000:]
    assert f"reached_percent {logged['reached_percent']:.4g}" in tested.stdout  # same individual, same targets
    assert RunRecord(test_dir).post_evaluation["reached_percent"] == logged["reached_percent"]


def test_action_test_without_a_run_is_a_clear_error(tmp_path):
    result = run_farsa(BASE + ["action=test", f"test.run={tmp_path / 'nothing'}"], cwd=tmp_path)
    assert result.returncode == 2 and "no run log at" in result.stderr


def test_resume_of_a_dir_that_does_not_exist_is_a_clear_error(tmp_path):
    result = run_farsa(BASE + ["resume=true", f"hydra.run.dir={tmp_path / 'gone'}"], cwd=tmp_path)
    assert result.returncode == 2 and "nothing to resume at" in result.stderr
    assert not (tmp_path / "gone").exists()


def test_progress_line_has_generation_fitness_rate_and_eta(tmp_path):
    result = run_farsa(BASE + QUICK + [f"hydra.run.dir={tmp_path / 'r'}"], cwd=tmp_path)
    line = next(l for l in result.stdout.splitlines() if "gen 2/2" in l)
    for part in ("best", "mean", "eval/s", "ETA"):
        assert part in line
    assert (tmp_path / "r" / "farsa.log").read_text().count("gen 2/2") == 1


def test_device_entries_are_checked_when_the_config_is_composed():
    import farsa
    from farsa.errors import ConfigKeyError

    with pytest.raises(ConfigKeyError, match=r"unknown key 'sensors\[0\].pont' for sensor 'relative_position' \(did you mean 'point'\?\)"):
        farsa.compose(BASE + ["+task.encodings.unsteady.sensors.0.pont=target"])  # before any world is built
