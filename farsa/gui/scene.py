"""The compiled MuJoCo world as a viser scene: a frame per body, the robot's own looks where it
has them (the iCub's meshes from icub-models) with its collision geoms as an overlay, the other
visible geoms as meshes (trimesh's primitives), a floor grid, lights with shadows; `update`
moves the frames to a state."""

from __future__ import annotations

import mujoco
import numpy as np

# colours that read on the viewer's light background: props stand out from the robot's grey
TARGET_COLOUR = (230, 40, 40)
CONTACT_COLOUR = (230, 0, 160)
HAND_SITE_COLOUR = (250, 200, 0)
COLLISION_COLOUR = (40, 170, 90)  # the overlay of the shapes physics collides, over the robot's looks
# the robot's parts by side, so left and right and the hands read at a glance; props keep their own colours
SIDE_COLOURS = {"l_": (70, 120, 215), "r_": (225, 125, 45)}
HAND_PARTS = ("hand", "palm", "thumb", "index", "middle", "ring", "little", "finger")


def part_colour(body_name: str, rgba: np.ndarray) -> np.ndarray:
    """A robot body's colour (RGBA in [0, 1]): blue on the left, orange on the right, darker for the hand;
    the trunk and head light grey. Bodies of props (no robot prefix) keep the model's colour."""
    if "/" not in body_name:
        return rgba
    part = body_name.split("/")[-1]
    colour = next((np.array(c) / 255 for side, c in SIDE_COLOURS.items() if part.startswith(side)), np.array([0.78, 0.78, 0.76]))
    if any(word in part for word in HAND_PARTS):
        colour = colour * 0.65
    return np.array([*colour, rgba[3]])


def _mesh(model: mujoco.MjModel, g: int):
    """geom g as a trimesh in its body's frame, or None for kinds not drawn (planes are the grid)."""
    import trimesh

    size, kind = model.geom_size[g], model.geom_type[g]
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=size[0])
    elif kind == mujoco.mjtGeom.mjGEOM_ELLIPSOID:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
        mesh.apply_scale(size)
    elif kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
        mesh = trimesh.creation.capsule(height=2 * size[1], radius=size[0], count=[12, 12])
    elif kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
        mesh = trimesh.creation.cylinder(radius=size[0], height=2 * size[1], sections=16)
    elif kind == mujoco.mjtGeom.mjGEOM_BOX:
        mesh = trimesh.creation.box(extents=2 * size)
    elif kind == mujoco.mjtGeom.mjGEOM_MESH:
        m = model.geom_dataid[g]
        start, count = model.mesh_vertadr[m], model.mesh_vertnum[m]
        faces = model.mesh_face[model.mesh_faceadr[m]:model.mesh_faceadr[m] + model.mesh_facenum[m]]
        mesh = trimesh.Trimesh(model.mesh_vert[start:start + count].copy(), faces.copy(), process=False)
    else:
        return None
    rgba = part_colour(model.body(model.geom_bodyid[g]).name, model.geom_rgba[g])
    mesh.visual.face_colors = np.tile((np.clip(rgba, 0, 1) * 255).astype(np.uint8), (len(mesh.faces), 1))
    return mesh


VIEWS = ("the task, from the front", "the task, from the side", "from above", "following the hand", "the whole world")


def framing(model: mujoco.MjModel, data: mujoco.MjData, focus: list[int], view: str = VIEWS[0]) -> tuple[np.ndarray, np.ndarray]:
    """(camera position, look-at point) for a view. The task's views look at its focus sites (the hand and
    the ball or target) from the side of them away from the robot ("the front": facing it), or across,
    or from above; with no focus, or "the whole world", the old overview of every body."""
    centre = data.xpos[1:].mean(axis=0)
    if not focus or view == "the whole world":
        reach = float(np.linalg.norm(data.xpos[1:] - centre, axis=1).max()) + 0.3
        return centre + np.array([2.0, -2.0, 1.3]) * reach, centre
    points = data.site_xpos[focus]
    target = points.mean(axis=0)
    robot = data.xpos[model.body_rootid[model.site_bodyid[focus[0]]]]  # the top body of the hand's robot
    ahead = target - robot
    ahead[2] = 0.0
    ahead = ahead / np.linalg.norm(ahead) if np.linalg.norm(ahead) > 1e-6 else np.array([1.0, 0.0, 0.0])
    distance = max(0.7, 3.0 * float(np.ptp(points, axis=0).max()))
    across = np.array([-ahead[1], ahead[0], 0.0])
    offsets = {"the task, from the front": ahead + np.array([0.0, 0.0, 0.6]), "the task, from the side": across + np.array([0.0, 0.0, 0.4]),
               "from above": 0.15 * ahead + np.array([0.0, 0.0, 1.0]), "following the hand": ahead + np.array([0.0, 0.0, 0.6])}
    offset = offsets[view]
    look = data.site_xpos[focus[0]] if view == "following the hand" else target
    return look + distance * offset / np.linalg.norm(offset), look


def unfused(authored: mujoco.MjSpec) -> mujoco.MjModel:
    """The world compiled again with every body kept: the compiler fuses welded links into their
    parents for physics, which would leave a link's looks without its frame. Joints, and so qpos
    and mocap_pos, are the same as the physics model's."""
    spec = authored.copy()
    spec.compiler.fusestatic = False
    return spec.compile()


LOOKS_FACES = 1000  # at most, a link: the iCub's 146,000 triangles cut to about 18,000, so software WebGL keeps up


def _looks_mesh(triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(vertices, faces) of a link's triangle soup (n, 3, 3): each corner shared once (smooth shading,
    a quarter of the data), then decimated to LOOKS_FACES by trimesh's quadric decimation."""
    import trimesh

    vertices, faces = np.unique(triangles.reshape(-1, 3).round(6), axis=0, return_inverse=True)
    mesh = trimesh.Trimesh(vertices, faces.reshape(-1, 3), process=False)
    if len(mesh.faces) > LOOKS_FACES:
        mesh = mesh.simplify_quadric_decimation(face_count=LOOKS_FACES)
    return np.asarray(mesh.vertices, np.float32), np.asarray(mesh.faces, np.uint32)


class Scene:
    def __init__(self, server, model: mujoco.MjModel, root: str = "/world", qpos: np.ndarray | None = None,
                 focus: list[int] | None = None, spec: mujoco.MjSpec | None = None, looks: dict | None = None):
        """model: the physics model, focus its site ids; with the world's spec before fusing (CompiledWorld.spec)
        and the robot's looks (Robot.visual_meshes), the robot is drawn as it looks, its collision geoms an overlay."""
        looks = looks or {}
        if looks and spec is not None:
            drawn = unfused(spec)
            focus = [drawn.site(model.site(s).name).id for s in focus or []]
            model = drawn
        self.model, self.data, self.root = model, mujoco.MjData(model), root
        self.server, self.focus, self.view, self.reframe = server, list(focus or []), VIEWS[0], False
        scene = server.scene
        scene.set_up_direction("+z")
        if qpos is not None:
            self.data.qpos[:] = qpos
        mujoco.mj_forward(model, self.data)
        centre = self.data.xpos[1:].mean(axis=0)
        reach = float(np.linalg.norm(self.data.xpos[1:] - centre, axis=1).max()) + 0.3
        floor = self._floor_height()
        scene.add_grid(f"{root}/floor", width=6 * reach, height=6 * reach, cell_size=0.1, section_size=0.5,
                       plane_color=(235, 235, 228), plane_opacity=1.0, shadow_opacity=0.3, position=(centre[0], centre[1], floor))
        position, look_at = framing(model, self.data, self.focus)
        server.initial_camera.position, server.initial_camera.look_at = tuple(position), tuple(look_at)
        scene.add_light_directional(f"{root}/sun", intensity=2.0, cast_shadow=True, position=(1.5, -1.0, 3.0),
                                    wxyz=_looking_down())
        scene.add_light_ambient(f"{root}/sky", intensity=0.6)
        self.frames, self.collision_shapes = {}, []
        self._sent = np.full((model.nbody, 7), np.nan)  # the poses the page has: none yet
        for body in range(1, model.nbody):
            name, body_name = f"{root}/b{body}", model.body(body).name
            self.frames[body] = scene.add_frame(name, show_axes=False)
            triangles = looks.get(body_name.split("/")[-1]) if "/" in body_name else None
            if triangles is not None:
                colour = part_colour(body_name, np.ones(4))[:3]
                scene.add_mesh_simple(f"{name}/looks", *_looks_mesh(triangles), color=tuple(int(c * 255) for c in colour), cast_shadow=False)
            for g in np.flatnonzero(model.geom_bodyid == body):
                if model.geom_rgba[g, 3] == 0 or model.geom_group[g] > 2:
                    continue
                mesh = _mesh(model, g)
                if mesh is None:
                    continue
                where = {"position": tuple(model.geom_pos[g]), "wxyz": tuple(model.geom_quat[g])}
                if triangles is None:
                    scene.add_mesh_trimesh(f"{name}/g{g}", mesh, **where)
                else:  # what physics collides, drawn over the looks on demand (a capsule fatter than the arm shows)
                    self.collision_shapes.append(scene.add_mesh_simple(
                        f"{name}/g{g}", np.asarray(mesh.vertices, np.float32), np.asarray(mesh.faces, np.uint32),
                        color=COLLISION_COLOUR, opacity=0.5, visible=False, **where))
        if self.focus:  # the hand's site (the palm), where the task measures the hand
            import trimesh

            marker = trimesh.creation.icosphere(subdivisions=2, radius=0.012)
            marker.visual.face_colors = np.tile((*HAND_SITE_COLOUR, 255), (len(marker.faces), 1))
            hand = self.focus[0]
            scene.add_mesh_trimesh(f"{root}/b{model.site_bodyid[hand]}/hand_site", marker, position=tuple(model.site_pos[hand]))
        # sites that mark what matters (the reach target): drawn large and bright
        for s in range(model.nsite):
            if model.site(s).name.endswith("target") and model.site_bodyid[s] > 0:
                import trimesh

                marker = trimesh.creation.icosphere(subdivisions=2, radius=0.025)
                marker.visual.face_colors = np.tile((*TARGET_COLOUR, 255), (len(marker.faces), 1))
                scene.add_mesh_trimesh(f"{root}/b{model.site_bodyid[s]}/site{s}", marker, position=tuple(model.site_pos[s]))

    def show_collision_shapes(self, shown: bool) -> None:
        for shape in self.collision_shapes:
            shape.visible = shown

    def set_view(self, view: str) -> None:
        """Move every open page's camera to a view (VIEWS); "following the hand" keeps it on the hand."""
        self.view = view
        self._aim()

    def show_contacts(self, contacts: list) -> None:
        """Each contact as a dot, and its normal force as a line along the normal (2 cm a newton, at most 15 cm)."""
        points = np.array([c[2] for c in contacts]).reshape(-1, 3)
        tips = np.array([c[2] + c[3] * min(0.02 * c[4], 0.15) for c in contacts]).reshape(-1, 3)
        scene = self.server.scene
        scene.add_point_cloud(f"{self.root}/contacts", points, colors=CONTACT_COLOUR, point_size=0.012, point_shape="circle",
                              visible=bool(len(points)))
        scene.add_line_segments(f"{self.root}/contact_forces", np.stack([points, tips], axis=1).reshape(-1, 2, 3),
                                colors=CONTACT_COLOUR, thickness=0.004, visible=bool(len(points)))

    def frame_next_state(self) -> None:
        """Aim the camera at the next state drawn: a trial's start, where its ball or target is."""
        self.reframe = True

    def _aim(self) -> None:
        position, look_at = framing(self.model, self.data, self.focus, self.view)
        self.server.initial_camera.position, self.server.initial_camera.look_at = tuple(position), tuple(look_at)
        for client in self.server.get_clients().values():
            with client.atomic():
                client.camera.position, client.camera.look_at = tuple(position), tuple(look_at)

    def _floor_height(self) -> float:
        planes = np.flatnonzero(self.model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE)
        if len(planes):
            return float(self.data.geom_xpos[planes[0], 2])
        return float(min(self.data.xpos[1:, 2].min() - 0.6, 0.0))  # below a robot without a floor

    def update(self, qpos: np.ndarray, mocap_pos: np.ndarray | None = None) -> None:
        self.data.qpos[:] = qpos
        if self.model.nmocap and mocap_pos is not None:
            self.data.mocap_pos[:] = mocap_pos
        mujoco.mj_kinematics(self.model, self.data)
        poses = np.concatenate([self.data.xpos, self.data.xquat], axis=1)
        for body in np.flatnonzero(np.any(poses != self._sent, axis=1)):  # a message per body that moved, not per body
            if body in self.frames:
                self.frames[body].position = tuple(self.data.xpos[body])
                self.frames[body].wxyz = tuple(self.data.xquat[body])
        self._sent = poses
        if self.reframe or (self.view == "following the hand" and self.focus):
            self.reframe = False
            self._aim()


def _looking_down() -> tuple:
    """A light's orientation from above and to the side (its -z toward the scene)."""
    quat = np.zeros(4)
    mujoco.mju_axisAngle2Quat(quat, np.array([1.0, 0.5, 0.0]) / np.sqrt(1.25), np.radians(35))
    return tuple(quat)
