"""`python -m farsa.view`: MuJoCo's native viewer under Xvfb, and MuJoCo Studio's web viewer."""

import ipaddress
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request

import numpy as np
import pytest

from conftest import QUICK, run_farsa


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    base = tmp_path_factory.mktemp("view")
    result = run_farsa(["+robot=icub", "+task=reach"] + QUICK + [f"hydra.run.dir={base / 'run'}"], cwd=base)
    assert result.returncode == 0, result.stderr[-2000:]
    return base / "run"


def start_viewer(args, log_path, env=None):
    log = open(log_path, "w")  # a file, not a pipe: nobody has to drain it
    return subprocess.Popen([sys.executable, "-m", "farsa.view", *map(str, args)], stdout=log, stderr=subprocess.STDOUT,
                            env={**os.environ, **(env or {})})


def wait_for(log_path, text, viewer, seconds=90):
    deadline = time.monotonic() + seconds
    while text not in log_path.read_text():
        assert time.monotonic() < deadline and viewer.poll() is None, log_path.read_text()[-2000:]
        time.sleep(0.5)


@pytest.mark.skipif(shutil.which("Xvfb") is None, reason="needs Debian's xvfb (.ci/run installs it)")
def test_native_viewer_draws_the_robot_on_a_virtual_screen(run_dir, tmp_path):
    from PIL import ImageGrab

    display = f":{80 + os.getpid() % 100}"
    screen = subprocess.Popen(["Xvfb", display, "-screen", "0", "1024x768x24"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    viewer = None
    try:
        time.sleep(2)
        log = tmp_path / "viewer.log"
        viewer = start_viewer([run_dir, "--seconds", "60"], log, env={"DISPLAY": display, "MUJOCO_GL": "glfw"})
        wait_for(log, "farsa: best of generation", viewer)
        time.sleep(8)  # the window opens and draws
        shot = np.asarray(ImageGrab.grab(xdisplay=display).convert("RGB"))
        window = shot[:480, 270:410]  # the 3-D view between the viewer's panels
        assert len(np.unique(shot.reshape(-1, 3), axis=0)) > 50, "the screen is blank"
        assert (window.max(axis=2) > 60).mean() > 0.05, "no robot drawn in the 3-D view"
    finally:
        if viewer is not None:
            viewer.kill()
            viewer.wait()
        screen.kill()
        screen.wait()


def other_addresses() -> list[str]:
    """This machine's addresses other than loopback."""
    try:
        found = subprocess.run(["hostname", "-I"], capture_output=True, text=True, timeout=10).stdout.split()
    except OSError:
        found = []
    return [a for a in found if not ipaddress.ip_address(a.split("%")[0]).is_loopback]


def reachable(address: str, port: int) -> bool:
    try:
        with socket.create_connection((address, port), timeout=3):
            return True
    except OSError:
        return False


def get_page(port):
    for attempt in range(30):  # the server thread may still be starting
        try:
            return urllib.request.urlopen(f"http://localhost:{port}/", timeout=30).read().decode()
        except OSError as err:
            error = err
            time.sleep(1)
    raise AssertionError(f"no page at port {port}: {error}")


@pytest.mark.parametrize("listen_all", [False, True])
def test_web_viewer_serves_its_page_on_loopback_only_unless_asked(run_dir, tmp_path, listen_all):
    from farsa.view import free_port

    others = other_addresses()
    if listen_all and not others:
        pytest.skip("this machine has no address but loopback")
    port = free_port()
    log = tmp_path / "viewer.log"
    viewer = start_viewer([run_dir, "--web", "--port", port, "--seconds", "60"] + (["--listen-all"] if listen_all else []), log)
    try:
        wait_for(log, f"web viewer at http://localhost:{port}/", viewer)
        page = get_page(port)
        assert "web_client.js" in page and "WebSocket" in page
        assert ("accepts connections from every address" in log.read_text()) == listen_all
        for address in others:  # the machine's other addresses: closed by default
            assert reachable(address, port) == listen_all, address
    finally:
        viewer.kill()
        viewer.wait()
