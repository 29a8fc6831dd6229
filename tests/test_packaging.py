"""`python -m farsa` from a checkout, an editable install and a wheel install."""

import os
import shutil
import subprocess
import sys

import pytest
from conftest import ROOT, copy_checkout, run_farsa

COMPILE = ["+robot=icub", "+task=reach", "action=compile"]
WHERE = "import farsa, farsa.conf, farsa.components, farsa.robots; print(farsa.__file__, farsa.conf.__file__)"


def _where(cwd, env=None):
    import os

    out = subprocess.run([sys.executable, "-c", WHERE], cwd=cwd, capture_output=True, text=True,
                         env={**os.environ, **(env or {})})
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_a_plain_checkout_says_to_install_it(tmp_path):
    checkout = tmp_path / "checkout"
    for folder in ("farsa", "conf", "components", "robots"):
        shutil.copytree(ROOT / folder, checkout / folder, ignore=shutil.ignore_patterns("__pycache__"))
    # -S: no site-packages, so no install of farsa is found, as in a checkout that was never installed
    out = subprocess.run([sys.executable, "-S", "-c", "import farsa"], cwd=checkout, capture_output=True, text=True)
    assert out.returncode == 1 and 'farsa is not installed' in out.stderr and 'pip install -e' in out.stderr, out.stderr


def test_a_copy_laid_out_as_the_install_runs_its_own_files(tmp_path):
    checkout = copy_checkout(tmp_path / "checkout")
    assert str(checkout) in _where(checkout)
    result = run_farsa(COMPILE, cwd=checkout)
    assert result.returncode == 0 and "free parameters: 46" in result.stdout, result.stderr


def test_from_the_editable_install(tmp_path):
    where = _where(tmp_path)
    assert str(ROOT / "farsa") in where and str(ROOT / "conf") in where
    result = run_farsa(COMPILE, cwd=tmp_path)
    assert result.returncode == 0 and "free parameters: 46" in result.stdout, result.stderr
    # no path tricks: the checkout's root is not a package, so its setup.py is no farsa.setup
    imported = subprocess.run([sys.executable, "-c", "import farsa.setup"], cwd=tmp_path, capture_output=True, text=True)
    assert imported.returncode == 1 and "No module named 'farsa.setup'" in imported.stderr, imported.stderr


@pytest.mark.slow
def test_from_a_wheel_install(tmp_path):
    built = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path / "dist"), str(ROOT)],
                           capture_output=True, text=True)
    assert built.returncode == 0, built.stderr
    wheel = next((tmp_path / "dist").glob("farsa-*.whl"))
    target = tmp_path / "site"
    installed = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target), str(wheel)],
                               capture_output=True, text=True)
    assert installed.returncode == 0, installed.stderr
    assert (target / "farsa" / "conf" / "task" / "reach.yaml").is_file()
    assert (target / "farsa" / "conf" / "experiment" / "icub_reach_grasp.yaml").is_file()
    assert (target / "farsa" / "studies" / "massera2014" / "study.yaml").is_file()
    for folder in ("farsa", "components", "robots", "studies"):  # every package of the checkout, found without a list
        for package in (ROOT / folder).rglob("__init__.py"):
            inside = package.parent.relative_to(ROOT / folder)
            assert (target / "farsa" / ("" if folder == "farsa" else folder) / inside / "__init__.py").is_file(), package
    env = {"PYTHONPATH": str(target)}
    assert str(target / "farsa" / "conf") in _where(tmp_path, env)
    result = run_farsa(COMPILE, cwd=tmp_path, env=env)
    assert result.returncode == 0 and "free parameters: 46" in result.stdout, result.stderr
    listed = subprocess.run([sys.executable, "-m", "farsa.study", "massera2014", "--list"], capture_output=True, text=True,
                            cwd=tmp_path, env={**os.environ, **env})
    assert listed.returncode == 0 and "grasp-best-replication" in listed.stdout, listed.stderr
