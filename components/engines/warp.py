"""MuJoCo physics on a GPU through MuJoCo Warp (pip install -e ".[gpu]"): one `nworld` batch.

The compiled model goes to the device once (`put_model`); a batch is one `make_data` of
nsim worlds, stepped `substeps` times per control step (captured as one CUDA graph on a
GPU). The components read and write host arrays as with engine=dynamic; each control step
uploads qpos, qvel, ctrl and mocap_pos and downloads the state the components read.
Simulations not told to step are stepped with the rest and then put back (`set_state` on
their worlds). The physics is float32, so it is not MuJoCo C's to the bit: a run's final
candidates are re-tested and post-evaluated on engine=dynamic (docs: guides/scaling-out.md).
`deterministic` turns on MuJoCo Warp's DeterminismType.ALL (sorted contacts, canonical
constraint rows, order-invariant atomics), so that one GPU repeats its own results.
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
from farsa.ranges import ranged


def _warp():
    try:
        import warp

        warp.config.log_level = warp.LOG_WARNING  # no banner on stdout at init: farsa's log says what runs where
        import mujoco_warp
    except ImportError:
        raise FarsaError('engine=warp needs MuJoCo Warp: pip install -e ".[gpu]"') from None
    return warp, mujoco_warp


@dataclasses.dataclass
class WarpEngineConfig(DynamicEngineConfig):
    name: str = "warp"
    device: Optional[str] = None  # null: the first CUDA GPU; "cpu": warp's CPU backend (slow; for checks)
    nconmax: Optional[int] = ranged(None, ge=1, le=10**7)  # contacts per world (null: two per geom, at least 48)
    njmax: Optional[int] = ranged(None, ge=1, le=10**7)  # constraint rows per world (null: room for nconmax contacts and every joint limit)
    deterministic: bool = True  # MuJoCo Warp's DeterminismType.ALL: the same seed repeats on one GPU


@register("engine", "warp")
class WarpEngine(DynamicEngine):
    Config = WarpEngineConfig
    exact_engine = "dynamic"  # float32, not MuJoCo C to the bit: the final results come from MuJoCo C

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
        return WarpSimulation(model, nsim, self.substeps, fields, self.device(), self.cfg)

    def describe(self) -> dict:
        return super().describe() | {"name": self.name, "device": self.cfg.device or "cuda:0"}


def buffers(model, cfg: WarpEngineConfig) -> tuple[int, int]:
    """Contacts and constraint rows per world. MuJoCo Warp's own defaults (48 and 64 here) are
    too small for random genomes: the grasp reaches 27 contacts and 116 rows in MuJoCo C."""
    nconmax = cfg.nconmax or max(48, 2 * model.ngeom)
    rows = max(1, 2 * (int(model.geom_condim.max(initial=1)) - 1))  # a pyramidal contact's rows (an elliptic one has fewer)
    return nconmax, cfg.njmax or nconmax * rows + 2 * model.njnt + 6 * model.neq


# buffer overflows (the physics goes on without what did not fit): each named with the key that makes room
OVERFLOWS = {"NEFC": "engine.njmax", "NJMAX_NNZ": "engine.njmax", "BROADPHASE": "engine.nconmax",
             "NARROWPHASE": "engine.nconmax", "CCD": None, "HFIELD": None, "NVMAX": None, "EPA_HORIZON": None,
             "CONTACT_MATCH": None, "TACTILE": None}


class WarpSimulation(Simulation):
    """nsim worlds on the device, with host copies of what the components read and write."""

    STANDARD = ("qpos", "qvel", "ctrl", "mocap_pos", "site_xpos", "time")

    def __init__(self, model, nsim: int, substeps: int, fields, device: str, cfg: WarpEngineConfig):
        self.wp, self.mjw = _warp()
        self.model, self.nsim, self.substeps, self.threads, self.device = model, nsim, substeps, 1, device
        with self.wp.ScopedDevice(device):
            self.m = self.mjw.put_model(model)
            self.m.opt.deterministic = int(self.mjw.DeterminismType.ALL) if cfg.deterministic else 0
            self.m.opt.warn_overflow = 0  # farsa reads d.overflow and stops with one line instead
            self.nconmax, self.njmax = buffers(model, cfg)
            self.d = self.mjw.make_data(model, nworld=nsim, nconmax=self.nconmax, njmax=self.njmax)
            self.signature = int(self.mjw.State.FULLPHYSICS)
            self.saved = self.wp.zeros((nsim, mujoco.mj_stateSize(model, self.signature)), dtype=float)
        self.host = {name: self._download(name) for name in (*self.STANDARD, *fields)}
        self.qpos, self.qvel, self.ctrl = self.host["qpos"], self.host["qvel"], self.host["ctrl"]
        self.mocap_pos, self.site_xpos, self.time = self.host["mocap_pos"], self.host["site_xpos"], self.host["time"]
        self.failed = np.zeros(nsim, dtype=bool)
        self.graph = None

    def _download(self, name: str) -> np.ndarray:
        return getattr(self.d, name).numpy().astype(np.float64)

    def _refresh(self, stepped=None) -> None:
        """Download what the device computed. The state (qpos, qvel, time) only of the worlds
        that stepped (None: all), so the others keep their float64 host values to the bit;
        ctrl and mocap_pos never: the components write them and the device only reads them."""
        for name, array in self.host.items():
            if name in ("ctrl", "mocap_pos") and stepped is not None:
                continue
            device = getattr(self.d, name).numpy()
            if name in ("qpos", "qvel", "time") and stepped is not None:
                array[stepped] = device[stepped]
            else:
                array[...] = device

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
        self._refresh(stepped=np.zeros(self.nsim, dtype=bool))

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
                overflow = self.d.overflow.numpy()
            if self.wp.get_device().is_cuda:
                if self.graph is None:
                    with self.wp.ScopedCapture() as capture:
                        self._substeps()
                    self.graph = capture.graph
                self.wp.capture_launch(self.graph)
            else:
                self._substeps()
            if keep.any():
                self.mjw.set_state(self.m, self.d, self.saved, self.signature, self.wp.array(keep, dtype=self.wp.bool))
                self.mjw.kinematics(self.m, self.d)
                self.d.overflow.assign(np.where(keep, overflow, self.d.overflow.numpy()))
        self._refresh(stepped=~keep)
        self._check_overflow(~keep)
        bad = ~keep & ~np.isfinite(self.qpos).all(axis=1)
        self.failed |= bad

    def _check_overflow(self, stepped: np.ndarray) -> None:
        flags = self.d.overflow.numpy()
        kind = self.mjw.OverflowType
        self.failed |= stepped & (flags & int(kind.BADQACC) != 0)  # unstable, as a non-finite state in engine=dynamic
        for name, key in OVERFLOWS.items():
            hit = stepped & (flags & int(kind[name]) != 0)
            if hit.any():
                size = {"engine.njmax": self.njmax, "engine.nconmax": self.nconmax}.get(key)
                fix = f"raise {key} (now {size})" if key else "use engine=dynamic"
                raise FarsaError(f"engine=warp: {hit.sum()} world(s) overflowed MuJoCo Warp's {name} buffer; {fix}")
