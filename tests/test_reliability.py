"""Runs that survive: resume after kill -9 and SIGTERM, torn logs, recover, unstable physics, sweeps."""

import json
import random
import signal
import subprocess
import sys
import time

import mujoco
import numpy as np
import pytest
from conftest import SUBMITIT, run_farsa
from mcap.reader import make_reader
from omegaconf import OmegaConf

import farsa
from farsa.runs import checkpoint
from farsa.analysis import open_run

RUN = ["+robot=icub", "+task=reach", "task.trials=16", "task.duration_s=4", "algorithm.generations=14"]


def _start(args, cwd):
    return subprocess.Popen([sys.executable, "-m", "farsa", *args], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _wait_for_generation(run_dir, generation, process, timeout=300):
    log = run_dir / "farsa.log"
    deadline = time.time() + timeout
    while time.time() < deadline and process.poll() is None:
        if log.is_file() and f"gen {generation}/" in log.read_text():
            return
        time.sleep(0.02)
    raise AssertionError(f"the run never reached generation {generation}")


def _small_reach(engine, trials, duration, *extra):
    return farsa.compile(farsa.compose(["+robot=icub", "+task=reach", f"task.trials={trials}", f"task.duration_s={duration}",
                                        f"engine={engine}", *extra]))


def _trajectory(run_dir):
    run = open_run(run_dir)
    return run.generations["best"].tolist(), run.best_genome()


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    where = tmp_path_factory.mktemp("whole")
    result = run_farsa(RUN + [f"hydra.run.dir={where / 'run'}"], cwd=where)
    assert result.returncode == 0, result.stderr[-2000:]
    return _trajectory(where / "run")


def _records(run_dir):
    """Every generation's record (wall time aside) and the final genome."""
    run = open_run(run_dir)
    return run.generations.drop(columns=["wall_s"]).to_dict("records"), run.best_genome()


# the GA on the kinematic engine; CMA-ES on MuJoCo physics with a curriculum that moves every generation
KILLED = {
    "steady_state-kinematic": (RUN, 7),
    "cmaes-dynamic-curriculum": (["+robot=icub", "+task=reach_grasp", "algorithm=cmaes", "algorithm.population=6",
                                  "algorithm.generations=7", "task.trial_steps=12", "task.hold_steps=2",
                                  "task.curriculum.advance_at=[0,0,0,0,0,0]", "task.curriculum.trials=[1,2,3,4,5,6,7]"], 3),
    # MAP-Elites through pyribs: its archive rebuilt from the checkpoint's arrays each generation
    "map_elites-kinematic2d": (["+robot=khepera", "+task=phototaxis", "algorithm=map_elites", "algorithm.generations=10",
                                "task.duration_s=4"], 5),
    # CMA-ME: each emitter's CMA-ES set back on pyribs's objects from the checkpoint's arrays
    "cma_me-kinematic2d": (["+robot=khepera", "+task=phototaxis", "algorithm=cma_me", "algorithm.generations=10",
                            "task.duration_s=4"], 5),
    "novelty-kinematic2d": (["+robot=khepera", "+task=phototaxis", "algorithm=novelty", "algorithm.generations=10",
                             "task.duration_s=4"], 5),
    # issue 27's must-show, as a user types it: MAP-Elites on the grasp, killed after its first generation
    "map_elites-grasp-dynamic": (["+robot=icub", "+task=reach_grasp", "algorithm=map_elites", "algorithm.generations=3"], 1),
}
SLOW_CASES = ("novelty-kinematic2d", "map_elites-grasp-dynamic")


# every other algorithm, its state checkpointed as it is: slow checks
SLOW_KILLED = ("generational", "xnes", "openai_es", "nsga2", "backprop")
KILLED |= {f"{name}-kinematic": (RUN + [f"algorithm={name}"], 7) for name in SLOW_KILLED}


@pytest.mark.parametrize("case", [pytest.param(c, marks=pytest.mark.slow) if c.split("-")[0] in SLOW_KILLED or c in SLOW_CASES else c
                                  for c in KILLED])
def test_kill_9_then_resume_is_bit_identical(tmp_path, case):
    args, kill_after = KILLED[case]
    whole = run_farsa(args + [f"hydra.run.dir={tmp_path / 'whole'}"], cwd=tmp_path)
    assert whole.returncode == 0, whole.stderr[-2000:]
    run_dir = tmp_path / "run"
    process = _start(args + [f"hydra.run.dir={run_dir}"], tmp_path)
    _wait_for_generation(run_dir, kill_after, process)
    time.sleep(random.Random(case).uniform(0.0, 0.3))  # mid-generation, or mid-checkpoint; the same each run
    process.send_signal(signal.SIGKILL)
    process.wait()
    expected, expected_genome = _records(tmp_path / "whole")
    torn, _ = _records(run_dir)  # the torn log is readable up to its last flush: exactly the generations done
    checkpointed = checkpoint.load(run_dir)["generation"] + 1
    assert len(torn) >= kill_after and len(torn) - checkpointed in (0, 1)  # 1: killed between the flush and the checkpoint
    assert torn == expected[:len(torn)]
    resumed = run_farsa(args + ["resume=true", f"hydra.run.dir={run_dir}"], cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    records, genome = _records(run_dir)
    assert records == expected
    np.testing.assert_array_equal(genome, expected_genome)
    replays = [sorted(p.name for p in (d / "replays").glob("*.mcap")) for d in (run_dir, tmp_path / "whole")]
    assert replays[0] == replays[1] and replays[0]
    if "curriculum" in case:
        assert [r["trials"] for r in records] == [2, 3, 4, 5, 6, 7, 7]  # it moved, through the kill
    if case.startswith(("map_elites", "cma_me", "novelty")):  # the archive, generation by generation, as if never killed
        assert open_run(run_dir).archives == open_run(tmp_path / "whole").archives


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_sigterm_or_sigint_stops_at_a_safe_point_and_resume_finishes(tmp_path, uninterrupted, signum):
    run_dir = tmp_path / "run"
    process = _start(RUN + [f"hydra.run.dir={run_dir}"], tmp_path)
    _wait_for_generation(run_dir, 3, process)
    process.send_signal(signum)
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == 128 + signum and "resume" in stderr
    with open(run_dir / "run.mcap", "rb") as stream:  # finished: indexed, with a summary
        assert make_reader(stream).get_summary() is not None
    assert not open_run(run_dir).torn
    done = len(open_run(run_dir).generations)
    shorter = run_farsa(RUN[:-1] + ["algorithm.generations=1", "resume=true", f"hydra.run.dir={run_dir}"], cwd=tmp_path)
    assert shorter.returncode == 2 and f"has already run {done} generations" in shorter.stderr  # no run ends in its past
    assert shorter.stderr.count("\n") == 1 and len(open_run(run_dir).generations) == done
    resumed = run_farsa(RUN + ["resume=true", f"hydra.run.dir={run_dir}"], cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    assert (run_dir / "run.part01.mcap").is_file()
    best, genome = _trajectory(run_dir)
    assert best == uninterrupted[0]
    np.testing.assert_array_equal(genome, uninterrupted[1])


def test_resume_refuses_a_changed_config_and_a_finished_run(tmp_path):
    run_dir = tmp_path / "run"
    assert run_farsa(RUN[:-1] + ["algorithm.generations=2", f"hydra.run.dir={run_dir}"], cwd=tmp_path).returncode == 0
    changed = run_farsa(RUN[:-1] + ["algorithm.generations=4", "task.trials=17", "resume=true", f"hydra.run.dir={run_dir}"],
                        cwd=tmp_path)
    assert changed.returncode == 2 and "differs on task.trials (16 -> 17)" in changed.stderr
    done = run_farsa(RUN[:-1] + ["algorithm.generations=2", "resume=true", f"hydra.run.dir={run_dir}"], cwd=tmp_path)
    assert done.returncode == 2 and "already finished 2 generations" in done.stderr
    longer = run_farsa(RUN[:-1] + ["algorithm.generations=3", "resume=true", f"hydra.run.dir={run_dir}"], cwd=tmp_path)
    assert longer.returncode == 0, longer.stderr[-2000:]
    assert open_run(run_dir).generations["generation"].tolist() == [0, 1, 2]


def test_a_run_from_before_a_component_gained_options_resumes(tmp_path):
    run_dir = tmp_path / "run"
    assert run_farsa(RUN[:-1] + ["algorithm.generations=2", f"hydra.run.dir={run_dir}"], cwd=tmp_path).returncode == 0
    state = checkpoint.load(run_dir)
    older = OmegaConf.create(state["config"])  # as saved before the layered network had Evonet's options
    for key in ("recurrent_hidden", "recurrent_motors", "input_to_motors", "hidden_bias", "motor_bias", "motor_neuron"):
        del older.network[key]
    checkpoint.save(run_dir, state | {"config": OmegaConf.to_yaml(older)})
    resumed = run_farsa(RUN[:-1] + ["algorithm.generations=3", "resume=true", f"hydra.run.dir={run_dir}"], cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    # an option given away from its default is still a change
    state = checkpoint.load(run_dir)
    checkpoint.save(run_dir, state | {"config": OmegaConf.to_yaml(older)})
    changed = run_farsa(RUN[:-1] + ["algorithm.generations=4", "network.recurrent_hidden=true", "resume=true",
                                    f"hydra.run.dir={run_dir}"], cwd=tmp_path)
    assert changed.returncode == 2 and "network.recurrent_hidden (False -> True)" in changed.stderr


def _inside_the_last_chunk(path) -> int:
    """A byte offset halfway through the chunk that holds the post-evaluation (after the generations' chunks)."""
    from mcap.records import Channel, Message
    from mcap.stream_reader import StreamReader

    topics, ends = {}, {}
    with open(path, "rb") as stream:
        for record in StreamReader(stream, skip_magic=False).records:
            if isinstance(record, Channel):
                topics[record.id] = record.topic
            elif isinstance(record, Message):  # read a chunk at a time: tell() is the end of its chunk
                ends[topics[record.channel_id]] = stream.tell()
    return (ends["/farsa/best"] + ends["/farsa/post_evaluation"]) // 2


def test_a_torn_log_is_read_and_recovered(tmp_path):
    run_dir = tmp_path / "run"
    assert run_farsa(RUN[:-1] + ["algorithm.generations=3", f"hydra.run.dir={run_dir}"], cwd=tmp_path).returncode == 0
    whole = (run_dir / "run.mcap").read_bytes()
    torn_dir = tmp_path / "torn"
    torn_dir.mkdir()
    (torn_dir / "run.mcap").write_bytes(whole[:_inside_the_last_chunk(run_dir / "run.mcap")])  # it and the summary are gone
    run = open_run(torn_dir)
    assert run.torn and run.generations["generation"].tolist() == [0, 1, 2]
    result = subprocess.run([sys.executable, "-m", "farsa.recover", str(torn_dir / "run.mcap")], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    with open(torn_dir / "run.mcap", "rb") as stream:
        reader = make_reader(stream)
        assert reader.get_summary().statistics.message_count == sum(len(v) for v in run.messages.values())
        assert {m.name for m in reader.iter_metadata()} >= {"farsa.config", "farsa.versions"}
    assert (torn_dir / "run.mcap.torn").is_file()
    assert not open_run(torn_dir).torn


@pytest.mark.parametrize("engine", ["kinematic", "dynamic"])
def test_a_nan_in_one_simulation_ends_only_its_trial(engine):
    experiment = _small_reach(engine, 6, 2, *(["engine.fused=false"] if engine == "kinematic" else []))
    params = np.random.default_rng(0).uniform(-5, 5, (3, 46))
    trials = experiment.training_trials(np.random.default_rng(1))
    _, clean, _ = experiment.evaluate(params, trials)
    step = experiment.network.step

    def poisoned(inputs):
        out = step(inputs).copy()
        out[0] = np.nan  # individual 0, trial 0
        return out

    experiment.network.step = poisoned
    _, per_trial, details = experiment.evaluate(params, trials)
    assert details["unstable"].sum() == 1 and details["unstable"][0, 0]
    assert per_trial[0, 0] == experiment.task.worst_trial_fitness
    np.testing.assert_array_equal(per_trial.ravel()[1:], clean.ravel()[1:])


def test_a_nan_in_the_fused_loop_ends_only_its_trials():
    experiment = _small_reach("kinematic", 6, 2)  # engine.fused: whole trials in one compiled loop
    params = np.random.default_rng(0).uniform(-5, 5, (3, 46))
    trials = experiment.training_trials(np.random.default_rng(1))
    _, clean, _ = experiment.evaluate(params, trials)
    trials["targets"][2] = np.nan  # trial 2's sensor reads NaN, and so do its motors, for every individual
    _, per_trial, details = experiment.evaluate(params, trials)
    assert details["unstable"].sum() == 3 and details["unstable"][:, 2].all()
    assert (per_trial[:, 2] == experiment.task.worst_trial_fitness).all()
    np.testing.assert_array_equal(np.delete(per_trial, 2, axis=1), np.delete(clean, 2, axis=1))


def test_mujoco_resetting_a_blown_up_simulation_ends_only_its_trial_and_is_counted():
    from farsa.evolution import _generation

    experiment = _small_reach("dynamic", 4, 2)
    algorithm = experiment.make_algorithm()
    state = algorithm.init(np.random.SeedSequence(3))
    evaluate = experiment.evaluate

    def blow_up(step, sim, inputs, outputs):  # simulation 5 (individual 1, trial 1) flung at 1e12 rad/s
        if step == 3:
            sim.qvel[5] = 1e12
            blow_up.time = float(sim.time[5])

    def unstable(params, trials, **options):
        fitness, per_trial, details = evaluate(params, trials, observer=blow_up, **options)
        blow_up.after = float(experiment.simulation.time[5])
        return fitness, per_trial, details

    experiment.evaluate = unstable
    _, _, stats, _ = _generation(experiment, algorithm, state, experiment.task.initial_curriculum(), 1, 0, None)
    assert blow_up.after < blow_up.time  # MuJoCo reset it (its clock restarted) and it stepped no more
    assert stats["unstable_trials"] == 1
    experiment.evaluate = evaluate
    params, _ = algorithm.ask(state)
    trials = experiment.training_trials(np.random.default_rng(0))
    _, clean, _ = experiment.evaluate(params, trials)
    experiment.evaluate = unstable
    _, per_trial, details = experiment.evaluate(params, trials)
    assert details["unstable"].sum() == 1 and details["unstable"][1, 1]
    assert per_trial[1, 1] == experiment.task.worst_trial_fitness
    assert np.delete(per_trial.ravel(), 5).tolist() == np.delete(clean.ravel(), 5).tolist()


@pytest.mark.parametrize("launcher", [[], SUBMITIT])
def test_a_failing_sweep_job_does_not_stop_the_others(tmp_path, launcher):
    result = run_farsa(["-m"] + RUN[:-1] + ["algorithm.generations=1", "algorithm.mutation_rate=0.05,1.5"] + launcher,
                       cwd=tmp_path)
    assert result.returncode == 1
    assert "1 sweep job(s) failed" in result.stderr and "algorithm.mutation_rate must be >= 0 and <= 1, got 1.5" in result.stderr
    jobs = sorted(p for p in tmp_path.glob("outputs/multirun/*/*/*") if p.is_dir() and p.name.isdigit())  # not .submitit
    assert (jobs[0] / "run.mcap").is_file() and (jobs[1] / "FAILED").is_file()
    assert "mutation_rate" in (jobs[1] / "farsa.log").read_text()


def test_logs_and_checkpoints_hold_no_pickles(tmp_path):
    from mcap_protobuf.decoder import DecoderFactory

    run_dir = tmp_path / "run"
    overrides = RUN[:-1] + ["algorithm=cmaes", "algorithm.generations=2"]
    assert run_farsa(overrides + [f"hydra.run.dir={run_dir}"], cwd=tmp_path).returncode == 0
    with np.load(run_dir / "checkpoint.npz", allow_pickle=False) as stored:  # raises on an object array
        arrays = {name: stored[name] for name in stored.files}  # every array loads without pickle
    # the algorithm's state itself, not a history to replay: pycma's covariance over the 46 parameters
    assert arrays["algorithm/es/sm.C"].shape == (46, 46) and not any("history" in name for name in arrays)
    assert all(a.dtype != object for a in arrays.values())
    protobuf = DecoderFactory()
    logs = [run_dir / "run.mcap", *sorted((run_dir / "replays").glob("*.mcap"))]
    assert len(logs) >= 2
    decoded = 0
    for path in logs:  # every message is JSON or protobuf and decodes; every attachment is text
        with open(path, "rb") as stream:
            reader = make_reader(stream)
            for schema, channel, message in reader.iter_messages():
                if channel.message_encoding == "json":
                    json.loads(message.data)
                else:
                    assert channel.message_encoding == "protobuf", channel
                    protobuf.decoder_for("protobuf", schema)(message.data)
                decoded += 1
            for attachment in reader.iter_attachments():
                text = attachment.data.decode("utf-8")
                if attachment.name == "model.xml":  # the compiled world, as it ran
                    assert mujoco.MjModel.from_xml_string(text).nu == 6
            if path.name == "run.mcap":
                meta = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
                given = json.loads(meta["farsa.overrides"]["json"])
                assert set(overrides[2:]) <= set(given) and "+experiment=icub_reach" in given  # what the user typed, preset made explicit
                assert {a.name for a in reader.iter_attachments()} == {"model.xml"}
    assert decoded > 100


@pytest.mark.parametrize("engine", ["kinematic", "dynamic"])
def test_results_do_not_depend_on_the_batch(engine):
    experiment = _small_reach(engine, 10, 3)
    params = np.random.default_rng(0).uniform(-5, 5, (6, 46))
    trials = experiment.training_trials(np.random.default_rng(1))
    together = experiment.evaluate(params, trials)[0]
    alone = np.array([experiment.evaluate(params[i:i + 1], trials)[0][0] for i in range(6)])
    split = np.concatenate([experiment.evaluate(params[:2], trials)[0], experiment.evaluate(params[2:], trials)[0]])
    np.testing.assert_array_equal(together, alone)
    np.testing.assert_array_equal(together, split)


def test_action_test_reads_a_torn_log(tmp_path):
    run_dir = tmp_path / "run"
    assert run_farsa(RUN[:-1] + ["algorithm.generations=2", f"hydra.run.dir={run_dir}"], cwd=tmp_path).returncode == 0
    whole = (run_dir / "run.mcap").read_bytes()
    (run_dir / "run.mcap").write_bytes(whole[: int(len(whole) * 0.85)])
    tested = run_farsa(["+robot=icub", "+task=reach", "action=test", f"test.run={run_dir}", f"hydra.run.dir={tmp_path / 't'}"],
                       cwd=tmp_path)
    assert tested.returncode == 0 and "reached_percent" in tested.stdout, tested.stderr[-2000:]
