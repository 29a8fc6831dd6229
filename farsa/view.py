"""`python -m farsa.view RUN [--generation G] [--trial K] [--web]`: watch an individual.

The best individual of generation G (default: the last) on trial K, replayed in a loop at
the control rate (`--speed` to change it): in MuJoCo's native viewer where there is a
display, otherwise (or with `--web`) in the browser through MuJoCo Studio's web viewer
(`mujoco.studio`, shipped with mujoco 4), whose URL is printed. The web viewer listens on
this machine only (reach it from elsewhere through SSH port forwarding); `--listen-all`
opens it to every address, with a warning, since whoever reaches it can watch and drive it.
The trial comes from the run's replay log when it has one, and is simulated again otherwise.
"""

from __future__ import annotations

import argparse
import os
import socket
import sys
import time

import mujoco

from .errors import FarsaError


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def port_free(host: str, port: int) -> bool:
    with socket.socket() as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # a port only in TIME_WAIT is free, as the server sees it
        try:
            probe.bind((host, port))
        except OSError:
            return False
    return True


def play(model, trajectory, dt: float, handle_sync, running, seconds: float | None) -> None:
    """Show the trial's states one by one, over and over, until the viewer closes or time is up."""
    data = mujoco.MjData(model)
    started = time.monotonic()
    while running():
        for k in range(len(trajectory.time)):
            data.qpos[:] = trajectory.qpos[k]
            if model.nmocap:
                data.mocap_pos[:] = trajectory.mocap_pos[k]
            data.time = trajectory.time[k]
            mujoco.mj_forward(model, data)
            handle_sync(data)
            time.sleep(dt)
            if not running() or (seconds is not None and time.monotonic() - started > seconds):
                return
        time.sleep(0.5)  # a beat between loops


def view(run_dir, generation=None, trial=0, web=False, port=None, speed=1.0, seconds=None, listen_all=False) -> None:
    from .runs.rerun import rebuild, trajectory
    from .runread import RunRecord

    if port and not port_free("0.0.0.0" if listen_all else "127.0.0.1", port):  # before the trial is loaded
        raise FarsaError(f"port {port} is in use; pick another with --port (or leave it out for a free one)")

    record = RunRecord(run_dir)
    experiment = rebuild(record)
    path = trajectory(record, generation, trial, experiment=experiment)
    model, dt = experiment.model, experiment.control_dt / max(speed, 1e-3)
    caption = f"farsa: best of generation {path.info.get('generation')}, trial {trial}, fitness {path.fitness:.4g}"
    if not web and (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY") or sys.platform == "darwin"):
        from mujoco import viewer as native

        with native.launch_passive(model, mujoco.MjData(model)) as viewer:
            print(caption, flush=True)

            def sync(data):
                viewer.d.qpos[:], viewer.d.mocap_pos[:] = data.qpos, data.mocap_pos
                mujoco.mj_forward(model, viewer.d)
                viewer.sync()

            play(model, path, dt, sync, viewer.is_running, seconds)
        return
    from mujoco.studio import launch_passive, viewer_protocol

    port = port or free_port()
    if listen_all:
        print(f"farsa.view: warning: the web viewer on port {port} accepts connections from every address; "
              f"anyone who reaches this machine can watch and drive it", file=sys.stderr, flush=True)
    config = viewer_protocol.ViewerConfig(title=caption, gfx="web", http_port=port, open_browser=False, private=not listen_all)
    data = mujoco.MjData(model)
    with launch_passive.launch(config) as handle:
        handle.set_model(model, data=data)
        print(f"{caption}\nfarsa.view: web viewer at http://localhost:{port}/ (Ctrl+C to stop)", flush=True)

        def sync(state):
            data.qpos[:], data.mocap_pos[:], data.time = state.qpos, state.mocap_pos, state.time
            mujoco.mj_forward(model, data)
            handle.sync()

        play(model, path, dt, sync, handle.is_running, seconds)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m farsa.view", description=__doc__.splitlines()[0])
    parser.add_argument("run", help="a run dir")
    parser.add_argument("--generation", type=int, default=None, help="whose best individual (default: the last)")
    parser.add_argument("--trial", type=int, default=0, help="which of that generation's trials (default 0)")
    parser.add_argument("--web", action="store_true", help="the browser viewer even where there is a display")
    parser.add_argument("--port", type=int, default=None, help="the web viewer's port (default: a free one)")
    parser.add_argument("--listen-all", action="store_true",
                        help="the web viewer on every address, not only this machine's loopback (a warning says why not)")
    parser.add_argument("--speed", type=float, default=1.0, help="playback speed, x real time")
    parser.add_argument("--seconds", type=float, default=None, help="stop after this long (default: when closed)")
    args = parser.parse_args(argv)
    try:
        view(args.run, args.generation, args.trial, args.web, args.port, args.speed, args.seconds, args.listen_all)
    except FarsaError as err:
        print(f"farsa.view: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
