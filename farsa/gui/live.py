"""One individual on one trial, simulated live: the workbench's model, without any page.

The trial runs through Experiment.evaluate in a worker thread, so every step is the
rollout's own (the numbers are those of `action=test` and the replays); the observer
publishes each step's state and holds the thread while the trial is paused. Lesions and
clamps go to the network between two steps and act from the next one.
"""

from __future__ import annotations

import dataclasses
import threading
import time

import numpy as np

from ..errors import FarsaError


class _Stopped(Exception):
    """Raised inside the worker to end a trial early (restart, next trial, close)."""


@dataclasses.dataclass
class Frame:
    """What the page shows after a step."""

    step: int  # -1: before the first step
    qpos: np.ndarray
    mocap_pos: np.ndarray
    sensors: np.ndarray
    hidden: np.ndarray
    motors: np.ndarray
    fitness: float | None  # the trial's fitness if it ended now (Task.score), where the task can say
    terms: dict  # the task's details at this step (for the grasp: D, T, O, C, Q, G)
    contacts: list = dataclasses.field(default_factory=list)  # (body, body, position, normal, normal force N) now
    outputs: dict = dataclasses.field(default_factory=dict)  # the components' declared one-number outputs (hand_extension)


class LiveTrial:
    """Step, play and pause one trial of `genome` from `trials`; on_frame(frame) after every step."""

    def __init__(self, experiment, genome: np.ndarray, trials: dict, trial: int, curriculum: dict, on_frame=None):
        count = len(next(iter(trials.values())))
        if not 0 <= trial < count:
            raise FarsaError(f"no trial {trial}: this trial set has trials 0..{count - 1}")
        self.experiment, self.genome, self.curriculum = experiment, np.atleast_2d(genome), curriculum
        self.trials = {k: np.asarray(v)[trial:trial + 1] for k, v in trials.items()}
        self.on_frame = on_frame or (lambda frame: None)
        self.speed = 1.0  # times real time
        self.frames: list[Frame] = []
        self.finished = False
        self.result = None  # (fitness, details) once the trial ends
        self._gate = threading.Condition()
        self._playing, self._steps_allowed, self._stop = False, 0, False
        self._sim = experiment.engine.start(experiment.model, 1, experiment.fields)
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    # -- controls -----------------------------------------------------------------------
    def play(self) -> None:
        with self._gate:
            self._playing = True
            self._gate.notify_all()

    def pause(self) -> None:
        with self._gate:
            self._playing = False

    def step(self, count: int = 1) -> None:
        with self._gate:
            self._steps_allowed += count
            self._gate.notify_all()

    def close(self) -> None:
        with self._gate:
            self._stop = True
            self._gate.notify_all()
        self._thread.join(timeout=10)

    def join(self, timeout: float = 60.0) -> None:
        """Block until the trial has ended and shown its last frame."""
        self._thread.join(timeout=timeout)

    def wait_for_step(self, step: int, timeout: float = 60.0) -> Frame:
        """Block until the trial has shown `step` (or ended); the frame of that step or the last."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.frames and (self.frames[-1].step >= step or self.finished):
                return next((f for f in self.frames if f.step == step), self.frames[-1])
            time.sleep(0.005)
        raise TimeoutError(f"the trial did not reach step {step} in {timeout} s")

    @property
    def playing(self) -> bool:
        return self._playing

    # -- the worker ---------------------------------------------------------------------
    def _run(self) -> None:
        try:
            fitness, _, details = self.experiment.evaluate(self.genome, self.trials, observer=self._observe,
                                                           curriculum=self.curriculum, simulation=self._sim)
            self.result = float(fitness[0]), {k: float(np.asarray(v).ravel()[0]) for k, v in details.items()}
        except _Stopped:
            pass
        finally:
            self.finished = True
            if self.frames:
                self.on_frame(self.frames[-1])

    def _observe(self, step, sim, inputs, outputs) -> None:
        network = self.experiment.network
        fitness, terms = self._score(sim)
        frame = Frame(step=step, qpos=sim.qpos[0].copy(), mocap_pos=np.array(sim.mocap_pos[0]), sensors=inputs[0].copy() if step >= 0 else np.zeros(inputs.shape[1]),  # nothing read yet
                      hidden=np.array(network.hidden_state(0), dtype=float),
                      motors=np.zeros(network.n_out) if outputs is None else np.array(outputs[0], dtype=float),
                      fitness=fitness, terms=terms, contacts=self._contacts(sim), outputs=self._outputs(sim))
        self.frames.append(frame)
        self.on_frame(frame)
        started = time.monotonic()
        with self._gate:  # hold here until played, stepped or stopped
            while not self._stop and not self._playing and self._steps_allowed == 0:
                self._gate.wait(0.1)
            if self._stop:
                raise _Stopped()
            if self._steps_allowed:
                self._steps_allowed -= 1
        if self._playing:  # at the chosen speed: one control step of simulated time per real dt / speed
            time.sleep(max(0.0, self.experiment.control_dt / max(self.speed, 1e-3) - (time.monotonic() - started)))

    def _outputs(self, sim) -> dict[str, float]:
        """Simulation 0's value of each declared output that is one number per simulation."""
        found = {}
        for name in self.experiment.view.providers:
            for read in self.experiment.view.readings(name)[:1]:
                try:
                    value = np.asarray(read(sim))
                except AttributeError:  # a sensor's reading before its first step: nothing yet
                    continue
                if value.ndim == 1:
                    found[name] = float(value[0])
        return found

    def _contacts(self, sim) -> list[tuple[str, str, np.ndarray, np.ndarray, float]]:
        """What touches what in simulation 0, by body name (the robot's prefix dropped), with the normal force."""
        model = self.experiment.model

        def body(geom: int) -> str:
            return model.body(model.geom_bodyid[geom]).name.split("/")[-1]

        return [(body(g1), body(g2), position, normal, force) for g1, g2, position, normal, force in sim.contacts(0)]

    def _score(self, sim) -> tuple[float | None, dict]:
        """The trial's fitness and details if it ended at this step; None where the task cannot say yet."""
        try:
            fitness, details = self.experiment.task.score(sim, self.trials, self.curriculum)
        except (ValueError, IndexError, AttributeError, TypeError):  # before the task's first step record
            return None, {}
        terms = {k: float(np.asarray(v, dtype=float).ravel()[0]) for k, v in details.items()
                 if np.asarray(v).size == 1}
        return float(np.asarray(fitness).ravel()[0]), terms
