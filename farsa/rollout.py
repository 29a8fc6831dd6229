"""The step loop: P individuals on T trials, as one batch of simulations.

Driven only by the interfaces of farsa.interfaces: the task starts, records, ends early
(`still_running`) and scores; the network runs the team (one row per robot); the
simulation batch steps the ones still running.
"""

from __future__ import annotations

import numpy as np

from .interfaces import Evaluation, Network, Simulation, Task, Team


def _slices(devices) -> list[slice]:
    slices, start = [], 0
    for device in devices:
        slices.append(slice(start, start + device.size))
        start += device.size
    return slices


class Rollout:
    def __init__(self, task: Task, sensors: list, actuators: list, network: Network, team: Team, qpos0: np.ndarray):
        self.task, self.sensors, self.actuators, self.network, self.team = task, sensors, actuators, network, team
        self.qpos0 = qpos0
        self.sensor_slices, self.actuator_slices = _slices(sensors), _slices(actuators)
        self._inputs = self._outputs = None

    def run(self, sim: Simulation, params: np.ndarray, trials: dict, curriculum: dict, controller=None,
            observer=None) -> Evaluation:
        """The batch's Evaluation: fitness per individual (P,), per trial (P, T), the task's details
        (each (P, T)), and the simulation steps run (early-ended ones not counted).

        controller, if given, replaces the network: controller(step, sensor values (rows, n_in), sim)
        returns motor commands (rows, n_out), `sim` the batch being stepped (read it, never step it);
        params then only gives the individual count (1).
        observer, if given, is called as observer(step, sim, inputs, outputs) once before
        the first step (step -1, outputs None) and after every step.
        """
        individuals, count = len(params), len(next(iter(trials.values())))
        nsim = individuals * count
        rows = nsim * self.team.robots  # one network row per robot; a world's robots are consecutive
        if self._inputs is None or len(self._inputs) != rows:
            self._inputs = np.zeros((rows, self.network.n_in))
        inputs = self._inputs
        self.begin(sim, trials, individuals)
        if controller is None:
            self.network.load_team(params, self.team, count)
        steps_run = self._compiled(sim, inputs) if controller is None and observer is None else None
        if steps_run is None:
            steps_run = self._step_loop(sim, inputs, controller, observer)
        per_trial, details = self.score(sim, trials, curriculum)
        per_trial = per_trial.reshape(individuals, count)
        details = {k: np.asarray(v).reshape(individuals, count) for k, v in details.items()}
        details["unstable"] = sim.failed.reshape(individuals, count).copy()
        return Evaluation(per_trial.sum(axis=1), per_trial, details, steps_run)

    # the parts of a trial, which farsa.gym drives step by step too
    def begin(self, sim: Simulation, trials: dict, individuals: int) -> None:
        """Every simulation at its trial's start: the task's, then each device's."""
        sim.reset(self.qpos0)
        self.task.reset(sim, trials, individuals)
        sim.forward()
        for device in (*self.sensors, *self.actuators):
            device.reset(sim)

    def sense(self, sim: Simulation, inputs: np.ndarray) -> None:
        """Every sensor's values into inputs (rows, n_in)."""
        for sensor, sl in zip(self.sensors, self.sensor_slices):
            sensor.read(sim, inputs[:, sl])

    def act(self, sim: Simulation, outputs: np.ndarray, step: int, active: np.ndarray | None = None) -> None:
        """Motor commands (rows, n_out) to the actuators, one step of the simulations in `active` (None:
        all), and the task's record of it."""
        for actuator, sl in zip(self.actuators, self.actuator_slices):
            actuator.write(sim, outputs[:, sl])
        sim.step(active)
        self.task.step(sim, step)

    def score(self, sim: Simulation, trials: dict, curriculum: dict) -> tuple[np.ndarray, dict]:
        """The task's trial fitness per simulation as things stand, an unstable one's its worst, and its details."""
        per_trial, details = self.task.score(sim, trials, curriculum)
        per_trial[sim.failed | ~np.isfinite(per_trial)] = self.task.worst_trial_fitness
        return per_trial, details

    def _compiled(self, sim: Simulation, inputs: np.ndarray) -> int | None:
        """The whole trials in the engine's compiled loop, where every part has a kernel; else None."""
        if len(self.sensors) != 1 or len(self.actuators) != 1 or self.team.robots != 1:
            return None
        kernels = (self.sensors[0].kernel(), self.network.kernel(), self.actuators[0].kernel(), self.task.kernel())
        if any(kernel is None for kernel in kernels):
            return None
        if self._outputs is None or len(self._outputs) != len(inputs):
            self._outputs = np.zeros((len(inputs), self.network.n_out))
        return sim.run_trials(self.task.trial_steps, *kernels, inputs, self._outputs)

    def _step_loop(self, sim: Simulation, inputs: np.ndarray, controller, observer) -> int:
        task, nsim = self.task, sim.nsim
        active, steps_run = None, 0  # active: the simulations still running; None: all
        if observer is not None:
            observer(-1, sim, inputs, None)
        for step in range(task.trial_steps):
            self.sense(sim, inputs)
            outputs = controller(step, inputs, sim) if controller is not None else self.network.step_team(inputs)
            self.act(sim, outputs, step, active)
            steps_run += nsim if active is None else len(active)
            if observer is not None:
                observer(step, sim, inputs, outputs)
            active = task.still_running(sim, step)
            if active is not None and len(active) == 0:
                break
        return steps_run
