import importlib.util
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
PACKAGED = ("conf", "components", "robots", "studies")  # beside farsa/ in a checkout, farsa.<name> installed

# short trials keep end-to-end tests quick; the physics and the rules are the paper's
QUICK = ["task.trials=12", "task.duration_s=4", "algorithm.generations=2"]



# the tests that start or stop a Ray cluster, run in turn on one worker: the cluster tutorial's
# `ray stop` ends every Ray on the machine
ONE_RAY = pytest.mark.xdist_group("ray")


def pytest_collection_modifyitems(config, items):
    """A module's tests that use its module-scoped fixtures (a run made once for them) run on one
    worker, so that the run is made once, not once a worker."""
    for item in items:
        fixtures = item._fixtureinfo.name2fixturedefs
        if not item.get_closest_marker("xdist_group") and any(
                defs[-1].scope == "module" for name in item.fixturenames if (defs := fixtures.get(name))):
            item.add_marker(pytest.mark.xdist_group(f"fixtures-of-{item.module.__name__}"))


def _launcher(name: str, plugin: str):
    """hydra/launcher=name, a plugin of the cluster extra: a slow case, skipped without it."""
    missing = importlib.util.find_spec(f"hydra_plugins.{plugin}") is None
    marks = [pytest.mark.slow, pytest.mark.skipif(missing, reason='needs pip install -e ".[cluster]"')]
    if name == "ray":  # a local Ray
        marks.append(ONE_RAY)
    return pytest.param([f"hydra/launcher={name}"], id=name, marks=marks)


# sweeps through submitit's local launcher (the one Slurm's shares) and Hydra's Ray launcher (a local Ray)
SUBMITIT = _launcher("submitit_local", "hydra_submitit_launcher")
RAY_LAUNCHER = _launcher("ray", "hydra_ray_launcher")


def copy_checkout(where: pathlib.Path) -> pathlib.Path:
    """A copy of the checkout laid out as the install maps it: farsa/conf, farsa/components, ... are
    links to conf/, components/, ... beside farsa/, so a file added to components/ is found, as in an
    editable install of the copy (`python -m farsa` from there imports the copy's farsa)."""
    for folder in ("farsa", *PACKAGED):
        shutil.copytree(ROOT / folder, where / folder, ignore=shutil.ignore_patterns("__pycache__"))
    for folder in PACKAGED:
        (where / "farsa" / folder).symlink_to(where / folder, target_is_directory=True)
    return where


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
