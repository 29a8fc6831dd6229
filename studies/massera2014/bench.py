"""The grasp's own bench rows (python -m farsa.bench runs them after the cases): its physics while
40 scripted hands hold the ball, and what the contacts and the constraints cost a grasp step."""

from __future__ import annotations

import copy
import os
import time

import mujoco
import mujoco.batch
import numpy as np

from farsa import compile as compile_experiment
from farsa import compose
from farsa.bench import _measure


def grasp_contact_rate(threads: int) -> dict:
    """x real time of 40 simulations holding the ball: the scripted grasp's lifted phase."""
    experiment = compile_experiment(compose(["+robot=icub", "+task=reach_grasp", f"engine.threads={threads}"]))
    trials = {"ball": experiment.task.ball_positions(np.random.default_rng(0), 40)}
    sim = experiment.engine.start(experiment.model, 40, experiment.fields)  # the bench's own batch: its steps are timed
    timing, step = [], sim.step

    def timed(ids=None):
        started = time.perf_counter()
        step(ids)
        timing.append(time.perf_counter() - started)

    sim.step = timed
    _, _, details = experiment.evaluate(None, trials, controller=experiment.task.scripted_controller(trials, experiment.actuators),
                                        simulation=sim)
    held = timing[200:300]  # the hand closed round the ball and lifting it
    x_real_time = 40 * len(held) * experiment.control_dt / sum(held)
    return {"case": "reach_grasp-contact", "batch": 40, "threads": threads, "x_real_time": round(x_real_time, 1),
            "x_real_time_per_core": round(x_real_time / threads, 1), "held": int(details["success"].sum())}


def grasp_physics_shares(threads: int) -> dict:
    """What the contacts, and all constraints, cost a grasp step: the scripted grasp's own
    controls for 40 balls replayed in raw mujoco.batch on the model as it is and with them
    switched off. The as-is replay is farsa's trajectory, so it holds what farsa held."""
    experiment = compile_experiment(compose(["+robot=icub", "+task=reach_grasp", "task.end_lost_trials=false",
                                             f"engine.threads={threads}"]))
    trials = {"ball": experiment.task.ball_positions(np.random.default_rng(0), 40)}
    start, controls, tables = [], [], []

    def record(step, sim, inputs, outputs):
        if step < 0:
            start.append(sim.qpos.copy())
        else:  # what the actuators and the task (the table's removal) wrote for this step
            controls.append(sim.ctrl.copy())
            tables.append(sim.mocap_pos.copy())

    experiment.evaluate(None, trials, controller=experiment.task.scripted_controller(trials, experiment.actuators), observer=record)
    ball_z = experiment.task.ball_qpos + 2
    substeps = int(round(experiment.control_dt / experiment.model.opt.timestep))

    def replay(disable: int) -> tuple[float, int]:
        model = copy.copy(experiment.model)
        model.opt.disableflags |= disable
        batch = mujoco.batch.Batch(model, nsim=40, nthread=threads)
        qpos, ctrl, mocap_pos = batch.bind("qpos"), batch.bind("ctrl"), batch.bind("mocap_pos")

        def run():
            batch.reset()
            qpos[:] = start[0]
            for control, table in zip(controls, tables):
                ctrl[:], mocap_pos[:] = control, table
                batch.step(nstep=substeps)

        wall = _measure(run, 2)
        return wall, int((qpos[:, ball_z] > start[0][:, ball_z] - experiment.task.cfg.success_drop).sum())

    as_is, held = replay(0)
    no_contacts, _ = replay(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    no_constraints, _ = replay(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    return {"case": "reach_grasp-physics-shares", "batch": 40, "threads": threads, "held_replayed": held,
            "x_real_time": round(40 * len(controls) * experiment.control_dt / as_is, 1),
            "ratio_no_contacts": round(as_is / no_contacts, 3), "ratio_no_constraints": round(as_is / no_constraints, 3)}


def rows(quick: bool) -> tuple[list[dict], list[str]]:
    """The rows, and the lines that print them."""
    cores = os.cpu_count() or 1
    found, lines = [], ["", "physics while 40 hands hold the ball (scripted grasp, steps 200-300):"]
    for threads in [cores] if quick else sorted({1, cores}):
        contact = grasp_contact_rate(threads)
        found.append(contact)
        lines.append(f"  {threads} thread(s): {contact['x_real_time']:,.0f}x real time, {contact['x_real_time_per_core']:,.0f}x"
                     f" per core ({contact['held']}/40 held)")
    shares = grasp_physics_shares(cores)
    found.append(shares)
    lines += ["", f"the scripted grasp's controls replayed in raw MuJoCo ({shares['held_replayed']}/40 held), {shares['threads']}"
              f" thread(s): {shares['ratio_no_contacts']:.2f}x the rate without contacts, {shares['ratio_no_constraints']:.2f}x"
              " without any constraint (the ceiling of cheaper contacts)"]
    return found, lines
