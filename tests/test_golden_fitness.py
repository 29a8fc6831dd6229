"""Fixed genomes score as they did when the figures were recorded (tests/data/golden_fitness.json).

The figures were recorded on main before the contracts redesign (issue 11), the grasp ones
again for its 50 ms steps and lost-ball trials (issue 13), the reach ones for the iCub's own
joint limits in place of Table 1's extremes (issue 13; with those extremes given as
task.joint_ranges, the old figures hold to the last digit), the grasp ones again for the
hand's friction at priority, the ball's and the table's at 1.0 and the forearm's hull (issue
24, the pinch, then its braced ball and touch of the body added), and the grasp and assembly ones for MuJoCo 4.2 (its contacts and rays differ from
4.1's in the last bits; pyproject.toml pins the release): a change that alters what any shipped
example computes, by one trial or one bit of physics, fails here.
Regenerate only for a change meant to alter results: python tests/test_golden_fitness.py
"""

import json
import pathlib

import numpy as np
import pytest

import farsa

DATA = pathlib.Path(__file__).parent / "data" / "golden_fitness.json"
WHEELED = ["task.trials=3", "task.duration_s=3"]
CASES = {
    "reach-steady": ["+robot=icub", "+task=reach", "task.trials=6", "task.encoding=steady"],
    "reach-unsteady": ["+robot=icub", "+task=reach", "task.trials=6", "task.encoding=unsteady"],
    "reach-unsteady-incremental": ["+robot=icub", "+task=reach", "task.trials=6", "task.incremental=true"],
    "reach-dynamic": ["+robot=icub", "+task=reach", "task.trials=3", "task.duration_s=2", "engine=dynamic"],
    "reach_grasp": ["+robot=icub", "+task=reach_grasp", "task.trial_steps=60", "task.hold_steps=10"],
    "reach_grasp-scripted": ["+robot=icub", "+task=reach_grasp"],
    "discrimination": ["+robot=khepera", "+task=discrimination", *WHEELED],
    "discrimination-dynamic": ["+robot=khepera", "+task=discrimination", *WHEELED, "engine=dynamic"],
    "obstacle_avoidance": ["+robot=epuck", "+task=obstacle_avoidance", *WHEELED],
    "aggregation": ["+robot=marxbot", "+task=aggregation", *WHEELED],
    "aggregation-heterogeneous": ["+robot=marxbot", "+task=aggregation", *WHEELED, "task.robots=2", "task.heterogeneous=true"],
    "assembly": ["+robot=marxbot", "+task=assembly", *WHEELED],
    "phototaxis": ["+robot=khepera", "+task=phototaxis", *WHEELED],
}


def _genomes(experiment) -> np.ndarray:
    return np.random.default_rng(11).uniform(-5, 5, (3, experiment.num_parameters))


class _Trace:
    """An evaluate observer: every sensor reading summed over the trial, and the final state."""

    def __init__(self):
        self.sensors, self.qpos = 0.0, None

    def __call__(self, step, sim, inputs, outputs):
        self.sensors = self.sensors + inputs.sum(axis=0)
        self.qpos = np.array(sim.qpos)


def per_trial_fitness(name: str) -> dict:
    """Per-trial fitness and details of three fixed genomes (or the scripted grasp), with what the sensors read."""
    experiment = farsa.compile(farsa.compose(CASES[name]))
    trials = experiment.training_trials(np.random.default_rng(7))
    trace = _Trace()
    if name.endswith("scripted"):  # contacts, a closed hand and a lift: every grasp fitness term in play
        controller = experiment.task.scripted_controller(trials, experiment.actuators)
        _, per_trial, details = experiment.evaluate(None, trials, controller=controller, observer=trace)
    else:
        _, per_trial, details = experiment.evaluate(_genomes(experiment), trials, observer=trace)
    return {"num_parameters": experiment.num_parameters, "per_trial": per_trial.tolist(),
            "details": {k: np.asarray(v, dtype=float).tolist() for k, v in details.items()},
            "sensor_sums": np.asarray(trace.sensors).tolist(), "final_qpos": trace.qpos.tolist()}


# MuJoCo's contact physics differs across CPUs in the last bits (its SIMD paths), and contacts
# amplify that: the grasp's figures moved by 6e-9 relative on an AMD EPYC against the machine that
# recorded them, its summed sensor readings by 2.4e-6 and a ball's final place by 0.04 mm. A change of
# physics or fitness moves them by far more.
CROSS_CPU_RTOL = {"reach_grasp": 1e-5, "reach_grasp-scripted": 1e-5, "reach-dynamic": 1e-5, "discrimination-dynamic": 1e-5}


@pytest.mark.parametrize("name", CASES)
def test_fixed_genomes_score_as_recorded(name):
    recorded = json.loads(DATA.read_text())[name]
    now = per_trial_fitness(name)
    rtol = CROSS_CPU_RTOL.get(name, 1e-9)
    assert now["num_parameters"] == recorded["num_parameters"]
    np.testing.assert_allclose(now["per_trial"], recorded["per_trial"], rtol=rtol, atol=1e-12, err_msg=f"{name}: fitness")
    assert now["details"].keys() == recorded["details"].keys()
    for key, value in recorded["details"].items():
        np.testing.assert_allclose(now["details"][key], value, rtol=rtol, atol=1e-12, err_msg=f"{name}: {key}")
    for key in ("sensor_sums", "final_qpos"):
        atol = 1e-4 if name in CROSS_CPU_RTOL else 1e-9  # metres and radians: 0.1 mm
        np.testing.assert_allclose(now[key], recorded[key], rtol=rtol, atol=atol, err_msg=f"{name}: {key}")


if __name__ == "__main__":
    DATA.write_text(json.dumps({name: per_trial_fitness(name) for name in CASES}, indent=1) + "\n")
    print(f"wrote {DATA}")
