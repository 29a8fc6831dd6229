"""`python -m farsa.bench --quick` runs and writes valid JSON (a smoke test: no thresholds)."""

import json
import subprocess
import sys

import pytest


@pytest.mark.slow
def test_bench_quick_writes_json_rows(tmp_path):
    out = tmp_path / "bench.json"
    result = subprocess.run([sys.executable, "-m", "farsa.bench", "--quick", "--out", str(out)],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-2000:]
    rows = json.loads(out.read_text())
    cases = {row["case"] for row in rows}
    assert {"reach-kinematic", "reach-dynamic", "reach_grasp-dynamic"} <= cases
    assert {row["threads"] for row in rows} >= {1}
    for row in rows:
        if row["case"] == "reach_grasp-contact":
            assert row["x_real_time"] > 0 and row["held"] == 40
            continue
        assert {"case", "batch", "threads", "x_real_time", "ratio_vs_raw", "ratio_vs_loop"} <= set(row)
        assert row["x_real_time"] > 0 and row["ratio_vs_raw"] > 0 and row["ratio_vs_loop"] > 0
    assert "full reaching replication" in result.stdout
