"""The reach-grasp-lift task of paper section 5, and the physics it stands on."""

import json
import pathlib

import mujoco
import numpy as np
import pytest
from conftest import run_farsa

import farsa
from farsa.components.tasks.reach_grasp import COMPONENTS, fitness_components
from farsa.runread import RunRecord

HOLD_5_S = "task.hold_steps=100"  # 5 s without the table: creep only shows after a few seconds
# the arm before 24 December: servos without the iCub's torque limits (the fixtures' genomes evolved on it)
OLD_ARM = ["~task.actuators.0.torque_limits", "~task.actuators.1.torque_limits"]


@pytest.fixture(scope="module")
def grasp_experiment():
    return farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp", HOLD_5_S]))


def placements(task) -> np.ndarray:
    """20 balls: each area's centre and its four corners 2 cm out."""
    corners = [(0, 0)] + [(sx * 0.02, sy * 0.02) for sx in (-1, 1) for sy in (-1, 1)]
    return np.array([[x + dx, y + dy, task.cfg.table_top + task.cfg.ball_radius] for x, y in task.cfg.areas
                     for dx, dy in corners])


def scripted_controller(experiment, balls):
    return experiment.task.scripted_controller({"ball": balls}, experiment.actuators)


def scripted_grasp(experiment, balls):
    return experiment.evaluate(None, {"ball": balls}, controller=scripted_controller(experiment, balls))


def test_scripted_grasp_lifts_ball(grasp_experiment):
    balls = placements(grasp_experiment.task)
    _, per_trial, details = scripted_grasp(grasp_experiment, balls)
    held_above_start = details["o_z"][0] > 0.05  # 5 s after the table went, still lifted
    assert held_above_start.all(), f"dropped at {balls[~held_above_start]}"
    assert details["success"][0].all()
    assert (details["Q"][0] == 1).all() and (details["G"][0] == 1).all()
    assert (per_trial[0] > 1.8).all()


def test_the_springing_arm_genome_holds_balls_the_table_leaves_at_once_but_none_it_lowers_first():
    """The pilot's seed 4 at 500 (the arm before its torque limits, as its run recorded it): its
    arm, wound up against the table, throws area 1's balls into the palm when the table vanishes.
    The post-evaluation's fourth figure, the same balls with the table lowered first, holds none."""
    from farsa.runs.post_evaluate import select_and_post_evaluate

    record = RunRecord(pathlib.Path(__file__).resolve().parents[1] / "outputs" / "long-runs" / "reach_grasp-pilot-seed4")
    report, _, experiment = select_and_post_evaluate(farsa.compose(["+robot=icub", "+task=reach_grasp"]), record, threads=1,
                                                     genome="result", task={"post_evaluation_trials": 12})
    assert not experiment.actuators[1].cfg.torque_limits  # the old arm
    assert report["success_rate"] == report["lifted_rate"] == 0.25 and report["held_lowered_rate"] == 0.0
    assert [row["success %"] for row in report["by_area"]] == [0.0, 100.0, 0.0, 0.0]


def test_a_post_evaluations_fitness_counts_the_first_pass_of_its_balls_only():
    experiment = farsa.compile(farsa.compose(SHORT_RUN[:6]))
    genome = np.random.default_rng(3).uniform(-1, 1, experiment.num_parameters)
    drawn = experiment.task.post_evaluation_trials()
    first = {k: v[:8] for k, v in drawn.items()}
    fitness, _, _ = experiment.evaluate(genome, first)
    assert experiment.post_evaluate(genome)["fitness"] == pytest.approx(float(fitness[0]), rel=1e-12)
    # each trial carries its pass: an evaluator that splits the trials (Ray's) keeps them apart
    _, _, second = experiment.evaluate(genome, {k: v[8:] for k, v in drawn.items()})
    assert (second["retest"][0] == 1).all()
    # one pass only (post_evaluation_lowering_steps=0): the paper's figures, no fourth
    single = farsa.compile(farsa.compose(SHORT_RUN[:6] + ["task.post_evaluation_lowering_steps=0"]))
    assert "held_lowered_rate" not in single.post_evaluate(genome) and len(single.task.post_evaluation_trials()["ball"]) == 8


def test_a_table_lowered_first_then_gone_still_leaves_the_scripted_grasp_holding():
    """task.table_lowering_steps=20: the table sinks 1 cm a step for 1 s, then goes; a ball held
    in the hand stays held (the pilot's genomes, whose arms spring when the table goes at once,
    hold none this way: docs/studies/massera2014.md)."""
    experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp", HOLD_5_S, "task.table_lowering_steps=20"]))
    task, balls = experiment.task, placements(experiment.task)
    table = []
    observe = lambda step, sim, inputs, outputs: table.append(sim.mocap_pos[0, task.table_mocap, 2])
    _, _, details = experiment.evaluate(None, {"ball": balls}, controller=scripted_controller(experiment, balls),
                                        observer=observe)
    top = task.table_pos[2]
    np.testing.assert_allclose(np.array(table)[[task.steps - 1, task.steps, task.steps + 19]] - top,
                               [0.0, -0.01, -0.2], atol=1e-12)  # (the observer sees a step's change at the next)
    assert table[task.steps + 20] < top - 10
    assert details["success"][0].all() and (details["o_z"][0] > 0.05).all()


@pytest.mark.slow
def test_scripted_grasp_holds_down_to_3_substeps_but_not_2():
    """engine.substeps=6 (8.3 ms, the bench's cheaper physics) and 3 (16.7 ms) hold all 20 placements; 2
    (25 ms) drops them. (On the arm without the iCub's torque limits, 5 substeps already dropped 4.)"""
    held = {}
    for substeps in (6, 3, 2):
        experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp", HOLD_5_S, f"engine.substeps={substeps}"]))
        _, _, details = scripted_grasp(experiment, placements(experiment.task))
        held[substeps] = int(((details["o_z"][0] > 0.05) & details["success"][0].astype(bool)).sum())
    assert held[6] == 20 and held[3] == 20 and held[2] < 20, held


def test_15_sensors_10_actuators_and_the_frozen_reflex(grasp_experiment):
    graph = grasp_experiment.describe()
    layers = {layer["layer"]: layer for layer in graph["network"]["layers"]}
    assert layers["sensors"]["size"] == 15 and layers["motors"]["size"] == 10
    assert layers["hidden"] == {"layer": "hidden", "size": 7, "neuron": "leaky_integrator"}
    assert graph["network"]["circuits"][0]["frozen_weights"] == 4 and graph["network"]["circuits"][0]["frozen_biases"] == 2
    assert grasp_experiment.num_parameters == 15 * 7 + 7 + 7 + 7 * 10 + 10  # 199, see docs/studies/massera2014.md


def test_frozen_weights_are_unchanged_after_3_generations():
    experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp", "task.trial_steps=20",
                                              "task.hold_steps=2", "algorithm.generations=3"]))
    result = experiment.evolve(post_evaluate=False)
    network, circuit = experiment.network, experiment.network.circuits[0]
    np.testing.assert_array_equal(circuit["weights"], [[0.0, -8.0], [8.0, 0.0]])
    np.testing.assert_array_equal(circuit["biases"], [-4.0, 4.0])
    network.load(result["best_params"], 1)
    inputs = np.random.default_rng(0).random((1, network.n_in))
    neck = network.step(inputs)[0, circuit["outputs"]]
    expected = 1 / (1 + np.exp(-(inputs[0, circuit["inputs"]] @ circuit["weights"] + circuit["biases"])))
    np.testing.assert_allclose(neck, expected)


def test_neck_reflex_centres_the_ball_in_the_image():
    experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp", "task.trial_steps=60", "task.hold_steps=0"]))
    seen = []
    step = experiment.network.step
    experiment.network.step = lambda x: (seen.append(x[:, -2:].copy()), step(x))[1]
    # all evolved weights 0 and motor biases such that the arm is held near its start (0.5 = mid-range)
    balls = experiment.task.ball_positions(np.random.default_rng(1), 4)
    experiment.evaluate(np.zeros((1, experiment.num_parameters)), {"ball": balls})
    start, end = np.abs(seen[0] - 0.5), np.abs(seen[-1] - 0.5)
    assert end[:, 0].max() < 0.05 < start[:, 0].max()  # horizontally centred


def _by_hand(distance, palm, extension, digits, o_z):
    """Eqs. 6-11 written out step by step, as printed."""
    steps = len(palm)
    contact_steps = [s + 1 for s in range(steps) if palm[s]]
    n0 = contact_steps[0] if contact_steps else steps
    nc = contact_steps[4] if len(contact_steps) >= 5 else steps
    D = np.exp(-5 * distance)
    T = min(len(contact_steps) / 10, 1)
    O = sum(extension[s - 1] for s in range(1, n0 + 1)) / n0
    C = sum(1 - extension[s - 1] for s in range(nc, steps + 1)) / (steps - nc) if nc != steps else 0.0
    Q = min(max(digits) / 4, 1)
    G = 0.0 if o_z <= -0.1 else 1.0 if o_z >= 0.1 else 0.5 + (o_z + 0.1) / 0.2 * 0.5
    return {"D": D, "T": T, "O": O, "C": C, "Q": Q, "G": G}


def test_each_fitness_component_matches_a_hand_computed_value(grasp_experiment):
    task = grasp_experiment.task
    balls = np.array([[-0.25, 0.0, task.cfg.table_top + task.cfg.ball_radius], [-0.30, 0.10, task.cfg.table_top + task.cfg.ball_radius]])
    _, per_trial, details = scripted_grasp(grasp_experiment, balls)
    recorded = (task.distance, task.palm_contact, task.extension_steps, task.digits_touching)  # the last trajectory
    for i in range(2):
        expected = _by_hand(recorded[0][i], recorded[1][i], recorded[2][i], recorded[3][i], details["o_z"][0, i])
        for key, value in expected.items():
            assert details[key][0, i] == pytest.approx(value, abs=1e-9), key
        total = 0.3 * expected["D"] + 0.2 * expected["T"] + 0.2 * expected["O"] * expected["C"] + 0.3 * expected["Q"] + expected["G"]
        assert per_trial[0, i] == pytest.approx(total)
    # a trial with no contact at all: C = 0, O averages over all 300 steps, the ball dropped
    rng = np.random.default_rng(0)
    extension = rng.random((1, 300))
    none = fitness_components(np.array([0.2]), np.zeros((1, 300), bool), extension, np.zeros((1, 300), int), np.array([-0.5]))
    assert none["C"][0] == 0 and none["G"][0] == 0 and none["T"][0] == 0
    assert none["O"][0] == pytest.approx(extension.mean())


def test_curriculum_raises_the_trial_count_with_success():
    experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp"]))
    task = experiment.task
    curriculum = task.initial_curriculum()
    assert curriculum == {"trials": 4, "curriculum_level": 0}
    curriculum = task.next_curriculum(curriculum, None, None, {"success": np.array([[1, 0, 0, 0], [1, 1, 0, 0]], float)})  # 50 %: up
    assert curriculum["trials"] == 8
    curriculum = task.next_curriculum(curriculum, None, None, {"success": np.array([[1, 1, 1, 1, 0, 0, 0, 0]], float)})  # < 60 %
    assert curriculum == {"trials": 8, "curriculum_level": 1}
    assert len(experiment.training_trials(np.random.default_rng(0), curriculum)["ball"]) == 8
    for _ in range(10):
        curriculum = task.next_curriculum(curriculum, None, None, {"success": np.ones((1, curriculum["trials"]))})
    assert curriculum == {"trials": 28, "curriculum_level": 6}


def test_the_main_job_composes_with_farsas_ga_and_50_ms_steps():
    cfg = farsa.compose(["+robot=icub", "+task=reach_grasp"])
    assert cfg.task.control_hz == 20.0 and cfg.task.trial_steps == 300  # 15 s
    ga = cfg.algorithm
    assert (ga.name, ga.generations, ga.parents) == ("steady_state", 2000, 20)
    assert ga.average_parent_fitness and (ga.initial_mutation_rate, ga.mutation_decay, ga.mutation_rate) == (0.5, 0.01, 0.05)
    experiment = farsa.compile(cfg)
    assert experiment.control_dt == pytest.approx(0.05) and experiment.engine.substeps == 10


def test_two_generation_run_writes_a_valid_log(tmp_path):
    run_dir = tmp_path / "run"
    result = run_farsa(["+robot=icub", "+task=reach_grasp", "algorithm.generations=2", "task.trial_steps=30",
                        "task.post_evaluation_trials=8", f"hydra.run.dir={run_dir}"], cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-2000:]
    record = RunRecord(run_dir)
    assert record.generations["trials"].tolist() == [4, 4]
    assert record.generations["mutation_rate"].tolist() == [0.5, 0.49]  # FARSA's schedule, as bred with
    assert record.messages["/farsa/selection"][-1]["trials"] == 28
    best = record.messages["/farsa/best"][-1]
    assert len(best["genome"]) == 199
    for key in ("D", "T", "O", "C", "Q", "G", "success"):
        assert len(best["trials"][key]) == 4
    assert 0.0 <= record.post_evaluation["success_rate"] <= 1.0 and record.post_evaluation["trials"] == 8


def test_a_lost_ball_ends_its_trial_and_other_trials_score_as_before():
    runs = {}
    for end in ("true", "false"):
        experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp", f"task.end_lost_trials={end}"]))
        params = np.random.default_rng(3).uniform(-5, 5, (24, experiment.num_parameters))
        result = experiment.evaluate(params, experiment.training_trials(np.random.default_rng(5)))
        runs[end] = result.per_trial, result.details, result.steps_run
    (ended, ended_details, ended_steps), (full, full_details, full_steps) = runs["true"], runs["false"]
    lost = ended_details["lost"] > 0
    assert 3 <= lost.sum() < lost.size and ended_steps < full_steps  # random arms knock balls off the table
    np.testing.assert_array_equal(ended[~lost], full[~lost])  # a trial that keeps its ball: bit for bit
    assert (ended_details["G"][lost] == 0).all() and (ended_details["success"][lost] == 0).all()
    # a lost ball almost always ends far from the hand in a full trial too; the exception the early end
    # forgoes (1 of 10 here): a ball wedged below the table's top beside the hand, near it at the last step
    far = full_details["D"][lost] < 0.05
    assert (full_details["G"][lost] == 0).all() and far.mean() >= 0.8
    assert np.abs(ended[lost][far] - full[lost][far]).max() < 0.02  # the frozen terms: what a full trial gives


def test_the_report_gives_each_areas_success_and_only_areas_with_trials(grasp_experiment):
    task = grasp_experiment.task
    success = np.array([1, 0, 0, 1, 1, 0], float)  # trial i is in area i % 4
    others = list(COMPONENTS) + ["lifted", "braced", "palm_x", "palm_y", "palm_z", "touch_fingers", "touch_palm", "touch_arm",
                                 "touch_body"]
    details = {"success": success} | {k: np.zeros(6) for k in others}
    assert task.report(details)["success_percent_by_area"] == {"area_0": 100.0, "area_1": 0.0, "area_2": 0.0, "area_3": 100.0}
    few = {k: v[:2] for k, v in details.items()}
    assert task.report(few)["success_percent_by_area"] == {"area_0": 100.0, "area_1": 0.0}
    unstable = details | {f"palm_{axis}": np.where(np.arange(6) % 4 == 1, np.nan, 0.1) for axis in "xyz"}
    report = task.report(unstable)  # area 1's trials all went unstable: no palm there, the spread from the rest
    assert report["by_area"][1]["palm x cm"] is None and report["by_area"][0]["palm x cm"] == 10.0
    assert report["palm_spread_cm"] == 0.0


PINCH = json.loads((pathlib.Path(__file__).parent / "data" / "pinch_genome.json").read_text())


def test_the_pinched_ball_sits_clear_of_the_real_forearm():
    """Where the pinch genome wedged the ball, the fitted capsule touches it; the mesh's hull is 4.6 mm away."""
    gap = {}
    for overrides, geom in ((["robot.hull_links=[]"], "icub/r_forearm_capsule"), ([], "icub/r_forearm_hull")):
        experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp"] + overrides))
        model = experiment.model
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        forearm, ball = data.body("icub/r_forearm"), experiment.task.ball_qpos
        data.qpos[ball:ball + 3] = forearm.xpos + forearm.xmat.reshape(3, 3) @ PINCH["ball_in_forearm_frame"]
        mujoco.mj_forward(model, data)
        gap[geom] = mujoco.mj_geomDistance(model, data, model.geom("ball").id, model.geom(geom).id, 0.1, None)
    assert gap["icub/r_forearm_capsule"] < 0 < 0.003 < gap["icub/r_forearm_hull"], gap


@pytest.mark.parametrize("model, holds", [([], False), (["robot.hull_links=[]", "task.ball_friction=[1.5,0.02,0.0001]"] + OLD_ARM, True)],
                         ids=["fixed model", "capsule forearm, ball at 1.5"])
def test_the_pinch_genome_holds_no_ball_on_the_fixed_model(model, holds):
    """The genome that scored 26 % by pinching the ball against the forearm holds none now (it held every
    near ball on the old shapes and friction, the contrast that shows the test can fail)."""
    experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp"] + model))
    balls = experiment.task.ball_positions(np.random.default_rng(7), 8)
    _, _, details = experiment.evaluate(np.asarray(PINCH["genome"])[None], {"ball": balls})
    near = experiment.task.area_of_trial(8) == 0
    if holds:
        assert details["success"][0, near].all() and (details["touch_arm"][0, near] == 1).all()
    else:
        assert not details["success"][0].any() and (details["o_z"][0, near] < -0.1).all()


BRACED = json.loads((pathlib.Path(__file__).parent / "data" / "braced_genome.json").read_text())


def test_a_ball_pressed_against_the_robots_hips_is_braced_not_held():
    """The pilot's seed 4 at generation 150 presses area 0's balls against the iCub's root link with the
    palm: up and in the hand 5 s after the table went, but braced, so no success of any kind; its real
    grasps in area 1 still count (on the arm it evolved on: the rule, not the model, is tested here)."""
    experiment = farsa.compile(farsa.compose(["+experiment=icub_reach_grasp"] + OLD_ARM))
    balls = np.array(BRACED["braced_balls"] + BRACED["held_balls"])
    trials = {"ball": balls, "hold_steps": np.full(len(balls), 100)}
    _, _, details = experiment.evaluate(np.asarray(BRACED["genome"])[None], trials)
    braced = np.arange(len(balls)) < len(BRACED["braced_balls"])
    assert (details["braced_long"][0, braced] == 1).all()  # what the old rule counted as held: up, palm or fingers on it
    for rate in ("success", "held_long", "lifted"):
        assert not details[rate][0, braced].any(), rate
    assert (details["held_long"][0, ~braced] == 1).all() and not details["braced_long"][0, ~braced].any()
    report = experiment.task.report({k: v[0] for k, v in details.items()})
    assert report["by_area"][0]["braced 5 s %"] > 0 and "braced %" in report["by_area"][0]


TRAP = json.loads((pathlib.Path(__file__).parent / "data" / "upper_arm_trap_genome.json").read_text())


@pytest.mark.parametrize("arm_body, held", [("r_shoulder_1", True), ("r_forearm", False)], ids=["old rule", "default"])
def test_a_ball_the_thumb_holds_against_the_upper_arm_is_braced_not_held(arm_body, held):
    """The torque pilot's seed 5 at generation 50 holds area 3's balls between the thumb and the upper
    arm, 3 cm below their start, for 5 s: held while the whole arm counted as the hand's, braced now that
    only the forearm, wrist and hand do (task.arm_body)."""
    experiment = farsa.compile(farsa.compose(["+experiment=icub_reach_grasp", f"task.arm_body={arm_body}"]))
    balls = np.array(TRAP["trapped_balls"])
    _, _, details = experiment.evaluate(np.asarray(TRAP["genome"])[None], {"ball": balls, "hold_steps": np.full(len(balls), 100)})
    assert (details["o_z"][0] < -0.02).all() and (details["o_z"][0] > -0.05).all()  # up, below its start
    assert (details["held_long"][0] == held).all() and (details["success"][0] == held).all()
    assert (details["braced_long"][0] == (not held)).all() and not details["lifted"][0].any()
    assert (details["touch_body" if not held else "touch_arm"][0] == 1).all()  # the upper arm: outside the hand's side


def test_post_evaluation_reports_the_long_hold_the_lift_and_each_area():
    experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp", "task.post_evaluation_trials=8",
                                              "task.trial_steps=200"]))
    balls = placements(experiment.task)[[0, 5, 10, 15]]  # each area's centre
    drawn = experiment.task.post_evaluation_trials()
    assert drawn["hold_steps"].tolist() == [100] * 16  # 5 s at 20 Hz
    # the same 8 balls twice: the table goes at once, then it is lowered for 20 steps first
    assert drawn["lowering_steps"].tolist() == [0] * 8 + [20] * 8 and (drawn["ball"][:8] == drawn["ball"][8:]).all()
    assert drawn["retest"].tolist() == [0] * 8 + [1] * 8
    trials = {"ball": np.tile(balls, (2, 1)), "hold_steps": np.full(8, 100), "lowering_steps": np.repeat([0, 20], 4),
              "retest": np.repeat([0, 1], 4)}
    _, _, details = experiment.evaluate(None, trials, controller=scripted_controller(experiment, trials["ball"]))
    report = experiment.task.report({k: v[0] for k, v in details.items()})
    assert report["trials"] == 4  # the first pass: the paper's figures
    assert report["success_rate"] == report["held_long_rate"] == report["lifted_rate"] == report["held_lowered_rate"] == 1.0
    assert report["long_hold_s"] == 5.0 and report["lowering_s"] == 1.0
    assert list(report).index("held_lowered_rate") == list(report).index("lifted_rate") + 1
    rows = report["by_area"]
    assert [r["area"] for r in rows] == [0, 1, 2, 3] and all(r["fingers touch %"] == 100.0 for r in rows)
    assert all(r["arm touch %"] == 0.0 and r["held lowered %"] == 100.0 for r in rows)
    scripted = scripted_controller(experiment, balls)
    # the scripted grasp goes to each ball: the palms' ends lie as far apart as the areas' centres
    areas = np.asarray(experiment.task.cfg.areas)
    assert report["palm_spread_cm"] == pytest.approx(100 * np.max(np.linalg.norm(areas[:, None] - areas[None], axis=2)), abs=2.0)
    # without the long hold (training trials) the figures are the paper's alone
    _, _, short = experiment.evaluate(None, {"ball": balls}, controller=scripted)
    assert "held_long" not in short and "held_long_rate" not in experiment.task.report({k: v[0] for k, v in short.items()})


SHORT_RUN = ["+robot=icub", "+task=reach_grasp", "task.trial_steps=30", "task.hold_steps=2", "task.post_evaluation_trials=8",
             "algorithm=cmaes", "algorithm.population=4", "engine.threads=1"]


@pytest.fixture(scope="module")
def short_grasp_run(tmp_path_factory):
    """A one-generation grasp run, evolved on one thread."""
    where = tmp_path_factory.mktemp("short_grasp")
    done = run_farsa(SHORT_RUN + ["algorithm.generations=1", f"hydra.run.dir={where / 'run'}"], cwd=where)
    assert done.returncode == 0, done.stderr[-2000:]
    return where / "run"


def test_action_test_prints_both_success_figures_and_the_table_by_area(short_grasp_run, tmp_path):
    tested = run_farsa(SHORT_RUN + ["action=test", f"test.run={short_grasp_run}", f"hydra.run.dir={tmp_path / 'test'}"],
                       cwd=tmp_path)
    assert tested.returncode == 0, tested.stderr[-2000:]
    out = tested.stdout
    assert "success_rate" in out and "held_long_rate" in out and "long_hold_s 5" in out and "lifted_rate" in out
    head = next(line for line in out.splitlines() if "success %" in line).split()
    assert head[:6] == ["area", "trials", "success", "%", "held_long", "%"]
    assert len([line for line in out.splitlines() if line.split()[:1] in (["0"], ["1"], ["2"], ["3"])]) == 4


def _off_main_thread_share(work) -> float:
    """The share of work()'s CPU time spent on threads other than this one."""
    import time

    process, main = time.process_time(), time.thread_time()
    work()
    process, main = time.process_time() - process, time.thread_time() - main
    return (process - main) / process


def test_a_re_test_runs_its_batch_on_the_threads_given_not_the_runs(short_grasp_run):
    from farsa.runs.post_evaluate import select_and_post_evaluate

    record = RunRecord(short_grasp_run)
    assert record.config.engine.threads == 1
    cfg = farsa.compose(SHORT_RUN[:2])
    built = {}

    def test_on(threads):
        return lambda: built.update(zip(("report", "picked", "experiment"), select_and_post_evaluate(cfg, record, threads=threads)))

    assert _off_main_thread_share(test_on(1)) < 0.05  # one thread: it all runs here
    assert built["experiment"].engine.threads == 1
    assert _off_main_thread_share(test_on(2)) > 0.2  # two: the physics is shared with a second thread
    assert built["experiment"].engine.threads == 2


def test_test_task_changes_the_runs_task_for_the_test_and_a_misspelt_setting_is_named(short_grasp_run):
    """action=test's test.task: the same individual on a stricter test (the table lowered first);
    a setting the task lacks is refused by name, with the task's settings listed."""
    from farsa.errors import FarsaError
    from farsa.runs.post_evaluate import select_and_post_evaluate

    record, cfg = RunRecord(short_grasp_run), farsa.compose(SHORT_RUN[:2])
    assert record.config.task.table_lowering_steps == 0
    report, _, experiment = select_and_post_evaluate(cfg, record, threads=1, genome="result", task={"table_lowering_steps": 5})
    assert experiment.task.cfg.table_lowering_steps == 5 and report["trials"] == 8
    with pytest.raises(FarsaError, match=r"test.task: the task reach_grasp has no setting table_lowerin_steps \(its settings: .*table_lowering_steps"):
        select_and_post_evaluate(cfg, record, threads=1, genome="result", task={"table_lowerin_steps": 5})
