"""MuJoCo physics on a GPU through MuJoCo Warp (pip install -e ".[gpu]"): one `nworld` batch.

The compiled model goes to the device once (`put_model`); a batch is one `make_data` of
nsim worlds, stepped `substeps` times per control step (captured as one CUDA graph on a
GPU). The components read and write host arrays as with engine=dynamic; each control step
uploads qpos, qvel, ctrl and mocap_pos and downloads the state the components read.
Simulations not told to step are stepped with the rest and then put back (`set_state` on
their worlds). The physics is float32 and not bitwise deterministic: a GPU run's final
candidates are re-tested and post-evaluated on engine=dynamic (README: Scaling out).

WIP (branch warp-engine): correct on warp's CPU device against engine=dynamic; not yet
timed on a GPU, not yet in the config group.
"""

from __future__ import annotations

import dataclasses
from typing import Optional

import mujoco
import numpy as np

from farsa.errors import FarsaError
from farsa.interfaces import Simulation
from farsa.registry import register

from .dynamic import DynamicEngine, DynamicEngineConfig


def _warp():
    try:
        import mujoco_warp
        import warp
    except ImportError:
        raise FarsaError('engine=warp needs MuJoCo Warp: pip install -e ".[gpu]"') from None
    return warp, mujoco_warp


@dataclasses.dataclass
class WarpEngineConfig(DynamicEngineConfig):
    name: str = "warp"
    device: Optional[str] = None  # null: the first CUDA GPU; "cpu": warp's CPU backend (slow; for checks)
    nconmax: Optional[int] = None  # contacts per world (null: MuJoCo Warp's default)
    njmax: Optional[int] = None  # constraint rows per world (null: MuJoCo Warp's default)


@register("engine", "warp")
class WarpEngine(DynamicEngine):
    Config = WarpEngineConfig
    exact_engine = "dynamic"  # float32 on a GPU, not bitwise deterministic: the final results come from MuJoCo C

    def device(self) -> str:
        wp, _ = _warp()
        if self.cfg.device is None and not wp.is_cuda_available():
            raise FarsaError("engine=warp: no CUDA GPU here; use engine=dynamic (or engine.device=cpu to check "
                             "MuJoCo Warp on the CPU, slowly)")
        return self.cfg.device or "cuda:0"

    def check(self, model, fields=()) -> None:
        """Refuse, at compile time, a model feature MuJoCo Warp lacks, naming it."""
        wp, mjw = _warp()
        with wp.ScopedDevice(self.device()):
            try:
                mjw.put_model(model)
            except NotImplementedError as err:
                raise FarsaError(f"engine=warp: MuJoCo Warp cannot run this world: {err} Use engine=dynamic.") from None
        for name in fields:
            if not hasattr(mjw.Data, "__dataclass_fields__") or name not in mjw.Data.__dataclass_fields__:
                raise FarsaError(f"engine=warp: MuJoCo Warp's Data has no field '{name}'; use engine=dynamic")

    def start(self, model, nsim: int, fields=()) -> "WarpSimulation":
        return WarpSimulation(model, nsim, self.substeps, fields, self.device(), self.cfg.nconmax, self.cfg.njmax)

    def describe(self) -> dict:
        return super().describe() | {"name": self.name, "device": self.cfg.device or "cuda:0"}


class WarpSimulation(Simulation):
    """nsim worlds on the device, with host copies of what the components read and write."""

    STANDARD = ("qpos", "qvel", "ctrl", "mocap_pos", "site_xpos", "time")

    def __init__(self, model, nsim: int, substeps: int, fields, device: str, nconmax, njmax):
        self.wp, self.mjw = _warp()
        self.model, self.nsim, self.substeps, self.threads, self.device = model, nsim, substeps, 1, device
        with self.wp.ScopedDevice(device):
            self.m = self.mjw.put_model(model)
            self.d = self.mjw.make_data(model, nworld=nsim, nconmax=nconmax, njmax=njmax)
            self.signature = int(self.mjw.State.FULLPHYSICS)
            self.saved = self.wp.zeros((nsim, mujoco.mj_stateSize(model, self.signature)), dtype=float)
        self.host = {name: self._download(name) for name in (*self.STANDARD, *fields)}
        self.qpos, self.qvel, self.ctrl = self.host["qpos"], self.host["qvel"], self.host["ctrl"]
        self.mocap_pos, self.site_xpos, self.time = self.host["mocap_pos"], self.host["site_xpos"], self.host["time"]
        self.failed = np.zeros(nsim, dtype=bool)
        self.graph = None

    def _download(self, name: str) -> np.ndarray:
        return getattr(self.d, name).numpy().astype(np.float64)

    def _refresh(self) -> None:
        for name, array in self.host.items():
            array[...] = getattr(self.d, name).numpy()

    def _upload(self) -> None:
        for name in ("qpos", "qvel", "ctrl", "mocap_pos"):
            getattr(self.d, name).assign(self.host[name].astype(np.float32))

    def field(self, name: str) -> np.ndarray:
        if name not in self.host:
            if not hasattr(self.d, name):
                raise FarsaError(f"engine=warp: MuJoCo Warp's Data has no field '{name}'; use engine=dynamic")
            self.host[name] = self._download(name)
        return self.host[name]

    def reset(self, qpos0: np.ndarray) -> None:
        with self.wp.ScopedDevice(self.device):
            self.mjw.reset_data(self.m, self.d)
        self._refresh()
        self.qpos[:] = qpos0
        self.failed[:] = False

    def forward(self) -> None:
        with self.wp.ScopedDevice(self.device):
            self._upload()
            self.mjw.kinematics(self.m, self.d)
        self._refresh()

    def _substeps(self) -> None:
        for _ in range(self.substeps):
            self.mjw.step(self.m, self.d)

    def step(self, ids=None) -> None:
        """One control step of the simulations `ids` (None: all); the others are put back as they were."""
        keep = self.failed.copy()
        if ids is not None:
            keep |= ~np.isin(np.arange(self.nsim), ids)
        with self.wp.ScopedDevice(self.device):
            self._upload()
            if keep.any():
                self.mjw.get_state(self.m, self.d, self.saved, self.signature)
            if self.wp.get_device().is_cuda:
                if self.graph is None:
                    with self.wp.ScopedCapture() as capture:
                        self._substeps()
                    self.graph = capture.graph
                self.wp.capture_launch(self.graph)
            else:
                self._substeps()
            if keep.any():
                self.mjw.set_state(self.m, self.d, self.saved, self.signature, self.wp.array(keep.astype(np.int32)))
                self.mjw.kinematics(self.m, self.d)
        self._refresh()
        bad = ~keep & ~np.isfinite(self.qpos).all(axis=1)
        self.failed |= bad
