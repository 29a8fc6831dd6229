"""`replay RUN [--generation G] [--trial K] [--out video.mp4]`: an offscreen-rendered video.

The best individual of generation G (default: the last) on trial K, rendered by MuJoCo's
Renderer (EGL or OSMesa: no display needed) at the control rate, with the time and the
trial's fitness written over each frame, on a copy of the world made readable: a sky, a
floor, shadows, and targets drawn large.
"""

from __future__ import annotations

import pathlib

import mujoco
import numpy as np

from ..errors import FarsaError
from ..runs.rerun import rebuild, trajectory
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


def readable(xml: str) -> mujoco.MjModel:
    """The compiled world with what a person needs to read it, and no change to what moves:
    a sky, a checkered floor (where the world has none; it touches nothing), a sun that casts
    shadows, and targets drawn as large opaque red spheres. Bodies and joints are the same, so
    a trajectory's qpos play on it as they are."""
    spec = mujoco.MjSpec.from_string(xml)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    sky = spec.add_texture(name="farsa_sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
                           builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT, rgb1=[0.55, 0.7, 0.9], rgb2=[0.95, 0.96, 1.0],
                           width=256, height=1536)
    assert sky is not None
    if not np.any(model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE):
        spec.add_texture(name="farsa_floor", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
                         rgb1=[0.82, 0.82, 0.78], rgb2=[0.7, 0.7, 0.66], mark=mujoco.mjtMark.mjMARK_EDGE,
                         markrgb=[0.5, 0.5, 0.5], width=512, height=512)
        floor = spec.add_material(name="farsa_floor", texrepeat=[8, 8])
        floor.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "farsa_floor"
        below = float(data.xpos[1:, 2].min()) - 0.6  # a robot without a floor: well below its lowest part
        spec.worldbody.add_geom(name="farsa_floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[2.0, 2.0, 0.05],
                                pos=[float(data.xpos[1:, 0].mean()), float(data.xpos[1:, 1].mean()), below],
                                material="farsa_floor", contype=0, conaffinity=0)
    spec.worldbody.add_light(name="farsa_sun", pos=[0.5, -0.5, 3.0], dir=[-0.15, 0.15, -1.0], castshadow=True,
                             type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, diffuse=[0.7, 0.7, 0.7], specular=[0.2, 0.2, 0.2],
                             bulbradius=0.0)  # hard shadows: soft ones come out speckled offscreen
    spec.visual.quality.shadowsize = 4096
    spec.visual.headlight.diffuse = [0.45, 0.45, 0.45]
    spec.visual.headlight.ambient = [0.3, 0.3, 0.3]
    for site in spec.sites:
        if site.name.endswith("target"):
            site.size = [0.025, 0.0, 0.0]
            site.rgba = [0.95, 0.1, 0.1, 1.0]
    readable_model = spec.compile()
    if (readable_model.nq, readable_model.nbody, readable_model.nmocap) != (model.nq, model.nbody, model.nmocap):
        raise FarsaError("the readable copy of the world changed its bodies; this is a farsa bug")
    return readable_model


def camera_on(model: mujoco.MjModel, xpos: np.ndarray, azimuth: float = 30.0, elevation: float = -20.0,
              distance: float | None = None) -> mujoco.MjvCamera:
    """A camera on the robot and its props (bodies at `xpos`, not the mocap set), far enough to see them whole."""
    camera = mujoco.MjvCamera()
    moving = [b for b in range(1, model.nbody) if model.body_mocapid[b] < 0]
    points = xpos[moving or list(range(1, model.nbody))]
    camera.lookat[:] = points.mean(axis=0)
    camera.distance = distance or max(1.0, 3.0 * float(np.ptp(points, axis=0).max()))
    camera.azimuth, camera.elevation = azimuth, elevation
    return camera


def scene_options() -> mujoco.MjvOption:
    options = mujoco.MjvOption()
    options.flags[mujoco.mjtVisFlag.mjVIS_RANGEFINDER] = False  # IR rays would hide small robots
    return options


def frames(model, path, width, height, azimuth, elevation, distance, caption):
    """Yield the trial's frames as (height, width, 3) uint8 arrays."""
    render = renderer(model, width, height)
    data = mujoco.MjData(model)
    camera = camera_on(model, next(body_frames(model, path))[1], azimuth, elevation, distance)
    options = scene_options()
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
        for frame in frames(readable(experiment.xml), path, args.width, args.height, args.azimuth, args.elevation,
                            args.distance, caption):
            writer.append_data(frame)
    partial.replace(out)
    print(f"{len(path.time)} frames at {fps:g} fps, trial fitness {path.fitness:.4g}")
    return [out]
