"""A 2-D kinematic engine for differential-drive robots on a flat floor (FARSA's kinematic mode).

No dynamics: each robot moves exactly as its wheels' commanded speeds say (the arc of a
differential drive, exact over each substep of at most `timestep`), and a robot that
overlaps a wall, a prop or another robot is pushed back out along the contact normal
(circle-box and circle-circle collisions). What the sensors read follows from the same geometry:
sites move rigidly with their robot, and MuJoCo rangefinder sensors become ray casts
against the walls (upright boxes), the upright cylinders (static or mocap) and the other
robots' bodies, each within its height, so an IR sensor reads the same on both engines.

It runs models the wheeled robots' compiler output: robots on free joints whose only
other joints are wheels driven by velocity actuators; refused models get a one-line
reason at compile time. All B simulations advance in one numba kernel, parallel over
simulations.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numba
import numpy as np

from farsa.errors import FarsaError
from farsa.interfaces import ComponentConfig, Engine
from farsa.registry import register

from ._batch import ArraySimulation, numba_threads, running
from farsa.ranges import ranged


@dataclasses.dataclass
class Kinematic2dEngineConfig(ComponentConfig):
    name: str = "kinematic2d"
    timestep: float = ranged(0.05, gt=0, le=1)  # s, the longest substep (arcs are exact: it only paces the collision checks)
    threads: int = ranged(0, ge=0, le=1024)  # 0: every core


def _yaw(mat: np.ndarray) -> float:
    return float(np.arctan2(mat[3], mat[0]))


@register("engine", "kinematic2d")
class Kinematic2dEngine(Engine):
    Config = Kinematic2dEngineConfig

    def configure(self, arena, control_dt: float) -> None:
        self.substeps = max(1, int(np.ceil(control_dt / self.cfg.timestep - 1e-9)))  # equal substeps, none longer
        self.control_dt = control_dt

    @property
    def threads(self) -> int:
        return numba_threads(self.cfg.threads)

    # -- what the model must be -------------------------------------------------------------
    def check(self, model: mujoco.MjModel, fields=()) -> None:
        """Refuse, at compile time, a world this engine cannot run."""
        self._layout(model, fields)

    def _layout(self, model: mujoco.MjModel, fields=()) -> dict:
        unknown = sorted(set(fields) - {"sensordata"})
        if unknown:
            raise FarsaError(f"engine=kinematic2d computes positions and rangefinders only, not {', '.join(unknown)}; use engine=dynamic")
        other = [model.sensor(s).name for s in range(model.nsensor) if model.sensor_type[s] != mujoco.mjtSensor.mjSENS_RANGEFINDER]
        if other:
            raise FarsaError(f"engine=kinematic2d emulates rangefinder sensors only; {', '.join(other)} need engine=dynamic")
        free = np.flatnonzero(model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)
        if not len(free):
            raise FarsaError("engine=kinematic2d moves mobile robots (a free joint each); this world has none: use engine=dynamic")
        roots = model.jnt_bodyid[free]
        root_of = np.full(model.nbody, -1)  # which robot each body belongs to
        for r, body in enumerate(roots):
            for b in range(model.nbody):
                ancestor = b
                while ancestor not in (0, body):
                    ancestor = model.body_parentid[ancestor]
                if ancestor == body:
                    root_of[b] = r
        wheel_joint = {}
        for a in range(model.nu):
            joint = model.actuator_trnid[a, 0]
            velocity = (model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT
                        and model.actuator_biastype[a] == mujoco.mjtBias.mjBIAS_AFFINE
                        and model.actuator_biasprm[a, 1] == 0 and model.actuator_biasprm[a, 2] < 0)
            if not velocity or model.jnt_type[joint] != mujoco.mjtJoint.mjJNT_HINGE or root_of[model.jnt_bodyid[joint]] < 0:
                raise FarsaError(f"engine=kinematic2d drives wheels with velocity actuators only; "
                                 f"actuator {model.actuator(a).name} needs engine=dynamic")
            wheel_joint[int(joint)] = a
        for j in range(model.njnt):
            if model.jnt_type[j] != mujoco.mjtJoint.mjJNT_FREE and j not in wheel_joint:
                raise FarsaError(f"engine=kinematic2d moves wheels only; joint {model.joint(j).name} needs engine=dynamic")
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)
        robots = []
        for r, body in enumerate(roots):
            wheels = [j for j in wheel_joint if root_of[model.jnt_bodyid[j]] == r]
            if len(wheels) != 2:
                raise FarsaError(f"engine=kinematic2d needs two driven wheels per robot; body {model.body(body).name} has {len(wheels)}")
            rot = data.xmat[body].reshape(3, 3)
            side = [(rot.T @ (data.xpos[model.jnt_bodyid[j]] - data.xpos[body]))[1] for j in wheels]
            left, right = (wheels[0], wheels[1]) if side[0] > side[1] else (wheels[1], wheels[0])
            radius = [model.geom_size[g, 0] for g in range(model.ngeom) if model.geom_bodyid[g] == model.jnt_bodyid[left]
                      and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CYLINDER]
            body_geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] == body and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CYLINDER]
            if not radius or not body_geoms:
                raise FarsaError(f"engine=kinematic2d needs cylinder wheels and a cylinder body on robot {model.body(body).name}")
            chassis = max(body_geoms, key=lambda g: model.geom_size[g, 0])
            z = data.geom_xpos[chassis, 2]
            robots.append(dict(qpos=model.jnt_qposadr[free[r]], dof=model.jnt_dofadr[free[r]], body=body,
                               left=(wheel_joint[left], model.jnt_qposadr[left], model.jnt_dofadr[left]),
                               right=(wheel_joint[right], model.jnt_qposadr[right], model.jnt_dofadr[right]),
                               wheel_radius=radius[0], wheel_base=abs(side[0] - side[1]),
                               radius=model.geom_size[chassis, 0], z=(z - model.geom_size[chassis, 1], z + model.geom_size[chassis, 1])))
        return dict(robots=robots, root_of=root_of, data=data)

    def start(self, model: mujoco.MjModel, nsim: int, fields=()) -> "Kinematic2dSimulation":
        return Kinematic2dSimulation(model, nsim, self.threads, self._layout(model, fields), self.substeps, self.control_dt)

    def describe(self) -> dict:
        return {"name": self.name, "timestep_s": self.control_dt / self.substeps, "substeps_per_control_step": self.substeps,
                "motion": "exact differential-drive arcs, circle-box and circle-circle push-out", "threads": self.threads}


class Kinematic2dSimulation(ArraySimulation):
    engine_name = "kinematic2d"

    def __init__(self, model: mujoco.MjModel, nsim: int, threads: int, layout: dict, substeps: int, control_dt: float):
        super().__init__(model, nsim, threads)
        self.substeps, self.control_dt = substeps, control_dt
        robots, data, root_of = layout["robots"], layout["data"], layout["root_of"]
        self.sensordata = np.zeros((nsim, model.nsensordata))
        # robots: qpos adr, dof adr, (ctrl, qpos, dof) of each wheel; wheel radius, base, body radius, z range
        ints = np.array([[r["qpos"], r["dof"], *r["left"], *r["right"]] for r in robots], dtype=np.int64)
        floats = np.array([[r["wheel_radius"], r["wheel_base"], r["radius"], *r["z"]] for r in robots])
        # obstacles: upright boxes (x, y, yaw, half x, half y, z low, z high, cos yaw, sin yaw, half diagonal) and cylinders
        # (x, y, radius, z low, z high, mocap id or -1), from the world's geoms
        boxes, circles = [], []
        for g in range(model.ngeom):
            body, kind = model.geom_bodyid[g], model.geom_type[g]
            visual = model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0
            if root_of[body] >= 0 or kind == mujoco.mjtGeom.mjGEOM_PLANE or visual:
                continue
            mocap = model.body_mocapid[body]
            if body != 0 and mocap < 0:
                raise FarsaError(f"engine=kinematic2d takes static or mocap props only; geom {model.geom(g).name} moves freely")
            pos, size = data.geom_xpos[g], model.geom_size[g]
            if kind == mujoco.mjtGeom.mjGEOM_BOX and mocap < 0:
                yaw = _yaw(data.geom_xmat[g])
                boxes.append([pos[0], pos[1], yaw, size[0], size[1], pos[2] - size[2], pos[2] + size[2], np.cos(yaw), np.sin(yaw),
                              np.hypot(size[0], size[1])])
            elif kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
                offset = pos - (data.xpos[body] if mocap >= 0 else 0.0)
                circles.append([offset[0], offset[1], size[0], pos[2] - size[1], pos[2] + size[1], mocap])
            else:
                raise FarsaError(f"engine=kinematic2d knows upright boxes and cylinders; geom {model.geom(g).name} needs engine=dynamic")
        # sites: owning robot (or -1), position and z axis in the robot's frame (world's if none)
        site_robot = root_of[model.site_bodyid].astype(np.int64)
        site_local, site_axis = np.zeros((model.nsite, 3)), np.zeros((model.nsite, 3))
        site_mocap = model.body_mocapid[model.site_bodyid].astype(np.int64)
        for s in range(model.nsite):
            axis = data.site_xmat[s].reshape(3, 3)[:, 2]
            if site_robot[s] >= 0:
                body = robots[site_robot[s]]["body"]
                rot = data.xmat[body].reshape(3, 3)
                site_local[s], site_axis[s] = rot.T @ (data.site_xpos[s] - data.xpos[body]), rot.T @ axis
            elif site_mocap[s] >= 0:
                site_local[s], site_axis[s] = data.site_xpos[s] - data.xpos[model.site_bodyid[s]], axis
            else:
                site_local[s], site_axis[s] = data.site_xpos[s], axis
        rangefinders = np.flatnonzero(model.sensor_type == mujoco.mjtSensor.mjSENS_RANGEFINDER)
        ray_site = model.sensor_objid[rangefinders].astype(np.int64)
        ray_adr = model.sensor_adr[rangefinders].astype(np.int64)
        ray_cutoff = np.where(model.sensor_cutoff[rangefinders] > 0, model.sensor_cutoff[rangefinders], np.inf)
        self._robots = (ints, floats)
        self._world = (np.array(boxes).reshape(-1, 10), np.array(circles).reshape(-1, 6))
        # rays from one spot (an IR sensor's cone) share one cull of what lies within reach
        same = np.zeros(len(ray_site), dtype=bool)
        same[1:] = (site_robot[ray_site[1:]] == site_robot[ray_site[:-1]]) & (ray_cutoff[1:] == ray_cutoff[:-1]) \
            & np.all(site_local[ray_site[1:]] == site_local[ray_site[:-1]], axis=1)
        self._sites = (site_robot, site_mocap, site_local, site_axis, ray_site, ray_adr, ray_cutoff, ~same)
        self.robot_count = len(robots)

    def field(self, name: str) -> np.ndarray:
        if name == "sensordata":
            return self.sensordata
        return super().field(name)

    def forward(self) -> None:
        self._forward(None)

    def _forward(self, ids) -> None:
        _sense(self.qpos, self.mocap_pos, self.site_xpos, self.sensordata, self._active(ids), *self._robots, *self._world, *self._sites)

    def step(self, ids=None) -> None:
        """One control step of the simulations `ids` (None: all); the others stay as they are."""
        ids = running(ids, self.failed)
        active = self._active(ids)
        _move(self.qpos, self.qvel, self.ctrl, self.mocap_pos, active, self.substeps, self.control_dt / self.substeps,
              *self._robots, *self._world)
        self.failed |= ~np.isfinite(self.qpos).all(axis=1)  # a NaN command ends only its own trial
        if self.failed.any():
            self.qpos[self.failed] = np.nan_to_num(self.qpos[self.failed])
        self._forward(ids)


@numba.njit(cache=True)
def _push_out_of_box(x, y, radius, box):  # pragma: no cover - compiled
    """(x, y) moved out of the upright box if the circle overlaps it, and whether it did."""
    c, s = box[7], box[8]
    dx, dy = x - box[0], y - box[1]
    lx, ly = c * dx + s * dy, -s * dx + c * dy  # in the box's frame
    qx, qy = min(max(lx, -box[3]), box[3]), min(max(ly, -box[4]), box[4])
    ex, ey = lx - qx, ly - qy
    d = np.sqrt(ex * ex + ey * ey)
    if d >= radius:
        return x, y, False
    if d > 1e-12:
        lx, ly = qx + ex / d * radius, qy + ey / d * radius
    elif box[3] - abs(lx) < box[4] - abs(ly):  # centre inside: out through the nearer side
        lx = np.sign(lx) * (box[3] + radius)
    else:
        ly = np.sign(ly) * (box[4] + radius)
    return box[0] + c * lx - s * ly, box[1] + s * lx + c * ly, True


@numba.njit(parallel=True, cache=True)
def _move(qpos, qvel, ctrl, mocap_pos, active, substeps, dt, ints, floats, boxes, circles):  # pragma: no cover - compiled
    nsim, nrobot = qpos.shape[0], ints.shape[0]
    total = substeps * dt
    for b in numba.prange(nsim):
        if not active[b]:
            continue
        for r in range(nrobot):
            a = ints[r, 0]
            qw, qz = qpos[b, a + 3], qpos[b, a + 6]  # a flat robot: (cos(yaw/2), 0, 0, sin(yaw/2))
            norm = qw * qw + qz * qz
            c, s = (qw * qw - qz * qz) / norm, 2.0 * qw * qz / norm
            x0, y0 = qpos[b, a], qpos[b, a + 1]
            wl, wr = ctrl[b, ints[r, 2]], ctrl[b, ints[r, 5]]
            rad, base = floats[r, 0], floats[r, 1]
            v, w = rad * (wl + wr) / 2.0, rad * (wr - wl) / base
            cw, sw = np.cos(w * dt), np.sin(w * dt)  # each substep turns the heading by w dt
            x, y = x0, y0
            for _ in range(substeps):
                cn, sn = c * cw - s * sw, s * cw + c * sw
                if abs(w) > 1e-9:  # the exact arc
                    x += v / w * (sn - s)
                    y -= v / w * (cn - c)
                else:
                    x += v * dt * c
                    y += v * dt * s
                c, s = cn, sn
                for k in range(boxes.shape[0]):
                    if boxes[k, 5] <= floats[r, 4] and boxes[k, 6] >= floats[r, 3]:
                        x, y, _ = _push_out_of_box(x, y, floats[r, 2], boxes[k])
                for k in range(circles.shape[0]):
                    cx, cy = circles[k, 0], circles[k, 1]
                    m = int(circles[k, 5])
                    if m >= 0:
                        cx += mocap_pos[b, m, 0]
                        cy += mocap_pos[b, m, 1]
                    ex, ey = x - cx, y - cy
                    d, reach = np.sqrt(ex * ex + ey * ey), floats[r, 2] + circles[k, 2]
                    if d < reach and d > 1e-12:
                        x, y = cx + ex / d * reach, cy + ey / d * reach
                for o in range(r):  # robots already moved this step: push this one out of them
                    ao = ints[o, 0]
                    ex, ey = x - qpos[b, ao], y - qpos[b, ao + 1]
                    d, reach = np.sqrt(ex * ex + ey * ey), floats[r, 2] + floats[o, 2]
                    if d < reach and d > 1e-12:
                        x, y = qpos[b, ao] + ex / d * reach, qpos[b, ao + 1] + ey / d * reach
            ch, sh = np.cos(w * total / 2), np.sin(w * total / 2)
            qpos[b, a], qpos[b, a + 1] = x, y
            qpos[b, a + 3], qpos[b, a + 4], qpos[b, a + 5], qpos[b, a + 6] = qw * ch - qz * sh, 0.0, 0.0, qz * ch + qw * sh
            d = ints[r, 1]
            qvel[b, d], qvel[b, d + 1], qvel[b, d + 2] = (x - x0) / total, (y - y0) / total, 0.0
            qvel[b, d + 3], qvel[b, d + 4], qvel[b, d + 5] = 0.0, 0.0, w
            qpos[b, ints[r, 3]] += wl * total
            qpos[b, ints[r, 6]] += wr * total
            qvel[b, ints[r, 4]], qvel[b, ints[r, 7]] = wl, wr


@numba.njit(cache=True)
def _ray_circle(px, py, dx, dy, cx, cy, radius):  # pragma: no cover - compiled
    """Distance along the unit ray to the circle, or -1."""
    ox, oy = px - cx, py - cy
    bb = ox * dx + oy * dy
    cc = ox * ox + oy * oy - radius * radius
    disc = bb * bb - cc
    if disc < 0:
        return -1.0
    root = np.sqrt(disc)
    t = -bb - root
    if t < 0:
        t = -bb + root
    return t if t >= 0 else -1.0


@numba.njit(cache=True)
def _ray_box(px, py, dx, dy, box):  # pragma: no cover - compiled
    """Distance along the unit ray to the upright box's outline, or -1 (box[7:9]: cos, sin of its yaw)."""
    c, s = box[7], box[8]
    ox, oy = px - box[0], py - box[1]
    lx, ly = c * ox + s * oy, -s * ox + c * oy
    ldx, ldy = c * dx + s * dy, -s * dx + c * dy
    near, far = -1e30, 1e30
    if abs(ldx) < 1e-12:
        if abs(lx) > box[3]:
            return -1.0
    else:
        t1, t2 = (-box[3] - lx) / ldx, (box[3] - lx) / ldx
        near, far = max(near, min(t1, t2)), min(far, max(t1, t2))
    if abs(ldy) < 1e-12:
        if abs(ly) > box[4]:
            return -1.0
    else:
        t1, t2 = (-box[4] - ly) / ldy, (box[4] - ly) / ldy
        near, far = max(near, min(t1, t2)), min(far, max(t1, t2))
    if near > far or far < 0:
        return -1.0
    return near if near >= 0 else far


@numba.njit(parallel=True, cache=True)
def _sense(qpos, mocap_pos, site_xpos, sensordata, active, ints, floats, boxes, circles,
           site_robot, site_mocap, site_local, site_axis, ray_site, ray_adr, ray_cutoff, cull):  # pragma: no cover - compiled
    nsim, nsite, nrobot = qpos.shape[0], site_robot.shape[0], ints.shape[0]
    heading = np.empty((nsim, nrobot, 2))  # scratch: one allocation per call, not per simulation
    near_box = np.empty((nsim, boxes.shape[0]), dtype=np.int64)
    near_circle = np.empty((nsim, circles.shape[0] + nrobot, 3))  # x, y, radius
    for b in numba.prange(nsim):
        if not active[b]:
            continue
        cos_yaw, sin_yaw = heading[b, :, 0], heading[b, :, 1]
        for r in range(nrobot):  # qpos holds a flat robot's quaternion (cos(yaw/2), 0, 0, sin(yaw/2))
            a = ints[r, 0]
            w, z = qpos[b, a + 3], qpos[b, a + 6]
            norm = w * w + z * z
            cos_yaw[r], sin_yaw[r] = (w * w - z * z) / norm, 2.0 * w * z / norm
        for s in range(nsite):
            r = site_robot[s]
            if r >= 0:
                a = ints[r, 0]
                c, si = cos_yaw[r], sin_yaw[r]
                site_xpos[b, s, 0] = qpos[b, a] + c * site_local[s, 0] - si * site_local[s, 1]
                site_xpos[b, s, 1] = qpos[b, a + 1] + si * site_local[s, 0] + c * site_local[s, 1]
                site_xpos[b, s, 2] = qpos[b, a + 2] + site_local[s, 2]
            elif site_mocap[s] >= 0:
                for k in range(3):
                    site_xpos[b, s, k] = mocap_pos[b, site_mocap[s], k] + site_local[s, k]
            else:
                for k in range(3):
                    site_xpos[b, s, k] = site_local[s, k]
        nbox, ncircle = 0, 0
        for i in range(ray_site.shape[0]):
            s = ray_site[i]
            r = site_robot[s]
            px, py, pz = site_xpos[b, s, 0], site_xpos[b, s, 1], site_xpos[b, s, 2]
            ax, ay, az = site_axis[s, 0], site_axis[s, 1], site_axis[s, 2]
            if r >= 0:
                ax, ay = cos_yaw[r] * ax - sin_yaw[r] * ay, sin_yaw[r] * ax + cos_yaw[r] * ay
            if az < -0.9:  # looking down: the floor (z = 0)
                sensordata[b, ray_adr[i]] = pz / -az
                continue
            norm = np.sqrt(ax * ax + ay * ay)
            if norm < 1e-9:
                sensordata[b, ray_adr[i]] = -1.0
                continue
            dx, dy = ax / norm, ay / norm
            reach = ray_cutoff[i]
            if cull[i]:  # what lies within reach of this spot, at its height
                nbox, ncircle = 0, 0
                for k in range(boxes.shape[0]):
                    if boxes[k, 5] <= pz and pz <= boxes[k, 6] \
                            and max(abs(px - boxes[k, 0]), abs(py - boxes[k, 1])) - boxes[k, 9] < reach:
                        near_box[b, nbox] = k
                        nbox += 1
                for k in range(circles.shape[0]):
                    if circles[k, 3] <= pz and pz <= circles[k, 4]:
                        cx, cy = circles[k, 0], circles[k, 1]
                        m = int(circles[k, 5])
                        if m >= 0:
                            cx += mocap_pos[b, m, 0]
                            cy += mocap_pos[b, m, 1]
                        if max(abs(px - cx), abs(py - cy)) - circles[k, 2] < reach:
                            near_circle[b, ncircle, 0], near_circle[b, ncircle, 1] = cx, cy
                            near_circle[b, ncircle, 2] = circles[k, 2]
                            ncircle += 1
                for o in range(nrobot):
                    if o != r and floats[o, 3] <= pz and pz <= floats[o, 4]:
                        ao = ints[o, 0]
                        if max(abs(px - qpos[b, ao]), abs(py - qpos[b, ao + 1])) - floats[o, 2] < reach:
                            near_circle[b, ncircle, 0], near_circle[b, ncircle, 1] = qpos[b, ao], qpos[b, ao + 1]
                            near_circle[b, ncircle, 2] = floats[o, 2]
                            ncircle += 1
            best = 1e30
            for j in range(nbox):
                t = _ray_box(px, py, dx, dy, boxes[near_box[b, j]])
                if 0 <= t < best:
                    best = t
            for j in range(ncircle):
                t = _ray_circle(px, py, dx, dy, near_circle[b, j, 0], near_circle[b, j, 1], near_circle[b, j, 2])
                if 0 <= t < best:
                    best = t
            # as MuJoCo: a hit beyond the cutoff reads as the cutoff, no hit as -1 (what lies
            # beyond the cutoff is skipped, so it may read -1 here: a sensor reads both as nothing)
            sensordata[b, ray_adr[i]] = -1.0 if best >= 1e30 else min(best, reach)
