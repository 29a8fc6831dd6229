"""The workbench (`python -m farsa.gui`): its live trial against the rollout, its errors, and the
page in a real browser (Debian's chromium driven by playwright)."""

import os
import pathlib
import re
import shutil
import socket
import subprocess
import sys
import time

import mujoco
import numpy as np
import pytest

import farsa
from farsa.runs.rerun import rebuild
from farsa.runread import RunRecord

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
NEEDS_CHROMIUM = pytest.mark.skipif(CHROMIUM is None, reason="needs Debian's chromium (.ci/run installs it)")
# the browser's window: chromium draws WebGL in software, so pixels cost time (the reach's test
# takes half as long at 1000 x 640 as at 1400 x 900); the grasp's keeps the docs' size, which
# its screenshots and its count of contact-marker pixels are made for
SMALL_WINDOW, DOCS_WINDOW = {"width": 1000, "height": 640}, {"width": 1400, "height": 900}
RUN = ["+robot=icub", "+task=reach", "task.trials=8", "task.duration_s=3", "algorithm.generations=3", "engine.threads=1",
       "seed=4"]


@pytest.fixture(scope="module")
def reach_run(tmp_path_factory):
    run_dir = tmp_path_factory.mktemp("gui") / "run"
    done = subprocess.run([sys.executable, "-m", "farsa", *RUN, f"hydra.run.dir={run_dir}"], capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    return run_dir


def test_a_live_trial_is_the_rollouts_and_a_clamp_acts_from_the_next_step(reach_run):
    from farsa.gui.live import LiveTrial

    record = RunRecord(reach_run)
    experiment = rebuild(record)
    genome, trials = record.best_genome(), experiment.task.post_evaluation_trials()
    whole = LiveTrial(experiment, genome, trials, 5, {})
    whole.speed = 1e6
    whole.play()
    whole.wait_for_step(10 ** 6, timeout=120)
    expected, _, details = experiment.evaluate(genome, {"targets": trials["targets"][5:6]})
    assert whole.finished and whole.result[0] == expected[0]  # the same fitness, bit for bit
    assert whole.frames[-1].fitness == pytest.approx(expected[0])  # the fitness so far, at the end
    live = LiveTrial(experiment, genome, trials, 5, {})
    live.step(3)
    live.wait_for_step(2)
    experiment.network.set_clamp({"motor.0": 1.0})
    live.step(3)
    last = live.wait_for_step(5)
    assert [f.step for f in live.frames] == [-1, 0, 1, 2, 3, 4, 5]
    assert last.motors[0] == 1.0 and all(f.motors[0] != 1.0 for f in live.frames[1:4])
    live.close()
    experiment.network.set_clamp({})


def _gui(run_dir, port, *extra):
    return subprocess.Popen([sys.executable, "-m", "farsa.gui", str(run_dir), "--no-browser", "--port", str(port), *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_bad_input_gets_one_line(tmp_path, reach_run):
    missing = _gui(tmp_path / "none", _free_port())
    _, err = missing.communicate(timeout=120)
    assert missing.returncode == 2 and err.strip().splitlines()[-1] == \
        f"farsa.gui: error: no run log at {tmp_path / 'none' / 'run.mcap'}; point test.run at a run dir made by `python -m farsa`"
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        busy = _gui(reach_run, port)
        _, err = busy.communicate(timeout=120)
    assert busy.returncode == 2 and err.strip() == f"farsa.gui: error: port {port} is in use on 127.0.0.1; pick another with --port"


def _motors(page) -> list[float]:
    text = page.get_by_text("motors:").first.inner_text()
    return [float(x) for x in text.split("motors:")[1].split()]


def _choose(page, label: str, option: str) -> None:
    """Pick a dropdown's option; the click that opens it is retried, as one made while a folder
    still unfolds can land before the list is drawn (seen once in CI)."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    choice = page.get_by_role("option", name=option, exact=True)
    for attempt in range(6):
        page.get_by_label(label, exact=True).click()
        try:
            choice.wait_for(state="visible", timeout=5000)
            break
        except PlaywrightTimeout:
            if attempt == 5:
                raise
            page.keyboard.press("Escape")
    choice.click()


def _page(playwright, window: dict):
    """A page in Debian's chromium, drawing WebGL in software (SwiftShader): no GPU needed."""
    browser = playwright.chromium.launch(executable_path=CHROMIUM, args=[
        "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
        "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run"])
    return browser.new_page(viewport=window)


def _labelled(page, names) -> dict:
    """How many of the page's controls each of `names` labels, found in one query (a query per
    name is a round trip each: seconds for a network's every neuron)."""
    pattern = re.compile("^(" + "|".join(re.escape(n) for n in names) + ")$")
    found = page.get_by_label(pattern).evaluate_all("""els => els.map(e => e.getAttribute('aria-label')
        || [...(e.labels || [])].map(l => l.innerText.trim()).join(' ')
        || (e.getAttribute('aria-labelledby') || '').split(' ').map(id => (document.getElementById(id) || {}).innerText || '').join(' ').trim())""")
    return {name: found.count(name) for name in names}


def _press(page, button: str) -> None:
    """Click a button by firing its own click event: a pointer click waits on the page's frames,
    seconds each in software WebGL, and past 30 s on a loaded machine (seen in CI)."""
    page.get_by_role("button", name=button, exact=True).dispatch_event("click")


def _press_until(page, key: str, shown: tuple, tries: int = 3) -> str:
    """Press `key` (nothing focused) until the page shows one of `shown`, which it returns: a key
    lost while a loaded page redraws is pressed again."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    check = " || ".join(f"document.body.innerText.includes({s!r})" for s in shown)
    for attempt in range(tries):
        page.evaluate("document.activeElement.blur()")
        page.keyboard.press(key)
        try:
            page.wait_for_function(f"() => {check}", timeout=20000)
            text = page.inner_text("body")
            return next(s for s in shown if s in text)
        except PlaywrightTimeout:
            if attempt == tries - 1:
                raise


@NEEDS_CHROMIUM
@pytest.mark.slow  # minutes of software WebGL: the slow checks, which CI runs too
def test_the_page_in_a_real_browser_draws_the_robot_drives_a_motor_and_lesions_as_the_cli_does(reach_run, tmp_path):
    from playwright.sync_api import sync_playwright

    port = _free_port()
    server = _gui(reach_run, port, "--seconds", "400")
    try:
        deadline = time.monotonic() + 120
        while "farsa workbench:" not in (line := server.stdout.readline()):
            assert time.monotonic() < deadline and server.poll() is None, server.stderr.read()[-2000:]
        with sync_playwright() as p:
            page = _page(p, SMALL_WINDOW)
            page.goto(line.split("farsa workbench:")[1].strip())
            page.wait_for_selector("text=fitness so far", timeout=60000)
            shots = []
            for _ in range(2):  # the arm moves between two screenshots of the 3D view: a live robot is drawn
                for _ in range(20):
                    _press(page, "step")
                time.sleep(1.5)
                shots.append(_pixels(page))
            assert np.mean(np.any(shots[0] != shots[1], axis=-1)) > 0.001
            # the timeline's keys: right steps on, left looks back, space plays and pauses
            page.evaluate("document.activeElement.blur()")  # a focused button would take space as its own click
            shown = _step_shown(page)
            page.keyboard.press("ArrowRight")
            page.wait_for_function(f"() => document.body.innerText.includes('step {shown + 1} of')", timeout=30000)
            page.keyboard.press("ArrowLeft")
            page.wait_for_function(f"() => document.body.innerText.includes('step {shown} of')", timeout=30000)
            assert "(looking back)" in page.inner_text("body")
            _slider(page, "speed (x real time)", "0.1")  # a slow play: a loaded page still sees it playing
            page.evaluate("document.activeElement.blur()")
            page.keyboard.press("Space")
            page.wait_for_function("() => document.body.innerText.includes('(playing)')", timeout=30000)
            # space pauses it, unless the trial ended first (the reach ends a trial once the arm is still)
            if _press_until(page, "Space", ("(paused)", "(finished)")) == "(finished)":
                _press(page, "restart")  # a finished trial takes no more steps: the drive below needs one
                page.wait_for_function("() => document.body.innerText.includes('(paused)')", timeout=60000)
            free = _motors(page)
            assert len(free) == 6 and free[0] != 0.25
            # drive motor.0 by hand: from the next step its output is the slider's
            page.get_by_text("Lesions and mixer").click()
            # one name per neuron: the network view's labels are the mixer's (and the monitor's)
            drawn = page.locator("svg text").all_text_contents()
            assert "sensor.0 target-l_palm.x" in drawn and "motor.0 torso_yaw" in drawn, drawn
            names = ("sensor.0 target-l_palm.x", "hidden.3", "motor.5 l_elbow")
            assert _labelled(page, names) == dict.fromkeys(names, 1)
            _choose(page, "motor.0 torso_yaw", "drive")
            _slider(page, "motor.0 output", "0.25")
            time.sleep(0.5)
            _press_until(page, "ArrowRight", ("motors: 0.250",))  # a step (the right arrow) that raced the drive is taken again
            assert _motors(page)[0] == 0.25
            _choose(page, "motor.0 torso_yaw", "free")
            # lesion hidden.0 through the page and post-evaluate the genome on screen, intact and lesioned side by
            # side: the intact figure is the run's own, the CLI's lesion of the same genome gives the other
            _choose(page, "hidden.0", "lesion")
            page.get_by_text("test.genome=result test.lesion=[hidden.0]").first.wait_for(timeout=30000)
            _press(page, "post-evaluate with these lesions and clamps")
            page.wait_for_function("() => document.body.innerText.includes('logged in')", timeout=300000)
            text = page.get_by_text("logged in").first.inner_text()
            intact = float(re.search(r"intact: reached_percent ([0-9.]+)", text).group(1))
            shown = float(re.search(r"with lesioned: hidden\.0: reached_percent ([0-9.]+)", text).group(1))
            assert intact == pytest.approx(RunRecord(reach_run).post_evaluation["reached_percent"], abs=1e-3)
            page.screenshot(path=str(tmp_path / "workbench.png"))
            page.context.browser.close()
    finally:
        server.terminate()
        server.wait(timeout=60)
    cli = subprocess.run([sys.executable, "-m", "farsa", *RUN[:2], "action=test", f"test.run={reach_run}", "test.lesion=[hidden.0]",
                          "test.genome=result", f"hydra.run.dir={tmp_path / 'test'}"], capture_output=True, text=True, timeout=600)
    assert cli.returncode == 0, cli.stderr[-2000:]
    figure = float(re.search(r"reached_percent ([0-9.]+)", cli.stdout).group(1))
    assert shown == pytest.approx(figure, abs=1e-3)
    assert list((reach_run / "workbench").glob("*/run.mcap"))  # the page's post-evaluation, logged in the run


def _step_shown(page) -> int:
    return int(re.search(r"step (\d+) of", page.inner_text("body")).group(1))


def _slider(page, label: str, value: str) -> None:
    """Type a value into a slider's number box."""
    box = page.locator("label", has_text=label).first.locator("xpath=ancestor::div[2]").locator("input").last
    box.fill(value)
    box.press("Enter")


def _pixels(page) -> np.ndarray:
    from io import BytesIO

    from PIL import Image

    return np.asarray(Image.open(BytesIO(page.screenshot(clip={"x": 0, "y": 150, "width": 950, "height": 700}))).convert("RGB"))


WORKBENCH_RUNS = {
    "reach_grasp": ["+robot=icub", "+task=reach_grasp", "task.trial_steps=30", "task.hold_steps=2", "algorithm=cmaes",
                    "algorithm.population=4", "algorithm.generations=2", "engine.threads=1"],
    "wheeled": ["+robot=epuck", "+task=obstacle_avoidance", "task.trials=2", "task.duration_s=3", "algorithm.generations=2"],
}


@pytest.mark.parametrize("kind", WORKBENCH_RUNS)
def test_the_workbench_runs_on_the_grasp_and_wheeled_runs(kind, tmp_path):
    import viser

    from farsa.gui.app import Workbench

    done = subprocess.run([sys.executable, "-m", "farsa", *WORKBENCH_RUNS[kind], f"hydra.run.dir={tmp_path}"],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    try:
        bench = Workbench(tmp_path, server)
        assert len(bench.individuals()) >= 3  # the run's result, the final candidates, the champions
        bench.live.step(5)
        frame = bench.live.wait_for_step(4)
        assert frame.step == 4 and frame.fitness is not None and np.ptp(np.array([f.qpos for f in bench.live.frames]), axis=0).max() > 0
        assert "<svg" in bench.drawing.content and "motors:" in bench.status.content
        if kind == "reach_grasp":
            assert set("DTOCQG") <= set(frame.terms) and frame.terms["D"] == 0.0  # D counts from the trial's end
            # the ball rests on the table: that contact carries the ball's weight, and the page lists and draws it
            model = bench.experiment.model
            on_table = sum(force for a, b, _, _, force in frame.contacts if {a, b} == {"ball", "table"})
            weight = model.body("ball").mass[0] * -model.opt.gravity[2]
            assert on_table == pytest.approx(weight, rel=0.1), (frame.contacts, weight)
            assert "touching: ball - table" in bench.status.content
            # the timeline: run to the end, look back at a step run before, and the events of the trial
            bench.live.step(bench.experiment.task.trial_steps + 5)
            last = bench.live.wait_for_step(bench.experiment.task.trial_steps - 1)
            bench.live.join()
            bench._look_back(3)
            assert "step 3 of" in bench.status.content and "(looking back)" in bench.status.content
            np.testing.assert_array_equal(bench.scene.data.qpos, bench.live.frames[3].qpos)  # frames[0]: before step 1
            bench._control("step back")
            assert "step 2 of" in bench.status.content
            assert any("the task moves a prop" in event for event in bench.events), bench.events  # the table goes
            assert "events:" in bench.events_text.content and last.step == bench.experiment.task.trial_steps - 1
            assert "action=test" in bench.changes.content and "test.genome" not in bench.changes.content  # the run's result
            bench.pick.value = bench.pick.options[-1]  # a champion: post-evaluated as it is, no selection
            bench.load()  # the suggested command tests the individual on screen
            assert "test.genome=generation:0" in bench.changes.content, bench.changes.content
            bench._post_evaluate()
            shown = bench.evaluated.content
            assert "**success_rate" in shown and "held_long_rate" in shown and "lifted_rate" in shown
            assert "| area | trials | success % | held_long % |" in shown  # the by-area table
            assert "intact: **success_rate" in shown and "held_lowered_rate" in shown
            # the post-evaluation's second pass of its balls: the page says its table is lowered first
            bench.trial_set.value, bench.trial.value = "post-evaluation trials", 100
            bench.load()
            bench.live.step(1)
            bench.live.wait_for_step(0)
            assert "trial 100 of 0..199, the table lowered first" in bench.status.content, bench.status.content
        bench.live.close()
    finally:
        server.stop()


def test_a_sweep_shows_each_conditions_curves_and_explores_a_job(tmp_path):
    import viser

    from farsa.gui.__main__ import _run_of
    from farsa.gui.app import Workbench

    sweep = tmp_path / "sweep"
    done = subprocess.run([sys.executable, "-m", "farsa", "-m", *RUN[:2], "task.trials=4", "task.duration_s=2",
                           "algorithm.generations=3", "seed=1,2", "task.incremental=true,false", f"hydra.sweep.dir={sweep}"],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    run_dir, sweep_dir = _run_of(sweep, 1)
    assert sweep_dir == sweep and run_dir.parent == sweep
    server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    try:
        bench = Workbench(run_dir, server, sweep_dir)
        labels = [s["label"] for s in bench.curves.series]
        assert labels[1:] == [f"task.incremental={v}{part}" for v in ("True", "False") for part in ("", " - std", " + std")]
        assert len(bench.curves.data) == 7 and len(bench.curves.data[0]) == 3
        bench.live.close()
    finally:
        server.stop()
    with pytest.raises(Exception, match="jobs 0..3"):
        _run_of(sweep, 9)


def test_the_config_panel_scrolls_and_shows_help_texts_as_text(reach_run):
    from farsa.gui.app import config_table

    html = config_table(RunRecord(reach_run).config)
    assert html.startswith('<div style="max-height: 60vh; overflow: auto">')  # a wide table scrolls inside the panel
    assert "&lt;run dir&gt;/replays/" in html and "<run dir>" not in html  # the replay key's help, escaped
    assert html.count("<tr>") > 50 and "task.trials" in html


def test_every_view_names_a_neuron_the_same_way(reach_run):
    from farsa.gui import network_view

    experiment = rebuild(RunRecord(reach_run))
    experiment.network.load(np.zeros((1, experiment.num_parameters)), 1)
    names = network_view.neuron_names(experiment.network)
    assert list(names) == experiment.network.neuron_labels()  # the command line's labels, in order
    assert names["sensor.2"] == "sensor.2 target-l_palm.z" and names["motor.2"] == "motor.2 l_shoulder_roll"
    assert names["hidden.1"] == "hidden.1"
    drawing = network_view.svg(experiment.network, np.zeros(3), np.zeros(4), np.zeros(6), {})
    assert all(f">{name}</text>" in drawing for name in names.values())  # whole, never cut


@pytest.mark.parametrize("task", ["reach", "reach_grasp"])
def test_the_camera_at_load_sees_the_hand_and_what_it_works_on(task):
    """From the default view, nothing stands between the camera and the ball (or the target), and the
    hand is in the picture; the old overview looked at the grasp from behind the robot's back."""
    import mujoco

    from farsa.gui.scene import VIEWS, framing

    experiment = farsa.compile(farsa.compose(["+robot=icub", f"+task={task}"]))
    model, data = experiment.model, mujoco.MjData(experiment.model)
    start = []  # the first post-evaluation trial's start, as the workbench loads it
    trials = {k: np.asarray(v)[:1] for k, v in experiment.task.post_evaluation_trials().items()}
    experiment.evaluate(np.zeros((1, experiment.num_parameters)), trials,
                        observer=lambda step, sim, *_: start.append((sim.qpos[0].copy(), sim.mocap_pos[0].copy())) if step < 0 else None)
    data.qpos[:], data.mocap_pos[:] = start[0]
    mujoco.mj_forward(model, data)
    hand, prop = experiment.task.focus_sites()
    ball = model.site_bodyid[prop]

    def unblocked(position, point) -> bool:  # the first geom on the line of sight is the prop's own, or none
        direction = point - position
        geom = np.zeros(1, dtype=np.int32)
        hit = mujoco.mj_ray(model, data, position, direction / np.linalg.norm(direction), None, 1, -1, geom)
        return hit < 0 or model.geom_bodyid[geom[0]] == ball or hit > np.linalg.norm(direction) - 1e-3

    def in_view(position, look_at, point, fov=np.radians(50)) -> bool:  # viser's default vertical field of view
        forward, to_point = look_at - position, point - position
        cosine = forward @ to_point / np.linalg.norm(forward) / np.linalg.norm(to_point)
        return np.arccos(np.clip(cosine, -1, 1)) < fov / 2

    for view in VIEWS[:3]:
        position, look_at = framing(model, data, [hand, prop], view)
        assert unblocked(position, data.site_xpos[prop]), view
        assert in_view(position, look_at, data.site_xpos[prop]) and in_view(position, look_at, data.site_xpos[hand]), view
    if task == "reach_grasp":
        old, centre = framing(model, data, [])  # the overview the workbench opened with before
        assert not unblocked(old, data.site_xpos[prop])


def test_the_icub_is_drawn_from_its_meshes_where_physics_puts_its_links_with_collision_shapes_on_demand():
    import viser

    from farsa.gui.scene import Scene

    experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp"]))
    model, looks = experiment.model, experiment.robot.visual_meshes()
    assert "r_hand" not in looks and {"r_forearm", "l_upper_arm", "head", "chest"} <= set(looks)  # the five-finger hand's own
    server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    try:
        scene = Scene(server, model, qpos=experiment.qpos0, focus=experiment.task.focus_sites(), spec=experiment.world.spec, looks=looks)
        drawn = {scene.model.body(b).name.split("/")[-1] for b in range(scene.model.nbody)}
        assert set(looks) <= drawn  # every link with looks keeps its frame (the physics model fuses most of them away)
        # a posture the arm has mid-trial: each body physics keeps is drawn where physics has it
        data = mujoco.MjData(model)
        data.qpos[:] = experiment.qpos0
        hinges = model.jnt_qposadr[model.jnt_type == mujoco.mjtJoint.mjJNT_HINGE]
        data.qpos[hinges] += np.random.default_rng(0).uniform(-0.3, 0.3, len(hinges))
        mujoco.mj_kinematics(model, data)
        scene.update(data.qpos, data.mocap_pos)
        for b in range(1, model.nbody):
            np.testing.assert_allclose(scene.data.xpos[scene.model.body(model.body(b).name).id], data.xpos[b], atol=1e-9)
        assert [scene.model.site(s).name for s in scene.focus] == [model.site(s).name for s in experiment.task.focus_sites()]
        assert scene.collision_shapes and not any(shape.visible for shape in scene.collision_shapes)
        scene.show_collision_shapes(True)
        assert all(shape.visible for shape in scene.collision_shapes)
    finally:
        server.stop()


def test_the_robots_sides_and_hands_read_apart_and_props_keep_their_colours():
    from farsa.gui.scene import part_colour

    grey = np.array([0.5, 0.5, 0.5, 1.0])
    left, right = part_colour("icub/l_shoulder_1", grey), part_colour("icub/r_shoulder_1", grey)
    assert left[2] > left[0] and right[0] > right[2]  # blue on the left, orange on the right
    assert np.all(part_colour("icub/r_thumb_2", grey)[:3] < right[:3])  # the hand darker than its arm
    ball = np.array([0.1, 0.8, 0.1, 1.0])
    np.testing.assert_array_equal(part_colour("ball", ball), ball)


GRASP_SNAPSHOT = pathlib.Path(__file__).resolve().parents[1] / "outputs" / "long-runs" / "reach_grasp-pilot-seed4"


def _projection(camera, point) -> np.ndarray:
    """Where point falls in the browser's view, in [-1, 1] x [-1, 1] when on the canvas, from the
    camera the page reports (position, look-at, up, vertical field of view, aspect)."""
    position, look_at, up = (np.asarray(v, dtype=float) for v in (camera.position, camera.look_at, camera.up_direction))
    forward = (look_at - position) / np.linalg.norm(look_at - position)
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    offset = np.asarray(point, dtype=float) - position
    depth = offset @ forward
    assert depth > 0, "the point is behind the camera"
    half = np.tan(camera.fov / 2)
    return np.array([offset @ right / (depth * half * camera.aspect), offset @ true_up / (depth * half)])


@NEEDS_CHROMIUM
@pytest.mark.slow  # minutes of software WebGL: the slow checks, which CI runs too
def test_a_grasp_judged_in_a_real_browser_framed_touching_and_named(tmp_path):
    """The grasp pilot's seed 4 (outputs/long-runs) on the page: the camera frames the ball at load, playing
    trial 1 (area 1, where it grasps) reaches the hand's first touch of the ball, whose contacts the 3D view
    draws, and the names of the neurons are the network view's everywhere. FARSA_SCREENSHOTS=DIR keeps the
    screenshots at the first contact and at the hold test (the docs' own)."""
    import viser
    from playwright.sync_api import sync_playwright

    from farsa.gui.app import Workbench
    from farsa.gui.scene import CONTACT_COLOUR

    run = tmp_path / "run"
    shutil.copytree(GRASP_SNAPSHOT, run)
    port = _free_port()
    server = viser.ViserServer(host="127.0.0.1", port=port, verbose=False)
    keep = pathlib.Path(os.environ.get("FARSA_SCREENSHOTS", tmp_path))
    try:
        bench = Workbench(run, server)
        ball = bench.scene.model.body("ball").id  # the scene's model keeps every link as a body
        with sync_playwright() as p:
            page = _page(p, DOCS_WINDOW)
            page.goto(f"http://127.0.0.1:{port}")
            page.wait_for_selector("text=fitness so far", timeout=60000)
            page.get_by_label("trial", exact=True).fill("1")
            _press(page, "load")
            page.wait_for_function("() => document.body.innerText.includes('trial 1 of')", timeout=30000)
            time.sleep(1.0)  # the page reports its camera
            client = next(iter(server.get_clients().values()))
            where = _projection(client.camera, bench.scene.data.xpos[ball])
            assert np.all(np.abs(where) < 0.9), where  # the ball inside the canvas, not at its edge
            # play to the hand's first touch of the ball, as the timeline's events announce it
            _slider(page, "speed (x real time)", "5")
            _press(page, "play")
            page.wait_for_function("() => document.body.innerText.includes('the hand touches the ball')", timeout=120000)
            _press(page, "pause")
            touch = next(e for e in bench.events if "touches the ball" in e)
            _slider(page, "timeline (step)", touch.split(":")[0].split()[1])  # back to that step
            page.wait_for_function("() => document.body.innerText.includes('looking back')", timeout=30000)
            listed = re.search(r"touching: (.*)", page.inner_text("body")).group(1)
            assert re.search(r"ball - r_\w+", listed), listed  # a finger or the palm on the ball
            time.sleep(1.0)
            page.screenshot(path=str(keep / "grasp-first-contact.png"))
            pixels = _pixels(page)
            marked = np.all(np.abs(pixels.astype(int) - CONTACT_COLOUR) < 40, axis=-1)
            assert marked.sum() > 20, marked.sum()  # the contact markers, drawn in their own colour
            # the collision shapes over the iCub's meshes on demand, and gone again
            page.get_by_label("collision shapes").check()
            time.sleep(1.5)
            overlaid = _pixels(page)
            page.screenshot(path=str(keep / "grasp-collision-shapes.png"))
            page.get_by_label("collision shapes").uncheck()
            time.sleep(1.5)
            changed, back = (np.mean(np.any(np.abs(a.astype(int) - pixels) > 30, axis=-1)) for a in (overlaid, _pixels(page)))
            assert changed > 0.01 and back < changed / 5, (changed, back)
            # one name per neuron: the network view's labels are the mixer's
            page.get_by_text("Lesions and mixer").click()
            drawn = set(page.locator("svg text").all_text_contents())
            names = set(network_view_names(bench))
            assert names <= drawn, names - drawn
            assert _labelled(page, names) == dict.fromkeys(names, 1)
            # on to the trial's end; the hold test: the table goes, and the page says so; a success is
            # announced only from the task's verdict (a ball on the table under a finger is no success)
            _press(page, "play")
            bench.live.join()  # (it may have run to its end already)
            table = next(e for e in bench.events if "the task moves a prop" in e)
            verdict = bench.experiment.task.verdict_step()
            assert int(table.split(":")[0].split()[1]) == bench.experiment.task.steps  # its last step with the table (1-based)
            assert all(int(e.split(":")[0].split()[1]) > verdict for e in bench.events if e.endswith(("success", "lifted")))
            closes = [int(e.split(":")[0].split()[1]) for e in bench.events if e.endswith("the hand closes")]
            assert closes and closes[0] > int(touch.split(":")[0].split()[1]), bench.events  # it closes on the ball it reached
            assert "hand_extension:" in page.locator("body").inner_text()  # the hand's opening beside the terms
            _slider(page, "timeline (step)", str(verdict + 20))  # a second after the paper's test, the table gone
            page.wait_for_function(f"() => document.body.innerText.includes('step {verdict + 20} of')", timeout=30000)
            _choose(page, "camera", "the task, from the side")  # the torso bends over the ball: see it across
            time.sleep(1.5)
            held = bench.live.frames[verdict + 19]
            bench.scene.update(held.qpos, held.mocap_pos)
            assert np.all(np.abs(_projection(client.camera, bench.scene.data.xpos[ball])) < 0.9)
            page.screenshot(path=str(keep / "grasp-hold-test.png"))
            page.context.browser.close()
        bench.live.close()
    finally:
        server.stop()


def network_view_names(bench) -> list[str]:
    from farsa.gui import network_view

    return list(network_view.neuron_names(bench.network).values())


def test_the_events_name_a_braced_ball_from_the_verdict_step_and_the_hand_closing():
    from types import SimpleNamespace

    from farsa.gui.app import trial_events

    def frame(step, extension=1.0, **terms):
        return SimpleNamespace(step=step, contacts=[], mocap_pos=np.zeros((2, 3)), terms={"lost": 0.0} | terms,
                               outputs={"hand_extension": extension})

    verdict = 309
    assert trial_events(frame(300, braced=0.0), frame(301, braced=1.0), set(), verdict) == []  # were it to end here
    assert trial_events(frame(verdict - 1, braced=1.0), frame(verdict, braced=1.0), set(), verdict) == [f"step {verdict + 1}: braced"]
    assert trial_events(frame(verdict, braced=1.0), frame(verdict + 1, braced=1.0), set(), verdict) == []  # once
    assert trial_events(frame(40, 0.6), frame(41, 0.4), set(), verdict) == ["step 42: the hand closes"]
    assert trial_events(frame(41, 0.4), frame(42, 0.3), set(), verdict) == []
    assert trial_events(frame(42, 0.3), frame(43, 0.7), set(), verdict) == ["step 44: the hand opens"]
