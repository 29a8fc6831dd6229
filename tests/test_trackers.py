"""The tracker mirrors (logger=tensorboard | wandb | mlflow), read back with each tracker's own
reader: TensorBoard's event accumulator, `wandb leet` on W&B's offline run files, MLflow's
client on its local store. run.mcap stays the record; a mirror that fails never stops a run."""

import json
import subprocess
import sys

import numpy as np
import pytest
from conftest import run_farsa

from farsa.analysis import open_run, open_sweep

RUN = ["+robot=khepera", "+task=phototaxis", "algorithm.generations=3", "task.duration_s=4"]


def _scalars(where, tag: str) -> list[tuple[int, float]]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    events = EventAccumulator(str(where))
    events.Reload()
    return [(e.step, e.value) for e in events.Scalars(tag)]


def test_a_sweep_mirrored_in_tensorboard_has_one_curve_per_job(tmp_path):
    done = run_farsa(["-m", *RUN, "seed=1,2", "logger=tensorboard", f"hydra.sweep.dir={tmp_path / 'sweep'}"], cwd=tmp_path)
    assert done.returncode == 0, done.stderr[-2000:]
    for job, run in open_sweep(tmp_path / "sweep").runs.items():
        best = _scalars(run.dir / "tensorboard", "generation/best")
        assert [step for step, _ in best] == [0, 1, 2]
        np.testing.assert_allclose([v for _, v in best], run.generations["best"], rtol=1e-6)  # float32 in the event file
        assert _scalars(run.dir / "tensorboard", "generation/mutation_rate")[0][1] == pytest.approx(0.5)
        [(step, near)] = _scalars(run.dir / "tensorboard", "post_evaluation/mean_near_fraction")
        assert step == 2 and near == pytest.approx(run.post_evaluation["mean_near_fraction"], rel=1e-6)


def test_a_resumed_run_continues_its_curves_without_repeating_a_step(tmp_path):
    for generations, resume in ((2, "false"), (4, "true")):
        done = run_farsa(["+robot=khepera", "+task=phototaxis", f"algorithm.generations={generations}", "task.duration_s=4",
                          f"resume={resume}", "logger=tensorboard", f"hydra.run.dir={tmp_path / 'run'}"], cwd=tmp_path)
        assert done.returncode == 0, done.stderr[-2000:]
    best = _scalars(tmp_path / "run" / "tensorboard", "generation/best")
    assert [step for step, _ in best] == [0, 1, 2, 3]
    np.testing.assert_allclose([v for _, v in best], open_run(tmp_path / "run").generations["best"], rtol=1e-6)


def test_wandb_stays_offline_and_its_reader_finds_the_curves_config_and_result(tmp_path):
    env = {"WANDB_BASE_URL": "http://127.0.0.1:9"}  # nothing listens there: a network call would fail the run's mirror
    done = run_farsa([*RUN, "logger=wandb", f"hydra.run.dir={tmp_path / 'run'}"], cwd=tmp_path, env=env)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "logger=wandb failed" not in done.stdout + done.stderr
    run = open_run(tmp_path / "run")
    leet = [sys.executable, "-m", "wandb", "leet"]

    def read(*args):
        out = subprocess.run([*leet, *args, str(tmp_path / "run" / "wandb")], capture_output=True, text=True, timeout=120)
        assert out.returncode == 0, out.stderr[-2000:]
        return json.loads(out.stdout.splitlines()[-1])

    history = read("history", "--keys", "generation/best")
    assert [row["_step"] for row in history["rows"]] == [0, 1, 2]
    np.testing.assert_allclose([row["generation/best"] for row in history["rows"]], run.generations["best"])
    summary = read("summary")
    assert summary["config"]["seed"] == 1 and summary["config"]["algorithm.name"] == "steady_state"
    assert summary["summary"]["post_evaluation/mean_near_fraction"] == pytest.approx(run.post_evaluation["mean_near_fraction"])
    assert summary["source"]["kind"] == "local" and summary["state"] == "finished"


def test_mlflow_writes_a_local_store_its_client_reads(tmp_path, monkeypatch):
    from mlflow.tracking import MlflowClient

    monkeypatch.setenv("MLFLOW_ALLOW_FILE_STORE", "true")  # MLflow 3 reads its file store only when asked

    done = run_farsa([*RUN, "logger=mlflow", f"hydra.run.dir={tmp_path / 'run'}"], cwd=tmp_path)
    assert done.returncode == 0, done.stderr[-2000:]
    run = open_run(tmp_path / "run")
    client = MlflowClient(tracking_uri=(tmp_path / "run" / "mlruns").as_uri())
    run_id = (tmp_path / "run" / "mlflow_run_id").read_text().strip()
    tracked = client.get_run(run_id)
    assert tracked.info.status == "FINISHED" and tracked.data.params["seed"] == "1"
    history = client.get_metric_history(run_id, "generation/best")
    assert [m.step for m in history] == [0, 1, 2]
    np.testing.assert_allclose([m.value for m in history], run.generations["best"])
    assert tracked.data.metrics["post_evaluation/mean_near_fraction"] == pytest.approx(run.post_evaluation["mean_near_fraction"])


def test_a_mirror_that_fails_warns_once_and_the_run_and_its_log_go_on(tmp_path):
    blocked = tmp_path / "not-a-dir"
    blocked.write_text("a file where the event files would go")
    done = run_farsa([*RUN, "logger=tensorboard", f"logger.dir={blocked}", f"hydra.run.dir={tmp_path / 'run'}"], cwd=tmp_path)
    assert done.returncode == 0, done.stderr[-2000:]
    said = done.stdout + done.stderr  # farsa logs to stdout
    assert said.count("logger=tensorboard failed (NotADirectoryError") == 1 and "the run goes on without it" in said
    run = open_run(tmp_path / "run")
    assert len(run.generations) == 3 and run.post_evaluation is not None and not run.torn


def test_an_unknown_tracker_is_named_with_the_ones_there_are(tmp_path):
    done = run_farsa([*RUN, "logger=tensorbord", f"hydra.run.dir={tmp_path / 'run'}"], cwd=tmp_path)
    assert done.returncode == 2 and done.stderr.count("\n") == 1
    assert "tensorbord" in done.stderr and "tensorboard" in done.stderr and "mlflow" in done.stderr
