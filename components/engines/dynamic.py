"""MuJoCo physics for a whole batch at once, through `mujoco.batch.Batch`.

Each control step is `substeps` calls of mj_step, run in C on `threads` threads (0: all
cores); results are bit-identical at any thread count. Positions and velocities are
recomputed after each control step (stage mjSTAGE_VEL), so sensors read the current state.
The batch is persistent (one MjData per simulation), so the next step starts from those
stages instead of computing them again: stepping then costs what plain stepping does.
Measured in turns on the dynamic reach's replayed controls: stage mjSTAGE_POS, which the
next step cannot continue from, cost 10-19 % more than mjSTAGE_VEL; without persistence
mjSTAGE_POS cost 11-15 % more; results bit for bit the same in all (reach, grasp, Khepera).
Persistence touches about 0.25 MB of memory per simulation (800 grasp simulations: 0.49 GB
against 0.29 GB).
"""

from __future__ import annotations

import dataclasses
import os
from typing import Optional

import mujoco
import mujoco.batch
import numpy as np

from farsa.errors import FarsaError, require
from farsa.interfaces import ComponentConfig, Engine, Simulation
from farsa.registry import register

from ._batch import running
from farsa.ranges import ranged


# MuJoCo's warnings that a simulation has gone numerically bad (NaN, Inf or huge values)
UNSTABLE_WARNINGS = [int(w) for w in (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL,
                                      mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADCTRL)]


@dataclasses.dataclass
class DynamicEngineConfig(ComponentConfig):
    name: str = "dynamic"
    timestep: float = ranged(0.005, gt=0, le=1)  # s; 5 ms is stable for the iCub servos and the grasp contacts
    substeps: Optional[int] = ranged(None, ge=1, le=100000)  # physics steps per control step; set, it gives the timestep (control period / substeps)
    threads: int = ranged(0, ge=0, le=1024)  # 0: every core
    integrator: str = "implicitfast"  # MuJoCo's option.integrator: euler | implicit | implicitfast | rk4
    cone: str = "elliptic"  # MuJoCo's friction cone: elliptic | pyramidal
    impratio: float = ranged(10.0, gt=0, le=1e6)  # MuJoCo's frictional-to-normal impedance ratio (elliptic cones): higher, less slip
    persistent: bool = True  # one MjData per simulation: no second position stage a step, more memory


@register("engine", "dynamic")
class DynamicEngine(Engine):
    Config = DynamicEngineConfig

    def configure(self, arena, control_dt: float) -> None:
        if self.cfg.substeps is not None:
            require(self.cfg.substeps >= 1, "engine.substeps", "1 or more (or null: from engine.timestep)", self.cfg.substeps)
        timestep = self.cfg.timestep if self.cfg.substeps is None else control_dt / self.cfg.substeps
        substeps = control_dt / timestep
        if timestep <= 0 or abs(substeps - round(substeps)) > 1e-6:
            raise FarsaError(
                f"engine.timestep={self.cfg.timestep} must divide the control period {control_dt} s; "
                f"try {control_dt / max(1, round(substeps))}"
            )
        self.substeps = int(round(substeps))
        self.timestep = timestep
        arena.option.timestep = timestep
        arena.option.integrator = self.cfg.integrator
        arena.option.cone = self.cfg.cone
        arena.option.impratio = self.cfg.impratio

    def check(self, model: mujoco.MjModel, fields=()) -> None:
        """MuJoCo runs any model it compiled."""

    @property
    def threads(self) -> int:
        return self.cfg.threads or os.cpu_count() or 1

    def start(self, model: mujoco.MjModel, nsim: int, fields=()) -> "DynamicSimulation":
        return DynamicSimulation(model, nsim, self.threads, self.substeps, fields, self.cfg.persistent)

    def describe(self) -> dict:
        return {
            "name": self.name,
            "timestep_s": self.timestep,
            "substeps_per_control_step": self.substeps,
            "threads": self.threads,
            "integrator": self.cfg.integrator,
            "persistent": self.cfg.persistent,
        }


class DynamicSimulation(Simulation):
    """nsim MjData in one mujoco.batch.Batch; the arrays are live views of the batch."""

    def __init__(self, model: mujoco.MjModel, nsim: int, threads: int, substeps: int, fields=(), persistent: bool = True):
        self.model, self.nsim, self.threads, self.substeps = model, nsim, threads, substeps
        self.control_step = substeps * model.opt.timestep * 0.999  # the clock's least advance per step: less means a reset
        self.batch = mujoco.batch.Batch(model, nsim=nsim, nthread=threads, persistent=persistent)
        self.qpos = self.batch.bind("qpos")
        self.qvel = self.batch.bind("qvel")
        self.ctrl = self.batch.bind("ctrl")
        self.mocap_pos = self.batch.bind("mocap_pos")
        self.site_xpos = self.batch.bind("site_xpos")
        self.time = self.batch.bind("time")
        self.failed = np.zeros(nsim, dtype=bool)
        self._scratch = None  # contacts(): one simulation copied out, made on first use
        self._fields = {name: self.batch.bind(name) for name in fields}

    def contacts(self, sim: int) -> list[tuple[int, int, np.ndarray, np.ndarray, float]]:
        """A copy of simulation sim, forward at its state and controls: the contacts and the forces the
        next step starts from (the batch itself is left as it is)."""
        self._scratch = self.batch.get_data(sim, self._scratch)
        mujoco.mj_forward(self.model, self._scratch)
        force = np.zeros(6)
        found = []
        for i in range(self._scratch.ncon):
            contact = self._scratch.contact[i]
            mujoco.mj_contactForce(self.model, self._scratch, i, force)
            found.append((int(contact.geom1), int(contact.geom2), contact.pos.copy(), contact.frame[:3].copy(), float(force[0])))
        return found

    def field(self, name: str) -> np.ndarray:
        """A live (nsim, ...) MjData field, bound on first use (sensordata, cam_xmat, ...)."""
        if name not in self._fields:
            self._fields[name] = self.batch.bind(name)
        return self._fields[name]

    def reset(self, qpos0: np.ndarray) -> None:
        self.batch.reset(stage=mujoco.mjtStage.mjSTAGE_NONE)
        self.qpos[:] = qpos0
        self.failed[:] = False
        self._warned = self.batch.warning[:, UNSTABLE_WARNINGS, 1].sum(axis=1)

    def forward(self) -> None:
        self.batch.forward(stage=mujoco.mjtStage.mjSTAGE_VEL)

    def step(self, ids=None) -> None:
        """One control step of the simulations `ids` (None: all); the others stay as they are.

        A simulation that goes unstable ends: MuJoCo resets a simulation whose accelerations
        blow up (its clock restarts) and raises for others; both are marked failed, stop
        stepping, and the task scores them as its worst.
        """
        ids = running(ids, self.failed)
        expected = (self.time if ids is None else self.time[ids]) + self.control_step
        try:
            self.batch.step(ids, nstep=self.substeps, stage=mujoco.mjtStage.mjSTAGE_VEL)
        except mujoco.batch.SimulationError as err:
            self.failed[err.ids if ids is None else np.asarray(ids)[err.ids]] = True
        stepped = slice(None) if ids is None else ids
        warned = self.batch.warning[:, UNSTABLE_WARNINGS, 1].sum(axis=1)
        bad = (self.time[stepped] < expected) | ~np.isfinite(self.qpos[stepped]).all(axis=1) \
            | (warned[stepped] > self._warned[stepped])
        if bad.any():
            self.failed[np.arange(self.nsim)[stepped][bad]] = True
