"""Analysis over MCAP logs: the reader API, replays, the scripts, lesions and clamps."""

import json
import pathlib
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from conftest import QUICK, run_farsa
from farsa.analysis import open_run, open_sweep
from farsa.replay import read_replay

REACH = ["+robot=icub", "+task=reach"]


@pytest.fixture(scope="module")
def reach_run(tmp_path_factory):
    base = tmp_path_factory.mktemp("reach")
    result = run_farsa(REACH + QUICK + [f"hydra.run.dir={base / 'run'}"], cwd=base)
    assert result.returncode == 0, result.stderr[-2000:]
    return base / "run"


@pytest.fixture(scope="module")
def reach_sweep(tmp_path_factory):
    """The four conditions of the paper's Figure 2, one short replication each."""
    base = tmp_path_factory.mktemp("sweep")
    result = run_farsa(["-m"] + REACH + QUICK + ["algorithm.generations=1", "task.encoding=steady,unsteady",
                                                 "task.incremental=false,true", f"hydra.sweep.dir={base / 'sweep'}"], cwd=base)
    assert result.returncode == 0, result.stderr[-2000:]
    return base / "sweep"


@pytest.fixture(scope="module")
def grasp_sweep(tmp_path_factory):
    base = tmp_path_factory.mktemp("grasp")
    result = run_farsa(["-m", "+robot=icub", "+task=reach_grasp", "algorithm.generations=2", "task.trial_steps=30",
                        "task.post_evaluation_trials=6", "seed=1,2", f"hydra.sweep.dir={base / 'sweep'}"], cwd=base)
    assert result.returncode == 0, result.stderr[-2000:]
    return base / "sweep"


def analysis(*args):
    result = subprocess.run([sys.executable, "-m", "farsa.analysis", *map(str, args)], capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stderr[-2000:]
    return result.stdout.strip().splitlines()


def assert_picture(path) -> list[dict]:
    """The PNG is a real picture; returns what it plots (its JSON beside it: lines, points, bars per axes)."""
    from PIL import Image

    image = np.asarray(Image.open(path).convert("RGB"))
    assert image.shape[0] > 100 and image.shape[1] > 100
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 10  # not blank, not one colour
    return json.loads(pathlib.Path(path).with_suffix(".json").read_text())


def line(axes: dict, label: str) -> dict:
    found = [entry for entry in axes["lines"] if entry["label"] == label]
    assert len(found) == 1, [entry["label"] for entry in axes["lines"]]
    return found[0]


def test_open_run_reads_generations_genomes_post_evaluation_and_replays(reach_run):
    run = open_run(reach_run)
    generations = run.generations
    assert generations["generation"].tolist() == [0, 1]
    assert {"best", "mean", "min", "std", "evaluations", "wall_s"} <= set(generations.columns)
    assert run.best_genome(generation=0).shape == (46,)
    assert run.config.task.name == "reach" and run.post_evaluation["targets"] == 2304
    assert [p.name for p in run.replays][-1] == "gen00001_trial000.mcap"  # the last generation is always recorded


def test_open_sweep_has_one_row_per_job_with_its_overrides(reach_sweep):
    jobs = open_sweep(reach_sweep).jobs
    assert len(jobs) == 4
    assert sorted(zip(jobs["task.encoding"], jobs["task.incremental"])) == [
        ("steady", False), ("steady", True), ("unsteady", False), ("unsteady", True)]
    assert set(jobs["status"]) == {"finished"} and jobs["post.reached_percent"].between(0, 100).all()


def test_open_sweep_lists_failed_jobs_too(reach_sweep, tmp_path):
    import shutil

    sweep = tmp_path / "sweep"
    shutil.copytree(reach_sweep, sweep)
    (sweep / "4").mkdir()
    (sweep / "4" / "FAILED").write_text("FarsaError: something broke")
    jobs = open_sweep(sweep).jobs
    assert jobs["job"].tolist() == ["0", "1", "2", "3", "4"]
    assert jobs["status"].tolist() == ["finished"] * 4 + ["failed"]


def test_a_replay_round_trips_and_its_frames_are_consistent(reach_run):
    from mcap.reader import make_reader
    from mcap_protobuf.decoder import DecoderFactory

    from farsa.runs.rerun import rebuild

    run = open_run(reach_run)
    path = run.replays[0]
    replay = read_replay(path)
    # the first generation's best is its champion: the replay scores its trial 0 as evolution did
    assert replay.fitness == pytest.approx(run.best[0]["trials"]["fitness"][0], abs=1e-6)
    assert replay.info["generation"] == 0 and replay.info["start_ns"] == run.start_ns
    steps = len(replay.time)
    assert replay.qpos.shape == (steps, 6) and replay.sensors.shape == (steps, 3) and replay.motors.shape == (steps, 6)

    model = rebuild(run).model
    data = mujoco.MjData(model)
    schemas, transforms, entities, joint_msgs = {}, [], [], 0
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for schema, channel, message, decoded in reader.iter_decoded_messages(topics=["/tf", "/farsa/scene", "/joints"]):
            schemas[channel.topic] = schema.name
            if channel.topic == "/tf":
                transforms.append((message.log_time, decoded))
            elif channel.topic == "/farsa/scene":
                entities = [e.frame_id for e in decoded.entities]
            else:
                joint_msgs += 1
    assert schemas == {"/tf": "foxglove.FrameTransforms", "/farsa/scene": "foxglove.SceneUpdate",
                       "/joints": "foxglove.JointStates"}
    bodies = replay.info["bodies"]
    assert len(transforms) == steps == joint_msgs and set(entities) <= set(bodies[1:])
    for k in (0, steps // 2, steps - 1):
        log_time, message = transforms[k]
        assert log_time == run.start_ns + round((replay.time[k] - replay.time[0]) * 1e9)
        data.qpos[:] = replay.qpos[k]
        data.mocap_pos[:] = replay.mocap_pos[k]
        mujoco.mj_kinematics(model, data)
        assert [t.child_frame_id for t in message.transforms] == bodies[1:]
        for body, t in enumerate(message.transforms, start=1):
            assert np.allclose([t.translation.x, t.translation.y, t.translation.z], data.xpos[body], atol=1e-9)


def test_fitness_plots_a_run_and_a_sweep(reach_run, reach_sweep):
    generations = open_run(reach_run).generations
    [axes] = assert_picture(analysis("fitness", reach_run)[-1])
    assert line(axes, "best")["y"] == generations["best"].tolist() and line(axes, "mean")["y"] == generations["mean"].tolist()
    assert line(axes, "best")["x"] == [1, 2]  # generations, counted from 1
    out = analysis("fitness", reach_sweep, "--out", reach_sweep / "f.png")
    assert out[-1] == str(reach_sweep / "f.png")
    [axes] = assert_picture(out[-1])
    bests = {entry["label"]: entry["y"] for entry in axes["lines"] if entry["label"].endswith(" best")}
    jobs = open_sweep(reach_sweep).jobs  # one condition per job here: each curve is its job's per-generation best
    assert len(bests) == 4 and sorted(y[0] for y in bests.values()) == sorted(jobs["best"].tolist())


def test_reach_accuracy_draws_figure_2(reach_sweep):
    out = analysis("reach-accuracy", reach_sweep)
    assert any(row.startswith("steady, incremental: 1 run(s)") for row in out)
    box, above, side = assert_picture(out[-1])
    reached = sorted(run.post_evaluation["reached_percent"] for run in open_sweep(reach_sweep).runs.values())
    assert sorted(point[1] for points in box["points"] for point in points) == pytest.approx(reached)  # one dot a run
    assert len(above["points"][0]) == len(side["points"][0]) == 2304  # every target on both maps


def test_grasp_success_writes_table_2_and_the_components(grasp_sweep):
    out = analysis("grasp-success", grasp_sweep)
    table, picture, areas = out[-3:]
    text = open(table).read()
    assert "| success % | held 5 s % | lifted % | held lowered % | palm spread cm |" in text
    rows = [row for row in text.splitlines() if row.startswith("| ") and row[2].isdigit()]
    assert [row.split("|")[2].strip() for row in rows] == ["1", "2"]  # one row per replication, with its seed
    [axes] = assert_picture(picture)
    runs = list(open_sweep(grasp_sweep).runs.values())
    figures = assert_picture(areas)  # per replication: rates, palm ends, touches, by area
    assert len(figures) == 3 * len(runs)
    for run, (rates, palms, touches) in zip(runs, zip(*[iter(figures)] * 3)):
        by_area = run.post_evaluation["by_area"]
        ends = sorted([a["palm y cm"], a["palm x cm"]] for a in by_area)
        np.testing.assert_allclose(sorted(map(list, palms["points"][1])), ends)
        assert len(rates["bars"]) == 4 * len(by_area) and len(touches["bars"]) == 4 * len(by_area)  # 4 rates; fingers, palm, arm, body
    for key in ("D", "T", "O", "C", "Q", "G"):  # each component: the mean over the champions' trials, per generation
        plotted = [entry for entry in axes["lines"] if entry["label"].startswith(f"{key}:")]
        expected = np.mean([[np.mean(b["trials"][key]) for b in run.best] for run in runs], axis=0)
        assert len(plotted) == 1 and plotted[0]["y"] == pytest.approx(expected.tolist())


def test_neurons_plots_every_layer(reach_run):
    from farsa.runs.rerun import trajectory

    out = analysis("neurons", reach_run, "--trial", "1")
    assert out[-1].endswith("neurons_gen00001_trial001.png")
    sensors, hidden, motors = assert_picture(out[-1])
    path = trajectory(open_run(reach_run), None, 1)
    assert [len(layer["lines"]) for layer in (sensors, hidden, motors)] == [3, 4, 6]
    for layer, values in ((sensors, path.sensors), (hidden, path.hidden), (motors, path.motors)):
        for i, entry in enumerate(layer["lines"]):
            assert entry["y"] == pytest.approx(values[1:, i].tolist())


def test_replay_renders_a_video_that_moves(reach_run, tmp_path):
    import imageio.v2 as imageio

    out = analysis("replay", reach_run, "--generation", "0", "--out", tmp_path / "video.mp4")
    frames = [frame for frame in imageio.get_reader(out[-1])]
    assert len(frames) > 10 and frames[0].shape == (480, 640, 3)
    assert all(len(np.unique(f[::8, ::8].reshape(-1, 3), axis=0)) > 10 for f in frames[::10])
    assert np.abs(frames[0].astype(int) - frames[-1].astype(int)).mean() > 0.5  # the arm moved
    sky = frames[0][20:60, 200:440].reshape(-1, 3).mean(axis=0)  # above the robot: the sky, not black
    assert sky[2] > 150 and sky[2] > sky[0] + 20


def test_the_replays_world_is_readable_and_moves_as_the_run_did(reach_run):
    import mujoco

    from farsa.analysis.video import readable
    from farsa.runs.rerun import rebuild

    experiment = rebuild(open_run(reach_run))
    model, shown = experiment.model, readable(experiment.xml)
    assert (shown.nq, shown.nbody, shown.nmocap) == (model.nq, model.nbody, model.nmocap)
    floor = shown.geom("farsa_floor")
    assert shown.geom_type[floor.id] == mujoco.mjtGeom.mjGEOM_PLANE and shown.geom_contype[floor.id] == 0 == shown.geom_conaffinity[floor.id]
    assert shown.site("target").size[0] == 0.025 and shown.site("target").rgba[3] == 1.0  # no longer a speck
    assert shown.nlight == 1 and shown.light_castshadow[0]


def test_lesion_script_plots_every_neuron(reach_run):
    out = analysis("lesion", reach_run, "--layers", "hidden,motor")
    png, md = out[-2], out[-1]
    [axes] = assert_picture(png)
    rows = [row.split("|") for row in open(md).read().splitlines()[3:]]
    assert [row[1].strip() for row in rows] == [f"hidden.{i}" for i in range(4)] + [f"motor.{i}" for i in range(6)]
    assert axes["bars"] == pytest.approx([float(row[4]) for row in rows], rel=1e-3, abs=1e-3)  # a bar per lesion: its drop


def test_lesions_change_only_what_they_cut(reach_experiment):
    experiment, network = reach_experiment, reach_experiment.network
    genome = np.random.default_rng(3).uniform(-5, 5, experiment.num_parameters)
    labels = [network.labels[i] for i in np.flatnonzero(network.free)]
    for k in range(network.n_out):
        genome[labels.index(f"w_hidden_out[2,{k}]")] = 0.0  # hidden 2 reaches no motor
        genome[labels.index(f"w_hidden_out[1,{k}]")] = 5.0  # hidden 1 drives every motor hard
    trials = {"targets": experiment.task.reachable_targets[::16]}
    baseline = experiment.post_evaluate(genome, trials)
    try:
        network.set_clamp({"hidden.2": 0.0})
        silent = experiment.post_evaluate(genome, trials)
        network.set_clamp({"hidden.1": 0.0})
        cut = experiment.post_evaluate(genome, trials)
    finally:
        network.set_clamp({})
    assert silent["distances_m"] == baseline["distances_m"]
    assert cut["distances_m"] != baseline["distances_m"]


def test_action_test_applies_lesions_and_clamps(reach_run, tmp_path):
    base = REACH + ["action=test", f"test.run={reach_run}"]
    plain = run_farsa(base + [f"hydra.run.dir={tmp_path / 'plain'}"], cwd=tmp_path)
    clamped = run_farsa(base + ["test.clamp={motor.0: 1.0, motor.2: 0.0}", f"hydra.run.dir={tmp_path / 'clamped'}"], cwd=tmp_path)
    assert plain.returncode == 0 and clamped.returncode == 0, clamped.stderr[-2000:]
    before, after = (open_run(tmp_path / d).post_evaluation for d in ("plain", "clamped"))
    assert after["clamp"] == {"motor.0": 1.0, "motor.2": 0.0} and after["distances_m"] != before["distances_m"]
    bad = run_farsa(base + ["test.lesion=[hidden.7]", f"hydra.run.dir={tmp_path / 'bad'}"], cwd=tmp_path)
    assert bad.returncode == 2 and bad.stderr.strip().splitlines()[-1] == \
        "farsa: error: cannot clamp 'hidden.7': use sensor.<0..2>, hidden.<0..3> or motor.<0..5>"
    both = run_farsa(base + ["test.lesion=[motor.1]", "test.clamp={motor.1: 0.5}"], cwd=tmp_path)
    assert both.returncode == 2 and "both lesioned and clamped" in both.stderr


def test_analysis_errors_are_one_line(tmp_path):
    result = subprocess.run([sys.executable, "-m", "farsa.analysis", "fitness", str(tmp_path / "none")],
                            capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.strip() == f"farsa.analysis fitness: error: {tmp_path / 'none'} is neither a run dir (with run.mcap) nor a sweep dir"


def _policy_replays(tmp_path, bests, **replay):
    from omegaconf import OmegaConf

    import farsa
    from farsa.replay import ReplayPolicy

    experiment = farsa.compile(farsa.compose(REACH + ["task.trials=2", "task.duration_s=0.4"]))
    trials = experiment.training_trials(np.random.default_rng(0))
    cfg = OmegaConf.create({"on_improvement": True, "at_end": True, "every": 0, "trial": 0} | replay)
    policy = ReplayPolicy(cfg, experiment, tmp_path, 0, generations=len(bests))
    for generation, best in enumerate(bests):
        policy.after_tell(generation, np.zeros(46), best, trials, {})
    return sorted(p.name for p in (tmp_path / "replays").glob("*"))


BESTS = [1.0, 2.0, 3.0, 2.0, 5.0, 1.0, 1.0, 1.0, 9.0, 1.0]


def test_replays_on_improvement_and_at_the_end(tmp_path):
    assert _policy_replays(tmp_path, BESTS) == [f"gen{g:05d}_trial000.mcap" for g in (0, 1, 2, 4, 8, 9)]


def test_replays_every_n_generations_only_when_asked(tmp_path):
    names = _policy_replays(tmp_path, BESTS, on_improvement=False, at_end=False, every=3, trial=1)
    assert names == [f"gen{g:05d}_trial001.mcap" for g in (2, 5, 8)]


def test_a_replay_on_disk_is_whole_or_absent(tmp_path, monkeypatch):
    import farsa
    from farsa.replay import record_trial, write_replay

    experiment = farsa.compile(farsa.compose(REACH + ["task.trials=2", "task.duration_s=0.4"]))
    trial = record_trial(experiment, np.zeros(46), experiment.training_trials(np.random.default_rng(0)))
    target = tmp_path / "replays" / "gen00000_trial000.mcap"

    def interrupted(self, other):  # the process dies between writing and renaming
        raise OSError("killed")

    with monkeypatch.context() as patched:
        patched.setattr(pathlib.Path, "replace", interrupted)
        with pytest.raises(OSError):
            write_replay(target, experiment.model, trial, 0)
    assert not target.exists() and target.with_suffix(".mcap.partial").exists()  # no half replay under the real name
    write_replay(target, experiment.model, trial, 0)
    assert target.exists() and not target.with_suffix(".mcap.partial").exists()
    assert read_replay(target).fitness == trial.fitness


def test_action_test_tests_the_individual_named_by_test_genome(reach_run, tmp_path):
    """test.genome: the genome on the workbench's screen, tested as it is, without the selection."""
    base = REACH + ["action=test", f"test.run={reach_run}"]
    record = open_run(reach_run)
    first = record.best[0]
    champion = run_farsa(base + ["test.genome=generation:0", f"hydra.run.dir={tmp_path / 'g0'}"], cwd=tmp_path)
    assert champion.returncode == 0, champion.stderr[-2000:]
    assert "testing generation 0 champion (test.genome=generation:0: no selection)" in champion.stdout
    logged = open_run(tmp_path / "g0").post_evaluation
    assert logged["genome"] == pytest.approx(first["genome"]) and logged["selected"] == "generation 0 champion"
    candidate = run_farsa(base + ["test.genome=candidate:3", f"hydra.run.dir={tmp_path / 'c3'}"], cwd=tmp_path)
    assert candidate.returncode == 0, candidate.stderr[-2000:]
    assert open_run(tmp_path / "c3").post_evaluation["selected"] == "final candidate 3"
    for spec, says in (("generation:999", "has no generation 999"), ("candidate:99", "has candidates 0..19"),
                       ("champion:1", "give generation:K")):
        bad = run_farsa(base + [f"test.genome={spec}"], cwd=tmp_path)
        assert bad.returncode == 2 and says in bad.stderr.strip().splitlines()[-1], bad.stderr[-500:]
        assert "Traceback" not in bad.stderr
