"""`python -m farsa.bench --quick`: valid JSON rows, and the relations the docs state between them (concepts/engines.md)."""

import importlib.util
import json
import subprocess
import sys

import pytest
from conftest import ONE_RAY


@pytest.mark.slow
@ONE_RAY  # its Ray rows start a cluster
def test_bench_quick_writes_json_rows(tmp_path):
    out = tmp_path / "bench.json"
    result = subprocess.run([sys.executable, "-m", "farsa.bench", "--quick", "--out", str(out)],
                            capture_output=True, text=True, timeout=1500)  # a loaded machine takes 10 min
    assert result.returncode == 0, result.stderr[-2000:]
    rows = json.loads(out.read_text())
    cases = {row["case"] for row in rows}
    assert {"reach-kinematic", "reach-dynamic", "reach_grasp-dynamic", "reach_grasp-dynamic+early-end",
            "icub_reach-gym-vector-env", "icub_reach_grasp-gym-vector-env"} <= cases
    assert {row["threads"] for row in rows} >= {1}
    for row in rows:
        if row["case"] == "reach_grasp-contact":
            assert row["x_real_time"] > 0 and row["held"] == 40
            continue
        if row["case"] == "reach_grasp-physics-shares":  # the replay is farsa's own trajectory
            assert row["held_replayed"] == 40, row
            # contacts are a real share of a grasp step (2.2x without them measured), but far from all of it
            assert 1.2 < row["ratio_no_contacts"] < 10 and row["ratio_no_constraints"] > 1.2, row
            continue
        if row["case"].endswith("-gym-vector-env"):  # one call a step costs about what farsa's step loop does
            assert row["ratio_vs_step_loop"] > 0.5, row  # 0.85-1.0 measured
            continue
        if row["case"].endswith("+ray-2-workers"):  # where the cluster extra is installed
            assert row["x_real_time"] > 0 and row["ratio_vs_local"] > 0.2, row  # 0.7-0.8 measured, 0.3 under load
            continue
        assert {"case", "batch", "threads", "x_real_time", "ratio_vs_raw", "ratio_vs_loop"} <= set(row)
        assert row["x_real_time"] > 0 and row["ratio_vs_raw"] > 0
        if "kinematic" in row["case"]:
            assert row["ratio_vs_loop"] > 1, row  # a batch beats one individual at a time
        else:  # the same physics: farsa's sensors, network and actuators add little to it
            # (0.6-1.4 measured; a farsa that doubled the cost of a step would fall below 0.5)
            assert row["ratio_vs_replay"] > 0.5, row
    if importlib.util.find_spec("ray") is not None:
        assert {"reach-kinematic+ray-2-workers", "reach_grasp-dynamic+ray-2-workers"} <= cases
    assert "full reaching replication" in result.stdout and "one compiled loop" in result.stdout and "ended once the ball is lost" in result.stdout
    assert "without contacts" in result.stdout
    steps_run = {(row["case"], row["threads"]): row.get("steps_run") for row in rows}
    for threads in {row["threads"] for row in rows}:
        assert steps_run["reach_grasp-dynamic", threads] == 1  # run to the end
        assert steps_run["reach_grasp-dynamic+early-end", threads] < 1  # random arms knock balls off the table
    speed = {(row["case"], row["threads"]): row["x_real_time"] for row in rows}
    for threads in {row["threads"] for row in rows}:
        # the kinematic engines against MuJoCo physics on the same case: by far the faster
        assert speed["reach-kinematic", threads] > 3 * speed["reach-dynamic", threads]
        # whole trials in one compiled loop against the step loop, on the same case
        # (1.3-2.6x measured on 4 s trials; a fused loop that fell back to the step loop would be 1x)
        assert speed["reach-kinematic+early-end", threads] > 1.15 * speed["reach-kinematic+early-end+step-loop", threads]
        assert speed["discrimination-kinematic2d", threads] > 3 * speed["discrimination-dynamic", threads]
        # an evolved population's arms settle later than random ones (77 % of the steps against 38 % measured)
        assert steps_run["reach-kinematic+early-end+evolved", threads] > steps_run["reach-kinematic+early-end", threads]
    assert "an evolved population" in result.stdout


def test_compare_prints_each_rows_rate_against_an_earlier_run(tmp_path):
    from farsa import bench

    old = tmp_path / "old.json"
    old.write_text(json.dumps([{"case": "reach-kinematic", "threads": 1, "x_real_time": 200.0},
                               {"case": "reach-kinematic", "threads": 2, "x_real_time": 400.0}]))
    rows = [{"case": "reach-kinematic", "threads": 1, "x_real_time": 300.0},
            {"case": "reach-kinematic", "threads": 2, "x_real_time": 200.0},
            {"case": "reach-dynamic", "threads": 1, "x_real_time": 10.0}]
    lines = bench.compare(rows, str(old))
    assert any("reach-kinematic" in line and "1 thread(s): 1.50x" in line for line in lines)
    assert any("reach-kinematic" in line and "2 thread(s): 0.50x" in line for line in lines)
    assert any("reach-dynamic" in line and "new" in line for line in lines)


def test_compare_refuses_an_unreadable_file_before_measuring(tmp_path):
    broken = tmp_path / "old.json"
    broken.write_text("{not json")
    result = subprocess.run([sys.executable, "-m", "farsa.bench", "--compare", str(broken)], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr.count("\n") == 1 and str(broken) in result.stderr



def test_only_runs_the_named_rows_and_a_wrong_name_is_one_line(tmp_path):
    wrong = subprocess.run([sys.executable, "-m", "farsa.bench", "--only", "aggregation-kinematic"], capture_output=True, text=True,
                           timeout=120)
    assert wrong.returncode == 2 and wrong.stderr.count("\n") == 1, wrong.stderr
    assert "no such row (did you mean 'aggregation-kinematic2d'?)" in wrong.stderr
    out = tmp_path / "bench.json"
    result = subprocess.run([sys.executable, "-m", "farsa.bench", "--quick", "--only", "aggregation-kinematic2d", "--out", str(out)],
                            capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stderr[-2000:]
    assert {row["case"] for row in json.loads(out.read_text())} == {"aggregation-kinematic2d"}
    assert "physics while 40 hands" not in result.stdout  # the grasp, Ray and GPU extras are not run
