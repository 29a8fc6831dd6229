"""The wheeled robots: their drive, sensors, the kinematic2d engine, and the example tasks."""

import numpy as np
import pytest
from omegaconf import open_dict

import farsa
from farsa.errors import ConfigKeyError, FarsaError, MissingPartsError

from conftest import ROOT, run_farsa

# the GA the wheeled figures of docs/studies/wheeled.md were measured with: FARSA's schedule spends its
# first 45 generations near a random search, longer than these short runs
EARLIER_GA = ["algorithm.average_parent_fitness=false", "algorithm.initial_mutation_rate=0.05"]
EXAMPLES = {
    "khepera": ["+robot=khepera", "+task=discrimination"],
    "epuck": ["+robot=epuck", "+task=obstacle_avoidance"],
    "marxbot": ["+robot=marxbot", "+task=aggregation"],
}


def experiment(robot, *overrides, quiet=True, extra_sensors=()):
    """The robot's example task in a 3 m arena, noise off (for exact readings) if quiet."""
    cfg = farsa.compose(EXAMPLES[robot] + ["task.trials=1", "task.arena_side=3"] + list(overrides))
    with open_dict(cfg):
        if quiet:
            for sensor in cfg.task.sensors:
                sensor.noise = {"kind": "none", "amount": 0.0}
        cfg.task.sensors = list(cfg.task.sensors) + list(extra_sensors)
    return farsa.compile(cfg)


def place(exp, robots, props=None):
    """Trials with the robots at (x, y, yaw) and the props at (x, y) (default: far away)."""
    trials = exp.training_trials(np.random.default_rng(0))
    trials["robots"] = np.array([robots], dtype=float)
    trials["props"] = np.array([props if props is not None else [[1.3, 1.3 - 0.2 * i] for i in range(trials["props"].shape[1])]],
                               dtype=float).reshape(1, -1, 2)
    return trials


def drive(exp, trials, wheels, others=0.5, steps=None):
    """Run with constant wheel commands ([0, 1] each, per robot); returns the sensor rows of every step."""
    seen = []

    def controller(step, inputs, sim):
        seen.append(inputs.copy())
        out = np.full((len(inputs), exp.network.n_out), others)
        out[:, :2] = wheels
        return out

    if steps is not None:
        exp.task.trial_steps = steps
    exp.evaluate(None, trials, controller=controller)
    return np.array(seen)


def pose(exp, robot=0):
    adr = exp.task.root_adr[robot]
    q = exp.simulation.qpos[0]
    return q[adr], q[adr + 1], np.degrees(2 * np.arctan2(q[adr + 6], q[adr + 3]))


def columns(exp, sensor_name):
    """The input columns of the first sensor with this name."""
    for sensor, sl in zip(exp.sensors, exp.rollout.sensor_slices):
        if sensor.name == sensor_name:
            return sl
    raise KeyError(sensor_name)


@pytest.mark.parametrize("robot", EXAMPLES)
@pytest.mark.parametrize("engine", ["dynamic", "kinematic2d"])
def test_each_robot_drives_straight_at_the_commanded_speed(robot, engine):
    exp = experiment(robot, f"engine={engine}", "task.duration_s=2")
    start = [[-1.0, -1.0 + 0.5 * i, 0.0] for i in range(exp.robot_count)]  # side by side, heading +x
    drive(exp, place(exp, start), [1.0, 1.0])
    speed = exp.actuators[0].cfg.max_speed
    for r in range(exp.robot_count):
        x, y, yaw = pose(exp, r)
        # 2 s at top speed; MuJoCo's wheels take a few tens of ms to spin up and sink 0.1 mm
        assert x - start[r][0] == pytest.approx(2.0 * speed, rel=0.03)
        assert abs(y - start[r][1]) < 1e-3 and abs(yaw) < 1.0


def test_ir_rises_as_the_robot_nears_a_wall():
    for engine in ("dynamic", "kinematic2d"):
        exp = experiment("khepera", f"engine={engine}", "task.arena_side=0.6")
        # 10 cm from the east wall, facing it, creeping at 10 % of top speed
        seen = drive(exp, place(exp, [[0.3 - 0.035 - 0.1, 0.0, 0.0]]), [0.55, 0.55], steps=120)
        front = seen[:, 0, columns(exp, "infrared")][:, [2, 3]].max(axis=1)  # ir2, ir3 look ahead
        assert front[0] == 0.0  # 10 cm: out of the 5 cm range
        assert front.max() > 0.9  # touching: saturated
        assert np.all(np.diff(front) >= -1e-6), engine  # never falls while it closes in
        rear = seen[:, 0, columns(exp, "infrared")][:, [6, 7]]
        assert rear.max() == 0.0


def test_ir_response_curve_has_range_and_saturation():
    from farsa.components.sensors.infrared import response

    d = np.array([-1.0, 0.0, 0.004, 0.005, 0.01, 0.02, 0.04, 0.05, 0.2])
    a = response(d, 0.05, 0.005, 0.005)
    assert a[0] == 0.0 and a[1] == a[2] == a[3] == 1.0
    assert 1.0 > a[4] > a[5] > a[6] > a[7] == 0.0 and a[8] == 0.0


def test_noise_is_bounded_reproducible_and_varies():
    exp = experiment("khepera", quiet=False, *["task.duration_s=1"])
    trials = place(exp, [[0.0, 0.0, 0.0]])  # nothing within range: a clean reading is 0
    first = drive(exp, trials, [0.5, 0.5])[:, 0, columns(exp, "infrared")]
    again = drive(exp, trials, [0.5, 0.5])[:, 0, columns(exp, "infrared")]
    amount = exp.sensors[0].noise.amount
    assert np.array_equal(first, again)
    # uniform in [-amount, amount], clipped at 0: half the readings stay 0, the rest all differ
    assert first.max() <= amount and first.max() > 0.5 * amount
    assert 0.3 < np.mean(first > 0) < 0.7
    assert len(np.unique(first[first > 0])) == np.count_nonzero(first)


@pytest.mark.parametrize("engine", ["kinematic2d", "dynamic"])
def test_noise_is_the_same_whatever_else_the_batch_holds(engine):
    """Noise is keyed by the simulation's start state, step and channel: not by its place in the batch."""
    exp = farsa.compile(farsa.compose(EXAMPLES["khepera"] + ["task.trials=3", "task.duration_s=2", f"engine={engine}"]))
    assert exp.sensors[0].noise.enabled
    trials = exp.training_trials(np.random.default_rng(1))
    params = np.random.default_rng(0).uniform(-5, 5, (4, exp.num_parameters))

    def readings(genomes):
        seen = []
        exp.evaluate(genomes, trials, observer=lambda step, sim, inputs, outputs: seen.append(inputs.copy()))
        return np.array(seen[1:]).reshape(len(seen) - 1, len(genomes), 3, -1)  # (step, individual, trial, value)

    together, alone = readings(params), readings(params[2:3])
    np.testing.assert_array_equal(together[:, 2], alone[:, 0])
    assert not np.array_equal(together[:, 2, 0], together[:, 2, 1])  # each trial its own noise


def test_camera_sees_a_coloured_object_in_the_right_sector():
    camera = {"name": "linear_camera", "sectors": 8, "fov": 56.0, "range": 1.0}
    for engine in ("dynamic", "kinematic2d"):
        exp = experiment("epuck", f"engine={engine}", extra_sensors=[camera])
        width = 56.0 / 8
        for sector in (0, 2, 5, 7):
            bearing = np.radians(28.0 - width * (sector + 0.5))  # the sector's centre, 0 at the left
            eye = np.array([0.0375, 0.0])  # the camera site, at the robot's front
            target = eye + 0.9 * np.array([np.cos(bearing), np.sin(bearing)])  # 2.5 deg wide: inside one 7 deg sector
            props = [target] + [[1.3, 1.3 - 0.2 * i] for i in range(3)]
            seen = drive(exp, place(exp, [[0.0, 0.0, 0.0]], props), [0.5, 0.5], steps=2)
            image = seen[0, 0, columns(exp, "linear_camera")].reshape(8, 3)
            rgba = exp.task.cfg.obstacle_rgba
            np.testing.assert_allclose(image[sector], rgba[:3], atol=1e-6, err_msg=engine)
            assert np.all(np.delete(image, sector, axis=0) == 0.0), (engine, sector, image)


def test_two_robots_see_each_other():
    for engine in ("dynamic", "kinematic2d"):
        exp = experiment("marxbot", f"engine={engine}", "task.robots=2", "task.nest_radius=0")
        # facing each other, 25 cm apart (bodies 8 cm apart: within the 10 cm IR range)
        seen = drive(exp, place(exp, [[-0.125, 0.0, 0.0], [0.125, 0.0, 180.0 * np.pi / 180]]), [0.5, 0.5], others=1.0,
                     steps=3)
        last = seen[-1]  # LEDs and signals were set by the step before
        for robot in (0, 1):
            image = last[robot, columns(exp, "linear_camera")].reshape(8, 3)
            # 0 deg ahead lies between sectors 3 and 4 of the 360 deg camera; the LEDs are red
            assert image[3, 0] == 1.0 and image[4, 0] == 1.0 and image[[0, 1, 2, 5, 6, 7]].max() == 0.0, (engine, image)
            ir = last[robot, columns(exp, "infrared")]
            assert ir[0] > 0.0 and ir[6] == 0.0  # ir0 straight ahead sees the other; ir12 behind sees nothing
            signal = last[robot, columns(exp, "signal_receiver")]
            assert signal[0] > 0.8 and signal[1:].max() == 0.0  # sector 0 is ahead


def test_light_sensors_face_the_lamp_and_brighten_as_it_nears():
    light = {"name": "light", "sites": ["ir0", "ir1", "ir2", "ir3", "ir4", "ir5", "ir6", "ir7"], "half_distance": 0.3}
    readings = []
    for x in (-1.0, -0.5, 0.0):  # the Khepera faces +x, toward a lamp at (0.5, 0)
        exp = experiment("khepera", "task.lamps=[[0.5, 0.0, 0.05]]", extra_sensors=[light])
        seen = drive(exp, place(exp, [[x, 0.0, 0.0]]), [0.5, 0.5], steps=1)
        readings.append(seen[0, 0, columns(exp, "light")])
    front, back = [exp.sensors[-1].labels.index(s) for s in ("ir2", "ir7")]  # ir2: front left, ir7: back left
    assert readings[0][front] < readings[1][front] < readings[2][front]
    assert all(r[back] == 0.0 for r in readings)  # it faces away from the lamp
    with pytest.raises(FarsaError, match="no lamps"):
        experiment("khepera", extra_sensors=[light])


def test_heterogeneous_robots_each_have_their_own_network():
    clones = experiment("marxbot", "task.robots=2")
    mixed = experiment("marxbot", "task.robots=2", "task.heterogeneous=true")
    assert mixed.num_parameters == 2 * clones.num_parameters
    trials = place(mixed, [[-0.5, 0.0, 0.0], [0.5, 0.0, np.pi]])
    k = clones.num_parameters
    one = np.random.default_rng(4).uniform(-5, 5, k)
    other = np.random.default_rng(5).uniform(-5, 5, k)
    both_same = mixed.evaluate(np.concatenate([one, one])[None], trials)[0]
    assert both_same == pytest.approx(clones.evaluate(one[None], trials)[0], abs=1e-12)  # two copies of one = clones
    # robot r's motors come from network r: on the first step (same sensors), changing robot 1's
    # network changes robot 1's commands only
    first = {}

    def first_commands(step, engine, inputs, outputs):
        if step == 0:
            first["outputs"] = outputs.copy()

    commands = []
    for genome in (np.concatenate([one, other]), np.concatenate([one, one])):
        mixed.evaluate(genome[None], trials, observer=first_commands)
        commands.append(first["outputs"])
    assert np.array_equal(commands[0][0], commands[1][0]) and not np.allclose(commands[0][1], commands[1][1])


def test_a_short_evolution_goes_to_the_light():
    experiment = farsa.compile(farsa.compose(["+robot=khepera", "+task=phototaxis", "algorithm.generations=8",
                                              "engine.threads=1", "seed=1", *EARLIER_GA]))
    algorithm = experiment.make_algorithm()
    first, _ = algorithm.ask(algorithm.init(np.random.SeedSequence(1, spawn_key=(0,))))  # generation 0's genomes
    result = experiment.evolve()
    trials = experiment.task.post_evaluation_trials()  # generation 0's best and the champion, on the same 20 trials
    before, after = experiment.evaluate(first, trials)[0].max(), experiment.evaluate(result["best_params"], trials)[0][0]
    assert after > before + 2.0 and result["post_evaluation"]["mean_near_fraction"] > 0.3


def test_ground_sensors_see_the_dark_nest():
    for engine in ("dynamic", "kinematic2d"):
        exp = experiment("marxbot", f"engine={engine}", "task.robots=2")
        seen = drive(exp, place(exp, [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]]), [0.5, 0.5], steps=2)
        ground = seen[0, :, columns(exp, "ground")]
        assert ground[0].max() < 0.15 and ground[1].min() > 0.85  # on the nest, on the light floor


@pytest.mark.parametrize("robot", ["khepera", "epuck"])
@pytest.mark.parametrize("wheels", [[1.0, 1.0], [0.25, 0.75], [0.7, 0.9], [0.8, 0.2]], ids=["straight", "spin", "arc", "spin-right"])
def test_kinematic2d_agrees_with_dynamic(robot, wheels):
    poses = {}
    for engine in ("dynamic", "kinematic2d"):
        exp = experiment(robot, f"engine={engine}", "task.duration_s=3")
        drive(exp, place(exp, [[-0.5, 0.0, 0.0]]), wheels)
        poses[engine] = np.array(pose(exp))
    travelled = np.hypot(*(poses["kinematic2d"][:2] - [-0.5, 0.0]))
    gap = np.hypot(*(poses["dynamic"][:2] - poses["kinematic2d"][:2]))
    turn = (poses["dynamic"][2] - poses["kinematic2d"][2] + 180) % 360 - 180
    # within 3 % of the way travelled (plus 2 mm), and 4 % of the turn (plus 2 deg)
    assert gap < 0.03 * travelled + 0.002, poses
    kinematic_turn = np.degrees(exp.actuators[0].max_omega * exp.robot.body.wheel_radius * 2 * (wheels[1] - wheels[0])
                                / exp.robot.body.wheel_base * 3.0)
    assert abs(turn) < 0.04 * abs(kinematic_turn) + 2.0, poses


def test_kinematic2d_stops_robots_at_walls_and_each_other():
    exp = experiment("khepera", "task.arena_side=0.6", "task.duration_s=5")
    drive(exp, place(exp, [[0.0, 0.0, 0.0]], [[-0.2, -0.2]]), [1.0, 1.0])
    x, y, _ = pose(exp)
    assert x == pytest.approx(0.3 - 0.035, abs=1e-9) and abs(y) < 1e-9
    exp = experiment("marxbot", "task.robots=2", "task.duration_s=3")
    drive(exp, place(exp, [[-0.5, 0.0, 0.0], [0.5, 0.0, np.pi]]), [1.0, 1.0])
    assert pose(exp, 1)[0] - pose(exp, 0)[0] == pytest.approx(2 * 0.085, abs=1e-6)


def test_kinematic2d_refuses_what_it_cannot_run():
    with pytest.raises(FarsaError, match="engine=kinematic2d moves mobile robots"):
        farsa.compile(farsa.compose(["+robot=icub", "+task=reach", "engine=kinematic2d"]))
    with pytest.raises(FarsaError, match="engine=kinematic2d emulates rangefinder sensors only; .*traction_left_wheel.*grip_0_1, grip_1_0 need engine=dynamic"):
        farsa.compile(farsa.compose(["+robot=marxbot", "+task=assembly", "engine=kinematic2d"]))


@pytest.mark.parametrize("grip", [True, False])
def test_the_marxbot_gripper_holds_another_robot(grip):
    exp = farsa.compile(farsa.compose(["+robot=marxbot", "+task=assembly", "task.trials=1"]))
    trials = {"robots": np.array([[[-0.25, 0.0, 0.0], [0.05, 0.0, 0.0]]]), "props": np.zeros((1, 0, 2))}
    exp.task.trial_steps = 60

    def push_then_pull(step, inputs, sim):  # robot 0 drives into robot 1 for 3 s, then backs off for 3 s
        out = np.full((len(inputs), exp.network.n_out), 0.5)
        out[0, :2] = 0.8 if step < 30 else 0.2
        out[:, 2] = 1.0 if grip else 0.0
        if step == 30:
            positions.append(sim.qpos[0, exp.task.root_adr[1]])
        return out

    positions = []
    drive_log = []

    def logged(step, inputs, sim):
        drive_log.append(inputs[:, columns(exp, "traction")].copy())
        return push_then_pull(step, inputs, sim)

    _, per_trial, _ = exp.evaluate(None, trials, controller=logged)
    pulled = positions[0] - exp.simulation.qpos[0, exp.task.root_adr[1]]  # how far robot 1 came back with robot 0
    traction = np.array(drive_log)[45]  # 1.5 s into backing off: (robots, forward/left)
    if grip:
        assert pulled > 0.2 and per_trial[0, 0] > 0.3  # robot 0 held it for most of the trial
        # robot 1's stopped wheels resist the drag backwards: they push its body forward
        assert traction[1, 0] > 0.8 and traction[0, 0] < 0.3
    else:
        assert abs(pulled) < 0.01 and per_trial[0, 0] == 0.0
        assert abs(traction[1, 0] - 0.5) < 0.01  # standing free
    assert np.all(np.abs(traction[:, 1] - 0.5) < 0.05)  # nothing pulls sideways


def test_an_icub_task_on_a_wheeled_robot_says_what_the_robot_lacks():
    with pytest.raises(ConfigKeyError, match="task 'reach' has no preset for robot 'khepera'; it runs on: icub"):
        farsa.compose(["+robot=khepera", "+task=reach"])
    with pytest.raises(ConfigKeyError, match="task 'discrimination' has no preset for robot 'icub'; it runs on: khepera"):
        farsa.compose(["+robot=icub", "+task=discrimination"])
    # a preset's robot swapped by hand: the compiler names what the robot lacks
    with pytest.raises(MissingPartsError, match="task 'reach' needs joints that robot 'khepera' lacks: l_elbow"):
        farsa.compile(farsa.compose(["+experiment=icub_reach", "robot=khepera"]))
    with pytest.raises(MissingPartsError, match="task 'discrimination' needs joints that robot 'icub' lacks: left_wheel, right_wheel"):
        farsa.compile(farsa.compose(["+experiment=khepera_discrimination", "robot=icub"]))


def test_clones_share_one_genome_and_the_world_is_scored_once():
    exp = experiment("marxbot", "task.trials=2", "task.duration_s=1")
    params = np.random.default_rng(0).uniform(-5, 5, (3, exp.num_parameters))
    trials = exp.training_trials(np.random.default_rng(1))
    fitness, per_trial, _ = exp.evaluate(params, trials)
    assert per_trial.shape == (3, 2) and exp.rollout._inputs.shape[0] == 3 * 2 * 4
    # an individual's result does not depend on who shares the batch
    alone, _, _ = exp.evaluate(params[1:2], trials)
    assert alone[0] == pytest.approx(fitness[1], abs=1e-12)


def evolved_against_first_generation(robot, overrides, seed):
    """(best first-generation genome, evolved champion): fitness on the same post-evaluation trials."""
    exp = farsa.compile(farsa.compose(EXAMPLES[robot] + overrides + [f"seed={seed}", "engine.threads=1", *EARLIER_GA]))
    algorithm = exp.make_algorithm()
    first, _ = algorithm.ask(algorithm.init(np.random.SeedSequence(seed, spawn_key=(0,))))  # generation 1's genomes
    result = exp.evolve(post_evaluate=False)
    trials = exp.task.post_evaluation_trials()
    return exp.evaluate(first, trials)[0].max(), exp.evaluate(result["best_params"], trials)[0][0], result["history"]


def test_a_short_evolution_raises_the_best_obstacle_avoidance_fitness():
    before, after, history = evolved_against_first_generation(
        "epuck", ["algorithm.generations=6", "task.trials=2", "task.duration_s=10", "task.post_evaluation_trials=10"], seed=1)
    assert after > before * 1.2, (before, after, [round(g["best"], 3) for g in history])


@pytest.mark.slow
def test_evolution_raises_the_best_discrimination_fitness():
    before, after, history = evolved_against_first_generation("khepera", ["algorithm.generations=100"], seed=1)
    assert after > before * 1.2, (before, after, [round(g["best"], 3) for g in history])


@pytest.mark.slow
def test_evolved_marxbots_aggregate():
    # random networks already gather (they turn towards the LEDs they see), so the first
    # generation starts near the ceiling (bodies keep the spread above ~0.12 m): the test
    # is that the evolved group ends tight and the champion holds it
    exp = farsa.compile(farsa.compose(EXAMPLES["marxbot"] + ["algorithm.generations=20", "engine.threads=1", *EARLIER_GA]))
    report = exp.evolve()["post_evaluation"]
    assert report["mean_final_spread_m"] < 0.35 * report["mean_start_spread_m"], report


COMMANDS = {**EXAMPLES, "marxbot-assembly": ["+robot=marxbot", "+task=assembly"],
            "khepera-phototaxis": ["+robot=khepera", "+task=phototaxis"]}


@pytest.mark.slow
@pytest.mark.parametrize("example", COMMANDS)
def test_each_example_evolves_from_the_command_line(example, tmp_path):
    out = run_farsa(COMMANDS[example] + ["algorithm.generations=5", f"hydra.run.dir={tmp_path}"], cwd=ROOT)
    assert out.returncode == 0, out.stderr[-2000:]
    assert (tmp_path / "run.mcap").exists() and (tmp_path / "checkpoint.npz").exists()
    assert "post-evaluation: fitness" in out.stderr + out.stdout


def test_compile_prints_a_wheeled_experiment(tmp_path):
    out = run_farsa(EXAMPLES["khepera"] + ["action=compile"], cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-2000:]
    for expected in ["robot     khepera", "kinematic2d", "infrared", "size 8", "wheels", "free parameters: 46"]:
        assert expected in out.stdout, expected


def test_kinematic2d_is_bit_identical_at_any_thread_count():
    results = []
    for threads in (1, 2):
        exp = farsa.compile(farsa.compose(EXAMPLES["epuck"] + ["task.trials=3", "task.duration_s=5", f"engine.threads={threads}"]))
        params = np.random.default_rng(0).uniform(-5, 5, (4, exp.num_parameters))
        per_trial = exp.evaluate(params, exp.training_trials(np.random.default_rng(1)))[1]
        results.append((per_trial, exp.simulation.qpos.copy()))
    assert np.array_equal(results[0][0], results[1][0]) and results[0][0].any()
    assert np.array_equal(results[0][1], results[1][1])
