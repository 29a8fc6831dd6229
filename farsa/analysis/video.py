"""`replay RUN [--generation G] [--trial K] [--out video.mp4]`: an offscreen-rendered video.

The best individual of generation G (default: the last) on trial K, rendered by MuJoCo's
Renderer (EGL or OSMesa: no display needed) at the control rate, with the time and the
trial's fitness written over each frame.
"""

from __future__ import annotations

import pathlib

import mujoco
import numpy as np

from ..errors import FarsaError
from ..rerun import rebuild, trajectory
from ..replay import body_frames
from . import open_run
from .plots import output_path


def add_arguments(parser) -> None:
    parser.add_argument("run", help="a run dir")
    parser.add_argument("--generation", type=int, default=None, help="whose best individual (default: the last)")
    parser.add_argument("--trial", type=int, default=0, help="which of that generation's trials (default 0)")
    parser.add_argument("--width", type=int, default=640)
    parser.add_argument("--height", type=int, default=480)
    parser.add_argument("--azimuth", type=float, default=30.0, help="camera azimuth, degrees (0: looking along +x, at the iCub's front)")
    parser.add_argument("--elevation", type=float, default=-20.0, help="camera elevation, degrees")
    parser.add_argument("--distance", type=float, default=None, help="camera distance, m (default: fit the robot)")


def overlay(frame: np.ndarray, text: str) -> np.ndarray:
    from PIL import Image, ImageDraw

    image = Image.fromarray(frame)
    draw = ImageDraw.Draw(image)
    box = draw.textbbox((8, 8), text)
    draw.rectangle((box[0] - 4, box[1] - 4, box[2] + 4, box[3] + 4), fill=(0, 0, 0))
    draw.text((8, 8), text, fill=(255, 255, 255))
    return np.asarray(image)


def renderer(model: mujoco.MjModel, width: int, height: int) -> mujoco.Renderer:
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    try:
        return mujoco.Renderer(model, height, width)
    except Exception as err:  # no GL at all: say how to get one
        raise FarsaError(f"cannot render offscreen ({str(err).splitlines()[0]}); install EGL or OSMesa "
                         "(Debian: libegl1 libgl1-mesa-dri, or libosmesa6) and set MUJOCO_GL=egl or osmesa") from None


def frames(model, path, width, height, azimuth, elevation, distance, caption):
    """Yield the trial's frames as (height, width, 3) uint8 arrays."""
    render = renderer(model, width, height)
    data = mujoco.MjData(model)
    camera = mujoco.MjvCamera()
    moving = [b for b in range(1, model.nbody) if model.body_mocapid[b] < 0]  # the robot and its props, not the set
    first = next(body_frames(model, path))[1]
    points = first[moving or list(range(1, model.nbody))]
    camera.lookat[:] = points.mean(axis=0)
    camera.distance = distance or max(1.0, 3.0 * float(np.ptp(points, axis=0).max()))
    camera.azimuth, camera.elevation = azimuth, elevation
    options = mujoco.MjvOption()
    options.flags[mujoco.mjtVisFlag.mjVIS_RANGEFINDER] = False  # IR rays would hide small robots
    try:
        for k in range(len(path.time)):
            data.qpos[:] = path.qpos[k]
            if model.nmocap:
                data.mocap_pos[:] = path.mocap_pos[k]
            mujoco.mj_forward(model, data)
            render.update_scene(data, camera, options)
            yield overlay(render.render(), caption(k))
    finally:
        render.close()


def run(args) -> list:
    import imageio.v2 as imageio

    record = open_run(args.run)
    experiment = rebuild(record)
    path = trajectory(record, args.generation, args.trial, experiment=experiment)
    generation = path.info.get("generation")
    out = output_path(args.out, pathlib.Path(args.run), f"replay_gen{generation:05d}_trial{args.trial:03d}.mp4")
    if out.suffix.lower() != ".mp4":
        raise FarsaError(f"--out {out}: the replay is an MP4 video; give a path ending in .mp4")
    out.parent.mkdir(parents=True, exist_ok=True)
    fps = 1.0 / experiment.control_dt

    def caption(k):
        return (f"t {path.time[k]:5.2f} s   generation {generation}   trial {args.trial}   "
                f"trial fitness {path.fitness:.3f}")

    partial = out.with_name(out.stem + ".partial.mp4")  # renamed when complete: a video on disk is whole
    with imageio.get_writer(partial, fps=fps, codec="libx264", quality=7, macro_block_size=8) as writer:
        for frame in frames(experiment.model, path, args.width, args.height, args.azimuth, args.elevation, args.distance,
                            caption):
            writer.append_data(frame)
    partial.replace(out)
    print(f"{len(path.time)} frames at {fps:g} fps, trial fitness {path.fitness:.4g}")
    return [out]
