"""python -m farsa.study: a study's claims judged on real runs (the long runs, a sweep it launches)."""

import json
import pathlib
import subprocess
import sys

import pytest

from farsa import study
from farsa.analysis import open_run

ROOT = pathlib.Path(__file__).resolve().parent.parent
LONG_RUNS = ROOT / "outputs" / "long-runs"


def _rows(tmp_path, *args) -> dict:
    out = tmp_path / "study.json"
    assert study.main([*args, "--out", str(out)]) == 0
    return {row["id"]: row for row in json.loads(out.read_text())["claims"]}


def test_the_paper_against_the_long_runs(tmp_path, capsys):
    rows = _rows(tmp_path, "massera2014", str(LONG_RUNS))
    reach = open_run(LONG_RUNS / "reach-unsteady-urdf-farsa-ga-seed1").post_evaluation
    assert rows["reach-close-to-optimal"]["measured"] == pytest.approx(reach["reached_percent"])
    assert rows["reach-close-to-optimal"]["verdict"] == ("pass" if reach["reached_percent"] >= 90 else "falls short")
    # the pilot on the torque-limited arm judges the grasp; the springing arm's runs are withdrawn (withdrawn.md)
    withdrawn = json.loads((tmp_path / "study.json").read_text())["withdrawn"]
    assert {f"reach_grasp-pilot-seed{s}" for s in range(1, 6)} | {"reach_grasp-cma_me-seed1"} <= set(withdrawn)
    assert all(why.startswith("The springing arm") for why in withdrawn.values())
    grasp = [open_run(p).post_evaluation for p in sorted(LONG_RUNS.glob("reach_grasp-torque-pilot-seed*"))]
    if grasp:
        assert rows["grasp-best-replication"]["measured"] == pytest.approx(100 * max(p["success_rate"] for p in grasp))
        assert rows["grasp-worst-replication"]["measured"] == pytest.approx(100 * min(p["success_rate"] for p in grasp))
        assert rows["grasp-best-replication"]["verdict"].startswith("short so far (gen ")  # the pilot is below 2000
    else:
        assert rows["grasp-best-replication"]["verdict"] == "not measured"
    assert len(rows["grasp-best-replication"]["runs"]) == len(grasp)
    assert rows["reach-unsteady-beats-steady"]["verdict"] == "not measured"  # no steady run is kept
    assert rows["reach-simulation-speed"]["verdict"] == "not measured"  # no bench file given
    printed = capsys.readouterr().out
    assert "77 %" in printed and "reach-close-to-optimal" in printed


def test_a_bench_file_measures_the_speed_claims(tmp_path):
    rows = [{"case": "reach-dynamic", "threads": 1, "x_real_time": 100.0},
            {"case": "reach-dynamic", "threads": 2, "x_real_time": 900.0},  # the claim is one thread's
            {"case": "reach_grasp-dynamic", "threads": 1, "x_real_time": 3.0}]
    bench = tmp_path / "bench.json"
    bench.write_text(json.dumps(rows))
    judged = _rows(tmp_path, "massera2014", str(bench))
    assert judged["reach-simulation-speed"]["measured"] == 100.0
    assert judged["reach-simulation-speed"]["verdict"] == "falls short"  # 116x in the paper
    assert judged["grasp-simulation-speed"]["verdict"] == "pass"  # 2.6x


def test_a_sweep_of_the_wheeled_study_runs_and_is_judged(tmp_path):
    sweep_dir = tmp_path / "sweep"
    done = subprocess.run([sys.executable, "-m", "farsa.study", "wheeled", "--sweep", "examples", "seed=1,2",
                           "algorithm.generations=1", "task.trials=2", f"hydra.sweep.dir={sweep_dir}"],
                          capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    runs = sorted(p.parent for p in sweep_dir.rglob("run.mcap"))
    assert len(runs) == 2
    rows = _rows(tmp_path, "wheeled", str(sweep_dir))
    near = max(open_run(r).post_evaluation["mean_near_fraction"] for r in runs)
    row = rows["phototaxis-under-the-lamp"]
    assert row["measured"] == pytest.approx(100 * near)
    assert row["verdict"] == ("pass" if 100 * near >= 30 else "short so far (gen 1 of 8)")
    assert {r.split(":")[0] for r in row["runs"]} == {"0", "1"}
    assert rows["aggregation-spread"]["verdict"] == "not measured"


def test_sweep_commands_take_the_users_overrides_over_the_studys():
    command = study.sweep_command(study.load("massera2014"), "fig2", ["seed=1", "task.encoding=unsteady"])
    assert command[2:] == ["farsa", "-m", "+robot=icub", "+task=reach", "task.incremental=false,true", "seed=1",
                           "task.encoding=unsteady"]


@pytest.mark.parametrize("args, message", [
    (["massera2104", "x"], "no study 'massera2104' (did you mean 'massera2014'?)"),
    (["massera2014", "--sweep", "fig3"], "no sweep 'fig3' (did you mean 'fig2'?)"),
    (["massera2014", "/nowhere"], "/nowhere: no such run dir"),
    (["massera2014"], "give the runs to judge"),
])
def test_bad_input_gets_one_line(args, message, capsys):
    assert study.main(args) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
