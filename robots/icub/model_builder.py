"""Derive a mesh-free MuJoCo model of the iCub upper body from the official URDF.

The URDF ships with the `icub-models` package (CC BY-SA 4.0, Istituto Italiano di
Tecnologia); the derived model keeps that licence (see README.md here).

What the derivation does, and why:
- drops the legs: the experiments use a fixed-base upper body;
- keeps CAD inertias from a real-robot model (the Gazebo ones carry 0.01 kg m^2 stand-ins);
- replaces every mesh by one capsule fitted to the mesh's vertices (principal axis),
  because convex-hull collision on the raw meshes gives ~100 self-contacts and NaNs;
- adds, for the links the hand and the ball can meet (constants.HULL_LINKS), a second
  shape: the mesh's convex hull (MuJoCo computes it from the vertices). A capsule fitted
  to the forearm bulges 1-2 cm past its real surface beside the palm, a pocket that held
  balls; the robot component keeps one of the two shapes per link (robot.hull_links);
- loads with fusestatic off so that `l_hand_dh_frame` / `r_hand_dh_frame` survive as
  sites, then fuses the static links;
- adds the palm-centre sites `l_palm` / `r_palm`.

The result is cached as XML under the user cache dir, keyed by the icub-models version
and this file's hash, so the URDF is only parsed on first use.
"""

from __future__ import annotations

import functools
import hashlib
import os
import pathlib
import xml.etree.ElementTree as ET
from importlib import metadata

import mujoco
import numpy as np

from farsa.errors import FarsaError, closest

from . import constants

LEG_ROOT_JOINTS = ("l_hip_pitch", "r_hip_pitch")


def urdf_path(model_name: str = constants.URDF_MODEL) -> pathlib.Path:
    import icub_models

    try:
        return pathlib.Path(icub_models.get_model_file(model_name))
    except FileNotFoundError:
        names = sorted(icub_models.get_robot_names())
        raise FarsaError(
            f"icub-models has no model '{model_name}' (robot.urdf_model){closest(model_name, names)}; "
            f"available: {', '.join(names)}"
        ) from None


def _mesh_dir(urdf: pathlib.Path) -> pathlib.Path:
    # <prefix>/share/iCub/robots/<name>/model.urdf -> <prefix>/share/iCub/meshes
    return urdf.parent.parent.parent / "meshes"


def _read_stl(path: pathlib.Path) -> np.ndarray:
    """Vertices (n, 3) of a binary STL file."""
    raw = path.read_bytes()
    count = int(np.frombuffer(raw, np.uint32, 1, 80)[0])
    if len(raw) != 84 + 50 * count:
        raise ValueError(f"{path} is not a binary STL file")
    tri = np.frombuffer(raw, np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), count, 84)
    return tri["v"].reshape(-1, 3).astype(np.float64)


def _rpy_matrix(rpy) -> np.ndarray:
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def _floats(text: str | None, default: str) -> np.ndarray:
    return np.array([float(v) for v in (text or default).split()])


def fit_capsule(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """A capsule (from, to, radius) around a point cloud, along its principal axis."""
    centre = points.mean(axis=0)
    _, _, vt = np.linalg.svd(points - centre, full_matrices=False)
    axis = vt[0]
    t = (points - centre) @ axis
    radial = np.linalg.norm((points - centre) - np.outer(t, axis), axis=1)
    # the 90th percentile keeps thin protrusions (cables, screws) from inflating it
    radius = float(max(np.percentile(radial, 90), 0.005))
    lo, hi = np.percentile(t, 2) + radius, np.percentile(t, 98) - radius
    if hi - lo < 1e-3:  # a compact part: a near-sphere, since fromto needs two points
        mid = 0.5 * (lo + hi)
        lo, hi = mid - 5e-4, mid + 5e-4
    return centre + lo * axis, centre + hi * axis, radius


def _upper_body_urdf(urdf: pathlib.Path) -> tuple[str, dict[str, np.ndarray]]:
    """URDF text without legs or geometry, and each link's mesh vertices in its frame."""
    tree = ET.parse(urdf)
    root = tree.getroot()
    joints = root.findall("joint")
    children: dict[str, list[ET.Element]] = {}
    for joint in joints:
        children.setdefault(joint.find("parent").get("link"), []).append(joint)

    dropped_links: set[str] = set()
    stack = [j for j in joints if j.get("name") in LEG_ROOT_JOINTS]
    while stack:
        joint = stack.pop()
        root.remove(joint)
        child = joint.find("child").get("link")
        dropped_links.add(child)
        stack.extend(children.get(child, []))

    mesh_dir = _mesh_dir(urdf)
    vertices: dict[str, np.ndarray] = {}
    for link in list(root.findall("link")):
        name = link.get("name")
        if name in dropped_links:
            root.remove(link)
            continue
        for geometry in link.findall("visual") + link.findall("collision"):
            mesh = geometry.find("geometry/mesh")
            if geometry.tag == "visual" and mesh is not None:
                origin = geometry.find("origin")
                xyz = _floats(origin.get("xyz") if origin is not None else None, "0 0 0")
                rpy = _floats(origin.get("rpy") if origin is not None else None, "0 0 0")
                scale = _floats(mesh.get("scale"), "1 1 1")
                file = mesh_dir / mesh.get("filename").removeprefix("package://iCub/meshes/")
                local = _read_stl(file) * scale
                vertices[name] = local @ _rpy_matrix(rpy).T + xyz
            link.remove(geometry)

    extension = ET.SubElement(root, "mujoco")
    ET.SubElement(extension, "compiler", fusestatic="false", discardvisual="false", balanceinertia="true")
    return ET.tostring(root, encoding="unicode"), vertices


@functools.lru_cache(maxsize=2)
def link_meshes(model_name: str = constants.URDF_MODEL) -> dict[str, np.ndarray]:
    """Each upper-body link's visual mesh from icub-models, as triangles (n, 3, 3) in the link's
    frame: what a viewer draws in place of the link's collision shape."""
    _, vertices = _upper_body_urdf(urdf_path(model_name))
    return {link: points.reshape(-1, 3, 3) for link, points in vertices.items()}


def build_xml(model_name: str = constants.URDF_MODEL) -> str:
    """The derived upper-body MJCF, as XML text."""
    urdf = urdf_path(model_name)
    try:
        text, vertices = _upper_body_urdf(urdf)
        spec = mujoco.MjSpec.from_string(text)
    except (ET.ParseError, ValueError, OSError, AttributeError) as err:
        raise FarsaError(f"the iCub model file {urdf} is broken ({str(err).splitlines()[0]}); "
                         "reinstall it: pip install --force-reinstall icub-models") from None
    spec.modelname = "icub"
    spec.compiler.degree = False

    for body in spec.bodies:
        points = vertices.get(body.name)
        if points is None or len(points) < 4:
            continue
        start, end, radius = fit_capsule(points)
        body.add_geom(
            name=f"{body.name}_capsule",
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=np.concatenate([start, end]),
            size=[radius, 0, 0],
            mass=0,  # inertias come from the URDF, not from the capsule
            rgba=[0.85, 0.85, 0.85, 1.0],
        )

    for link in constants.HULL_LINKS:
        points = np.unique(vertices[link].round(6), axis=0)
        spec.add_mesh(name=f"{link}_hull", uservert=points.ravel().tolist())
        spec.body(link).add_geom(name=f"{link}_hull", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f"{link}_hull",
                                 mass=0, rgba=[0.85, 0.85, 0.85, 1.0])

    for side in ("l", "r"):
        frame = spec.body(f"{side}_hand_dh_frame")
        frame.add_site(name=f"{side}_hand_dh_frame", size=[0.005, 0, 0], rgba=[0, 0, 1, 1])
        frame.add_site(name=f"{side}_palm", pos=constants.PALM_OFFSET[side], size=[0.008, 0, 0], rgba=[1, 0, 0, 1])

    for joint in spec.joints:
        joint.damping = [constants.JOINT_DAMPING, 0, 0]
        joint.armature = constants.JOINT_ARMATURE

    # static links stay bodies here (dm_control's mjcf parser knows no <frame>); the
    # experiment compiler fuses them when it compiles the world
    spec.compile()  # fail here, with MuJoCo's message, rather than at experiment compile
    return spec.to_xml()


def _cache_file(model_name: str) -> pathlib.Path:
    root = pathlib.Path(os.environ.get("FARSA_CACHE", pathlib.Path.home() / ".cache" / "farsa"))
    source = pathlib.Path(__file__).read_bytes() + pathlib.Path(constants.__file__).read_bytes()
    key = hashlib.sha256(
        source + metadata.version("icub-models").encode() + mujoco.__version__.encode()
    ).hexdigest()[:12]
    return root / f"icub-{model_name}-{key}.xml"


def cached_xml(model_name: str = constants.URDF_MODEL) -> str:
    """The derived MJCF, built on first use and then read from the cache."""
    path = _cache_file(model_name)
    if path.is_file():
        xml = path.read_text()
        try:
            mujoco.MjModel.from_xml_string(xml)
            return xml
        except ValueError:  # a damaged cache is rebuilt, not trusted
            path.unlink(missing_ok=True)
    xml = build_xml(model_name)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text(xml)
    os.replace(tmp, path)  # atomic, so parallel jobs never read half a file
    return xml
