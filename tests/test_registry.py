"""The registry: every component is usable, and plugins come in through entry points."""

import subprocess
import sys
import textwrap

import numpy as np
import pytest

import farsa
from farsa import registry
from farsa.errors import UnknownComponentError


def test_unknown_component_lists_the_available_ones():
    with pytest.raises(UnknownComponentError, match="unknown sensor 'sonr'.*available: .*image_offset, infrared, joint_position"):
        registry.lookup("sensor", "sonr")


WHEELED = ["task.trials=3", "task.duration_s=0.8"]
SHIPPED = {
    "reach-steady": ["+robot=icub", "+task=reach", "task.trials=3", "task.duration_s=0.4", "task.encoding=steady"],
    "reach-unsteady": ["+robot=icub", "+task=reach", "task.trials=3", "task.duration_s=0.4", "task.encoding=unsteady"],
    "reach-dynamic": ["+robot=icub", "+task=reach", "task.trials=3", "task.duration_s=0.4", "engine=dynamic"],
    "reach_grasp": ["+robot=icub", "+task=reach_grasp", "task.curriculum.trials=[3,6,9,12,15,18,21]", "task.trial_steps=8",
                    "task.hold_steps=2"],
    "discrimination": ["+robot=khepera", "+task=discrimination", *WHEELED],
    "discrimination-dynamic": ["+robot=khepera", "+task=discrimination", *WHEELED, "engine=dynamic"],
    "obstacle_avoidance": ["+robot=epuck", "+task=obstacle_avoidance", *WHEELED],
    "obstacle_avoidance-dynamic": ["+robot=epuck", "+task=obstacle_avoidance", *WHEELED, "engine=dynamic"],
    "aggregation": ["+robot=marxbot", "+task=aggregation", *WHEELED],
    "aggregation-dynamic": ["+robot=marxbot", "+task=aggregation", *WHEELED, "engine=dynamic"],
    "assembly": ["+robot=marxbot", "+task=assembly", *WHEELED],
    "phototaxis": ["+robot=khepera", "+task=phototaxis", *WHEELED],
}


@pytest.mark.parametrize("name", SHIPPED)
def test_every_device_of_every_task_runs_without_nan(name):
    experiment = farsa.compile(farsa.compose(SHIPPED[name]))
    seen = []

    def random_motors(step, inputs):
        seen.append(inputs.copy())
        return np.random.default_rng(step).random((len(inputs), experiment.network.n_out))

    fitness, per_trial, _ = experiment.evaluate(None, experiment.task.training_trials(np.random.default_rng(0)),
                                                controller=random_motors)
    assert per_trial.shape == (1, 3) and np.all(np.isfinite(per_trial))
    inputs = np.array(seen)
    # one network row per robot in each world
    assert inputs.shape == (experiment.task.trial_steps, 3 * experiment.robot_count, experiment.network.n_in)
    assert np.all((inputs >= 0) & (inputs <= 1))
    fitness, per_trial, _ = experiment.evaluate(np.zeros((2, experiment.num_parameters)),
                                                experiment.task.training_trials(np.random.default_rng(0)))
    assert fitness.shape == (2,) and np.all(np.isfinite(fitness))


def _device_entries(cfg, kind):
    task = cfg.task
    if "encodings" in task:
        return [e for encoding in task.encodings.values() for e in encoding[f"{kind}s"]]
    return list(task[f"{kind}s"])


def test_every_registered_sensor_and_actuator_is_used_by_a_shipped_config():
    configs = [farsa.compose(SHIPPED[name][:2]) for name in ("reach-steady", "reach_grasp", "discrimination",
                                                              "obstacle_avoidance", "aggregation", "assembly", "phototaxis")]
    used = {kind: {entry.name for cfg in configs for entry in _device_entries(cfg, kind)} for kind in ("sensor", "actuator")}
    unused = {kind: set(registry.available(kind)) - used[kind] for kind in used}
    assert unused == {"sensor": set(), "actuator": set()}


def _plugin(tmp_path, body):
    (tmp_path / "farsa_plugin_demo.py").write_text(textwrap.dedent(body))
    info = tmp_path / "farsa_plugin_demo-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: farsa-plugin-demo\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[farsa.components]\ndemo = farsa_plugin_demo\n")
    return subprocess.run([sys.executable, "-c", "from farsa import registry; print(registry.available('sensor'))"],
                          cwd=tmp_path, capture_output=True, text=True, env={"PYTHONPATH": str(tmp_path), "PATH": ""})


def test_third_party_components_come_through_entry_points(tmp_path):
    out = _plugin(tmp_path, """
        from farsa.interfaces import Sensor
        from farsa.registry import register

        @register("sensor", "demo_light")
        class DemoLight(Sensor):
            def read(self, sim, out):
                out[:] = 0.5
        """)
    assert out.returncode == 0, out.stderr
    assert "demo_light" in out.stdout and "relative_position" in out.stdout


def test_a_broken_plugin_is_named(tmp_path):
    out = _plugin(tmp_path, "raise ImportError('missing dependency xyz')\n")
    assert out.returncode != 0
    assert "plugin entry point 'demo = farsa_plugin_demo'" in out.stderr and "missing dependency xyz" in out.stderr
