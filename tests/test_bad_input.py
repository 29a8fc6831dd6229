"""Bad input, all of it: declared ranges, numbers as users type them, and nothing that waits for ever."""

import dataclasses
import math
import pathlib
import socket
import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import run_farsa
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from omegaconf import OmegaConf

import farsa
from farsa import registry, schema
from farsa.config import groups
from farsa.errors import FarsaError

EXPERIMENTS = groups()["experiment"]
# a short evaluation of each experiment: overrides that keep it to a second or two, unless a drawn key is one of them
SHORT = {"reach_grasp": ["task.trial_steps=4", "task.hold_steps=1"], "reach": ["task.duration_s=0.2", "task.trials=2"]}
WHEELED_SHORT = ["task.duration_s=0.3", "task.trials=1"]


def test_every_numeric_key_of_every_component_declares_its_range():
    registry.load_builtins()
    missing = {f"{kind} {name}": schema.undeclared(registry.lookup(kind, name).Config)
               for kind in registry.KINDS for name in registry.available(kind)}
    missing["top level"] = schema.undeclared(schema.FarsaConfig)
    assert not {k: v for k, v in missing.items() if v}, missing


def test_integers_are_taken_wherever_floats_are_at_any_depth(tmp_path):
    cfg = farsa.compose(["+robot=icub", "+task=reach_grasp", "task.areas=[[-0.3,0],[-0.35,0.0]]", "task.table_centre=[-0.36,0]",
                         "task.ball_radius=1"])
    assert cfg.task.areas == [[-0.3, 0.0], [-0.35, 0.0]] and cfg.task.table_centre == [-0.36, 0.0]
    done = run_farsa(["+robot=icub", "+task=reach_grasp", "task.areas=[[-0.3,0],[-0.35,0]]", "action=compile"], cwd=tmp_path)
    assert done.returncode == 0, done.stderr


def _numeric_leaves(tree, prefix=""):
    """(override key, value) of every number or list of numbers in a composed config."""
    items = tree.items() if isinstance(tree, dict) else enumerate(tree)
    for key, value in items:
        name = f"{prefix}{key}"
        if isinstance(value, bool) or value is None or isinstance(value, str):
            continue
        if isinstance(value, (int, float)):
            yield name, value
        elif isinstance(value, list) and value and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
            yield name, value
        elif isinstance(value, (dict, list)):
            yield from _numeric_leaves(value, f"{name}.")


@pytest.fixture(scope="module")
def numeric_keys():
    keys = {}
    for experiment in EXPERIMENTS:
        tree = OmegaConf.to_container(farsa.compose([f"+experiment={experiment}"]), resolve=True)
        tree.pop("hydra", None)
        keys[experiment] = sorted(_numeric_leaves({k: v for k, v in tree.items() if k not in ("test",)}))
    return keys


def _text(value) -> str:
    if isinstance(value, list):
        return "[" + ",".join(_text(v) for v in value) + "]"
    return "nan" if isinstance(value, float) and math.isnan(value) else repr(value)


BAD = st.sampled_from(["zero", "negative", "huge", "nan", "word", "shorter", "longer"])


def _bad_value(value, kind: str) -> str:
    if isinstance(value, list):
        scalar = {"zero": 0, "negative": -1, "huge": 1e12, "nan": float("nan")}.get(kind)
        if scalar is not None:
            return _text([scalar] * len(value))
        return {"word": "[abc]", "shorter": _text(value[:-1]), "longer": _text(value + value[-1:])}[kind]
    return {"zero": "0", "negative": "-1", "huge": "1e12", "nan": "nan", "word": "abc", "shorter": "[]",
            "longer": "[1,2]"}[kind]


@settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(data=st.data())
def test_any_bad_number_runs_or_gets_farsas_error(numeric_keys, data):
    """40 draws (fixed seed) of an experiment, one of its numeric keys and a bad value: 0, -1, 1e12, NaN,
    a word, a list one short or one long. Each either composes, compiles and runs a short evaluation,
    or stops with farsa's own error; never a traceback from deep inside."""
    experiment = data.draw(st.sampled_from(EXPERIMENTS), label="experiment")
    key, value = data.draw(st.sampled_from(numeric_keys[experiment]), label="key")
    override = f"{key}={_bad_value(value, data.draw(BAD, label='bad'))}"
    short = SHORT.get(experiment.split("_", 1)[1], WHEELED_SHORT)
    overrides = [f"+experiment={experiment}"] + [o for o in short if o.split("=")[0] != key] + [override, "engine.threads=1"]
    try:
        exp = farsa.compile(farsa.compose(overrides))
        params = np.zeros((1, exp.num_parameters))
        fitness, _, _ = exp.evaluate(params, exp.training_trials(np.random.default_rng(0)))
    except FarsaError as err:
        assert "\n" not in str(err).strip(), str(err)  # one line
        return
    assert fitness.shape == (1,)


# -- nothing waits for ever --------------------------------------------------------------------
def _one_line(result):
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert result.returncode == 2 and len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    return lines[0]


QUICK_REACH = ["+robot=icub", "+task=reach", "algorithm.generations=1", "task.trials=2"]


def test_a_ray_address_with_no_cluster_is_one_line(tmp_path):
    pytest.importorskip("ray")
    with socket.socket() as sock:  # a port nothing listens on
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    run_dir = tmp_path / "run"
    started = time.monotonic()
    result = run_farsa(QUICK_REACH + ["evaluator=ray", f"evaluator.address=127.0.0.1:{port}", f"hydra.run.dir={run_dir}"],
                       cwd=tmp_path, timeout=60)
    assert time.monotonic() - started < 30  # Ray's own client waited minutes; farsa's start is most of this
    line = _one_line(result)
    assert f"evaluator.address=127.0.0.1:{port}: no Ray cluster answers there" in line
    assert not run_dir.exists()  # nothing a later resume=true would trip on


@pytest.fixture
def small_disk(tmp_path):
    """A 64 KiB tmpfs, mounted here (root only), unmounted after."""
    mount = tmp_path / "disk"
    mount.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mount)], capture_output=True).returncode:
        pytest.skip("cannot mount a tmpfs here (needs root)")
    yield mount
    subprocess.run(["umount", "-l", str(mount)], capture_output=True)


@pytest.mark.parametrize("state", ["read-only", "full"])
def test_a_run_dir_on_a_read_only_or_full_disk_is_one_line(small_disk, state, tmp_path):
    if state == "read-only":
        subprocess.run(["mount", "-o", "remount,ro", str(small_disk)], check=True)
    else:
        (small_disk / "fill").write_bytes(b"\0" * 40 * 1024)  # the rest of the 64 KiB is under farsa's minimum
    run_dir = small_disk / "run"
    result = run_farsa(QUICK_REACH + [f"hydra.run.dir={run_dir}"], cwd=tmp_path, timeout=60)
    line = _one_line(result)
    assert f"cannot write the run dir {run_dir}" in line
    assert ("read-only" in line) if state == "read-only" else ("MiB free on its disk" in line or "full" in line)
    assert not run_dir.exists()


def test_the_ranges_are_what_the_workbench_and_the_registry_show():
    from farsa.errors import RULES

    farsa.compose(["+robot=icub", "+task=reach_grasp"])
    assert RULES["task.ball_radius"] == "> 0 and <= 1"
    assert RULES["task.areas"] == "rows of 2 values, each >= -10 and <= 10"
    assert RULES["task.sensors[3].threshold"] == ">= 0 and <= 1,000,000"  # a device entry's keys too
    listing = subprocess.run([sys.executable, "-m", "farsa.registry", "--keys"], capture_output=True, text=True,
                             timeout=120).stdout
    grasp = listing[listing.index("  reach_grasp"):]
    assert "ball_radius: float = 0.03  (> 0 and <= 1)" in grasp


def test_the_declared_range_of_a_component_is_its_dataclass_field():
    from farsa.components.tasks.reach_grasp import ReachGraspConfig

    field = {f.name: f for f in dataclasses.fields(ReachGraspConfig)}["ball_radius"]
    assert field.metadata["range"].text() == "> 0 and <= 1"
    with pytest.raises(FarsaError, match=r"^task.ball_radius must be > 0 and <= 1, got 0$"):
        schema.check_ranges(ReachGraspConfig, {"ball_radius": 0}, "task")


@pytest.mark.parametrize("tool", ["farsa.view", "farsa.gui"])
def test_a_port_in_use_is_one_line_before_anything_loads(tool, tmp_path):
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        run = pathlib.Path(__file__).resolve().parent.parent / "outputs" / "long-runs" / "reach-unsteady-urdf-farsa-ga-seed1"
        args = [sys.executable, "-m", tool, str(run), "--port", str(port), "--no-browser" if tool == "farsa.gui" else "--web"]
        started = time.monotonic()
        result = subprocess.run(args, capture_output=True, text=True, timeout=120, cwd=tmp_path)
        assert time.monotonic() - started < 30
    line = _one_line(result)
    assert f"port {port} is in use" in line
