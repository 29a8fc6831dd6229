"""The reach task of paper section 4."""

import numpy as np
import pytest

import farsa
from farsa.components.tasks.reach import crowding_subset


def test_46_free_parameters(reach_experiment):
    assert reach_experiment.num_parameters == 46
    layers = reach_experiment.describe()["network"]["layers"]
    assert [(layer["size"], layer["neuron"]) for layer in layers] == [(3, "input"), (4, "logistic"), (6, "logistic")]


def test_2304_reachable_targets_and_only_6_driven_joints(reach_experiment):
    assert reach_experiment.task.reachable_targets.shape == (2304, 3)
    assert reach_experiment.model.njnt == 6  # every other joint welded at its posture
    assert len(np.unique(reach_experiment.task.reachable_targets.round(4), axis=0)) == 2304


def test_the_joints_move_within_the_robots_own_limits_which_hold_table_1(reach_experiment):
    model, task = reach_experiment.model, reach_experiment.task
    names = {model.joint(i).name.rsplit("/", 1)[-1]: model.joint(i).name for i in range(model.njnt)}
    for joint, (low, high) in task.cfg.joint_ranges.items():
        name = names[joint]
        np.testing.assert_allclose(np.degrees(model.joint(name).range), [low, high], atol=0.01,
                                   err_msg=f"{joint}: the preset's range is not the URDF's")
        angles = task.cfg.grid[joint]
        assert low < min(angles) and max(angles) < high, f"{joint}: Table 1's angles must lie inside the limits"
    actuator = reach_experiment.actuators[0]
    np.testing.assert_allclose(np.degrees([actuator.low, actuator.high]).T, [task.cfg.joint_ranges[j] for j in actuator.cfg.joints])


def _grid_commands(experiment, indices):
    """Steady-encoding motor outputs that command the grid postures of these targets."""
    postures = experiment.task.grid_postures()
    actuator = experiment.actuators[0]
    return np.stack([
        (np.radians(postures[j][indices]) - actuator.low[i]) / (actuator.high[i] - actuator.low[i])
        for i, j in enumerate(actuator.cfg.joints)
    ], axis=1)


def test_palm_reaches_every_target_at_its_grid_posture():
    experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach", "task.encoding=steady", "task.duration_s=4",
                                              "engine=dynamic"]))
    targets = experiment.task.reachable_targets
    commands = _grid_commands(experiment, np.arange(len(targets)))
    _, per_trial, details = experiment.evaluate(None, {"targets": targets}, controller=lambda step, x, sim: commands)
    assert details["distance"].max() < 1e-3  # under dynamics, through the real actuators
    np.testing.assert_allclose(per_trial, 1.0, atol=0.03)


def test_crowding_subset_is_spread_out(reach_experiment):
    points = reach_experiment.task.reachable_targets
    chosen = points[reach_experiment.task.training_indices]
    assert len(chosen) == 400

    def min_gap(p):
        d = np.linalg.norm(p[:, None] - p[None], axis=-1)
        return d[np.triu_indices(len(p), 1)].min()

    random_gaps = [min_gap(points[np.random.default_rng(s).choice(len(points), 400, replace=False)]) for s in range(20)]
    assert min_gap(chosen) > 5 * max(random_gaps) and min_gap(chosen) >= 0.042  # docs/studies/massera2014.md: at least 42 mm apart
    assert len(crowding_subset(points, 40)) == 40
    per_axis = points[crowding_subset(points, 400, "per_axis")]  # the paper's own measure
    assert np.median(random_gaps) <= min_gap(per_axis) < 0.003  # docs/studies/massera2014.md: a pair 2 mm apart, no better than random


def test_fitness_is_equation_2_and_incremental_threshold():
    experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach", "task.incremental=true", "task.duration_s=0.2",
                                              "task.trials=4"]))
    task = experiment.task
    curriculum = task.initial_curriculum()
    assert curriculum == {"threshold_m": pytest.approx(0.05)}
    start_palm = experiment.task.palm_positions(experiment.view, {j: np.array([v]) for j, v in task.cfg.posture.items()})[0]
    offsets = np.array([[0.0, 0.0, 0.03], [0.0, 0.08, 0.0], [0.2, 0.0, 0.0], [0.0, 0.0, 0.0]])
    hold = lambda step, x, sim: np.full((len(x), 6), 0.5)  # zero velocity: the palm stays put
    _, per_trial, details = experiment.evaluate(None, {"targets": start_palm + offsets}, controller=hold, curriculum=curriculum)
    distance = np.linalg.norm(offsets, axis=1)
    np.testing.assert_allclose(details["distance"][0], distance, atol=1e-6)
    expected = np.exp(-distance / 0.04)
    expected[distance < 0.05] = 1.0  # inside the incremental threshold: the maximum
    np.testing.assert_allclose(per_trial[0], expected, atol=1e-6)

    shrunk = task.next_curriculum(curriculum, None, np.full((1, 4), 0.7), {})  # mean trial fitness 0.7 > 0.6: shrink 20 %
    assert shrunk["threshold_m"] == pytest.approx(0.04) and curriculum["threshold_m"] == pytest.approx(0.05)
    assert task.next_curriculum(shrunk, None, np.full((1, 4), 0.5), {}) == shrunk
    assert task.next_curriculum({"threshold_m": 0.011}, None, np.ones((1, 4)), {}) == {"threshold_m": 0.0}  # 0.0088 < 1 cm: 0
    # the same palms without the threshold: eq. 2 alone
    _, plain, _ = experiment.evaluate(None, {"targets": start_palm + offsets}, controller=hold, curriculum={"threshold_m": 0.0})
    np.testing.assert_allclose(plain[0], np.exp(-distance / 0.04), atol=1e-6)


def test_unsteady_sensor_sees_palm_relative_offset(reach_experiment):
    experiment = reach_experiment
    palm = experiment.task.palm_positions(experiment.view, {j: np.array([v]) for j, v in experiment.task.cfg.posture.items()})[0]
    seen = []

    def record(step, inputs, sim):
        seen.append(inputs.copy())
        return np.full((len(inputs), 6), 0.5)

    experiment.evaluate(None, {"targets": palm + np.array([[0.1, -0.2, 0.0], [0.0, 0.0, 0.4]])}, controller=record)
    np.testing.assert_allclose(seen[0], [[0.75, 0.0, 0.5], [0.5, 0.5, 1.0]], atol=1e-6)  # +-20 cm -> [0, 1], clipped
