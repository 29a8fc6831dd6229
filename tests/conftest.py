import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent

# short trials keep end-to-end tests quick; the physics and the rules are the paper's
QUICK = ["task.trials=12", "task.duration_s=4", "algorithm.generations=2"]


def run_farsa(args, cwd, timeout=600, env=None):
    """`python -m farsa ARGS` in a subprocess; returns the CompletedProcess."""
    return subprocess.run(
        [sys.executable, "-m", "farsa", *args], cwd=cwd, capture_output=True, text=True, timeout=timeout,
        env={**os.environ, **(env or {})},
    )


@pytest.fixture(scope="session")
def reach_experiment():
    import farsa

    return farsa.compile(farsa.compose(["+robot=icub", "+task=reach"]))
