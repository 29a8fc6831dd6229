"""`python -m farsa.bench [--quick] [--out FILE] [--compare OLD.json]`: throughput, as ratios measured side by side.

For each case it measures, in the same run:
- farsa: a whole evaluation (sensors, network, actuators, engine) of a batch;
- raw: mujoco.batch stepping of the same compiled model, same batch and threads, with a
  constant control (what MuJoCo alone costs);
- loop: one individual at a time, a Python loop over dm_control's `physics.step`
  computing the same network (how one would write it without farsa).

x_real_time is simulated seconds per wall second. ratio_vs_raw and ratio_vs_loop are
farsa's control steps per second over the baseline's. The machine is shared and noisy:
compare ratios, not absolute times. --compare OLD.json prints each row's rate against the
same row of an earlier --out file (best made on the same machine): a regression in one command.
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import pathlib
import sys
import time

import mujoco
import mujoco.batch
import numpy as np

from . import checkpoint
from . import compile as compile_experiment
from . import compose
from .errors import FarsaError, closest
from .progress import duration

PAPER_REACH_SIM_S = 5000 * 40 * 400 * 17.5  # generations x individuals x trials x seconds
# an evolved population: the paper-budget reach run at generation 5000 (its arms settle later than random ones)
EVOLVED_REACH = pathlib.Path(__file__).resolve().parents[1] / "outputs" / "long-runs" / "reach-unsteady-urdf-farsa-ga-seed1"


def _measure(function, repeats: int) -> float:
    """The best wall time of `repeats` calls (the least disturbed by other load)."""
    best = np.inf
    for _ in range(repeats):
        started = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - started)
    return best


def _measure_side_by_side(functions: dict, repeats: int) -> dict:
    """The best wall time of each function over `repeats` rounds that call each in turn: a burst
    of load on a shared machine then slows both sides of a ratio, not one."""
    best = dict.fromkeys(functions, np.inf)
    for _ in range(repeats):
        for name, function in functions.items():
            started = time.perf_counter()
            function()
            best[name] = min(best[name], time.perf_counter() - started)
    return best


def evolved_population(experiment, run_dir=EVOLVED_REACH) -> np.ndarray:
    """The genomes a run's next generation evaluates (parents and offspring), as its checkpoint asks."""
    params, _ = experiment.make_algorithm().ask(checkpoint.load(run_dir)["algorithm"])
    return params


def _farsa_rate(experiment, individuals: int, repeats: int, params=None) -> tuple[float, float, np.ndarray, float, float]:
    """(control steps per second, simulated seconds per second, the controls applied, the fraction
    of the steps run (the rest ended early), the summed fitness) of farsa, on random genomes unless
    `params` are given."""
    if params is None:
        params = np.random.default_rng(0).uniform(-5, 5, (individuals, experiment.num_parameters))
    trials = experiment.training_trials(np.random.default_rng(1))
    fitness = float(np.sum(experiment.evaluate(params, trials)[0]))  # and warm up: allocation, JIT
    wall = _measure(lambda: experiment.evaluate(params, trials), repeats)
    nominal = individuals * len(next(iter(trials.values()))) * experiment.task.trial_steps  # early-ended steps count as done
    recorded = []

    def record_controls(step, sim, inputs, outputs):
        if step >= 0:  # what the actuators wrote for this step
            recorded.append(sim.ctrl.copy())

    experiment.evaluate(params, trials, observer=record_controls)
    return (nominal / wall, nominal * experiment.control_dt / wall, np.stack(recorded, axis=1), experiment.steps_run / nominal,
            fitness)


def _raw_stepping(experiment, nsim: int, threads: int, steps: int, controls=None):
    """(a function that runs plain mujoco.batch stepping, the control steps it runs): a constant
    control (the start posture), or `controls` (nsim, steps, nu) replayed as farsa's dynamic engine
    steps its batch (persistent or not, each control step ended on the velocity stage), so that only
    farsa's sensors, network, actuators and checks differ."""
    engine = experiment.cfg.engine
    replay = controls is not None and engine.name == "dynamic"
    batch = mujoco.batch.Batch(experiment.model, nsim=nsim, nthread=threads, persistent=bool(replay and engine.persistent))
    stage = {"stage": mujoco.mjtStage.mjSTAGE_VEL} if replay else {}
    qpos, ctrl = batch.bind("qpos"), batch.bind("ctrl")
    substeps = int(round(experiment.control_dt / experiment.model.opt.timestep))
    if controls is not None:
        steps = controls.shape[1]

    def run():
        batch.reset()
        qpos[:] = experiment.qpos0
        ctrl[:] = experiment.qpos0[experiment.model.jnt_qposadr[experiment.model.actuator_trnid[:, 0]]]
        for step in range(steps):
            if controls is not None:
                ctrl[:] = controls[:, step]
            batch.step(nstep=substeps, **stage)

    return run, nsim * steps


def _raw_rate(experiment, nsim: int, threads: int, steps: int, repeats: int) -> float:
    """Control steps per second of plain mujoco.batch stepping at a constant control."""
    run, count = _raw_stepping(experiment, nsim, threads, steps)
    return count / _measure(run, repeats)


def _loop_rate(experiment, steps: int) -> float:
    """Control steps per second of one individual at a time over dm_control's Physics."""
    from dm_control.mujoco import Physics

    physics = Physics.from_xml_string(experiment.xml)
    network = experiment.network
    rng = np.random.default_rng(0)
    w1 = rng.uniform(-5, 5, (network.n_in, max(network.n_hidden, 1)))
    w2 = rng.uniform(-5, 5, (max(network.n_hidden, 1), network.n_out))
    actuated = experiment.model.jnt_qposadr[experiment.model.actuator_trnid[:, 0]]
    start = experiment.qpos0[actuated]
    substeps = int(round(experiment.control_dt / experiment.model.opt.timestep))
    site = experiment.model.nsite - 1

    def run():
        with physics.reset_context():
            physics.data.qpos[:] = experiment.qpos0
        for _ in range(steps):
            # the same work per step as farsa's: read sensors, the network, then the motors
            inputs = np.resize(physics.data.site_xpos[site], network.n_in)
            hidden = 1 / (1 + np.exp(-(inputs @ w1)))
            motors = 1 / (1 + np.exp(-(hidden @ w2)))
            # small moves about the start (servos: its angles; wheels: standing still)
            physics.data.ctrl[:] = start + 0.01 * (np.resize(motors, len(actuated)) - 0.5)
            physics.step(nstep=substeps)

    return steps / _measure(run, 2)


CASES = {
    # name: (overrides, individuals); "+early-end": trials end once the arm is still, and the
    # steps they skip count as done, since the results do not change (tests/test_engines.py)
    "reach-kinematic": (["+robot=icub", "+task=reach", "engine=kinematic", "task.settle.steps=0"], 40),
    "reach-kinematic+early-end": (["+robot=icub", "+task=reach", "engine=kinematic"], 40),
    # the same trials for the 40 genomes of the paper-budget reach run's generation 5001 (EVOLVED_REACH)
    "reach-kinematic+early-end+evolved": (["+robot=icub", "+task=reach", "engine=kinematic"], 40),
    # the same, stepped by farsa's step loop (numpy between the parts) instead of one compiled loop per trial
    "reach-kinematic+early-end+step-loop": (["+robot=icub", "+task=reach", "engine=kinematic", "engine.fused=false"], 40),
    "reach-dynamic": (["+robot=icub", "+task=reach", "engine=dynamic", "task.settle.steps=0"], 40),
    "reach-dynamic+early-end": (["+robot=icub", "+task=reach", "engine=dynamic"], 40),
    "reach_grasp-dynamic": (["+robot=icub", "+task=reach_grasp", "engine=dynamic", "task.end_lost_trials=false"], 40),
    # a trial ends once its ball is lost (off the table or out of reach)
    "reach_grasp-dynamic+early-end": (["+robot=icub", "+task=reach_grasp", "engine=dynamic"], 40),
    # the grasp physics at 6 steps of 8.3 ms per 50 ms control step instead of 10 of 5 ms (docs: studies/massera2014.md)
    "reach_grasp-dynamic+6-substeps": (["+robot=icub", "+task=reach_grasp", "engine=dynamic", "task.end_lost_trials=false",
                                        "engine.substeps=6"], 40),
    # the forearm and wrist as fitted capsules instead of their meshes' convex hulls (the pinch model's shapes)
    "reach_grasp-dynamic+capsule-forearm": (["+robot=icub", "+task=reach_grasp", "engine=dynamic", "task.end_lost_trials=false",
                                             "robot.hull_links=[]"], 40),
    # the wheeled examples, with their own trial counts
    "discrimination-kinematic2d": (["+robot=khepera", "+task=discrimination"], 40),
    "discrimination-dynamic": (["+robot=khepera", "+task=discrimination", "engine=dynamic"], 40),
    "obstacle_avoidance-kinematic2d": (["+robot=epuck", "+task=obstacle_avoidance"], 40),
    "aggregation-kinematic2d": (["+robot=marxbot", "+task=aggregation"], 40),
}


def run(quick: bool, only: list[str] | None = None) -> list[dict]:
    cores = os.cpu_count() or 1
    rows = []
    for case, (overrides, individuals) in CASES.items():
        if only and case not in only:
            continue
        if case.endswith("+evolved") and not (EVOLVED_REACH / "checkpoint.npz").exists():
            print(f"{case:<38} skipped: no snapshot at {EVOLVED_REACH} (run from a checkout)", flush=True)
            continue
        trials = (40 if quick else 400) if "kinematic" in case else (4 if quick else 40)
        extra = [f"task.trials={trials}"] if case.startswith("reach-") else []
        if quick:
            extra += ["task.trial_steps=100"] if case.startswith("reach_grasp") else ["task.duration_s=4"]
        for threads in sorted({1, cores}):
            cfg_overrides = overrides + extra + [f"engine.threads={threads}"]
            experiment = compile_experiment(compose(cfg_overrides))
            nsim = individuals * len(next(iter(experiment.training_trials(np.random.default_rng(1)).values())))
            # best of several: a kinematic evaluation takes a fraction of a second, and one is at the mercy of the load
            repeats = (3 if "kinematic" in case else 1) if quick else 2
            params = evolved_population(experiment) if case.endswith("+evolved") else None
            steps_per_s, x_real_time, controls, steps_run, fitness = _farsa_rate(experiment, individuals, repeats, params)
            kinematic_only = ("engine.fused=",)  # the raw and loop baselines run MuJoCo physics of the same case
            physics = experiment if "dynamic" in case else compile_experiment(compose(
                [o for o in cfg_overrides if not o.startswith(kinematic_only)] + ["engine=dynamic"]))
            raw = _raw_rate(physics, nsim, threads, 20 if quick else 60, repeats=2)
            loop = _loop_rate(physics, 100 if quick else 400)
            row = {"case": case, "batch": nsim, "threads": threads, "x_real_time": round(x_real_time, 1),
                   "ratio_vs_raw": round(steps_per_s / raw, 3), "ratio_vs_loop": round(steps_per_s / loop, 2),
                   "steps_run": round(steps_run, 4), "fitness": fitness}
            if "dynamic" in case:  # the same physics as farsa's: only sensors, network and actuators differ
                row["ratio_vs_replay"] = _ratio_vs_replay(experiment, individuals, params, controls, threads, 3 if quick else 4)
            rows.append(row)
            print(_row(rows[-1]), flush=True)
    return rows


def _ratio_vs_replay(experiment, individuals: int, params, controls: np.ndarray, threads: int, repeats: int) -> float:
    """farsa's evaluation against its own controls replayed in raw MuJoCo, timed in turns."""
    if params is None:
        params = np.random.default_rng(0).uniform(-5, 5, (individuals, experiment.num_parameters))
    trials = experiment.training_trials(np.random.default_rng(1))
    replay, _ = _raw_stepping(experiment, len(controls), threads, 0, controls)
    best = _measure_side_by_side({"farsa": lambda: experiment.evaluate(params, trials), "replay": replay}, repeats)
    # as the other ratios: farsa's early-ended steps count as done; the replay runs every step it recorded
    nominal = len(params) * len(next(iter(trials.values()))) * experiment.task.trial_steps
    return round(best["replay"] / best["farsa"] * nominal / controls[:, :, 0].size, 3)


def _row(row: dict) -> str:
    replay = f"{row['ratio_vs_replay']:>16.3f}" if "ratio_vs_replay" in row else f"{'-':>16}"
    return (f"{row['case']:<38}{row['batch']:>7}{row['threads']:>8}{row['x_real_time']:>14,.0f}"
            f"{row['ratio_vs_raw']:>14.3f}{row['ratio_vs_loop']:>15.1f}{replay}")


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
    _, _, details = experiment.evaluate(None, trials, controller=experiment.task.scripted_controller(experiment, trials),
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

    experiment.evaluate(None, trials, controller=experiment.task.scripted_controller(experiment, trials), observer=record)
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


def ray_overhead(quick: bool) -> list[dict]:
    """evaluator=ray with 2 workers on this machine against the local batch on 2 threads, on
    the same genomes and trials: what a cluster user pays per generation (startup not counted)."""
    import importlib.util

    if importlib.util.find_spec("ray") is None:
        return []
    rows = []
    for case, overrides in (("reach-kinematic", ["+robot=icub", "+task=reach", f"task.trials={40 if quick else 400}"]),
                            ("reach_grasp-dynamic", ["+robot=icub", "+task=reach_grasp"] + (["task.trial_steps=100"] if quick else []))):
        rates = {}
        for evaluator in ("local", "ray"):
            experiment = compile_experiment(compose(overrides + ["engine.threads=2", f"evaluator={evaluator}"]))
            params = np.random.default_rng(0).uniform(-5, 5, (40, experiment.num_parameters))
            trials = experiment.training_trials(np.random.default_rng(1))
            experiment.evaluate(params, trials)  # warm up: Ray's start, the workers' compile and JIT
            wall = _measure(lambda: experiment.evaluate(params, trials), 2 if quick else 3)
            rates[evaluator] = 40 * len(next(iter(trials.values()))) * experiment.task.trial_steps * experiment.control_dt / wall
            experiment.evaluator.close()
        rows.append({"case": f"{case}+ray-2-workers", "batch": 40 * len(next(iter(trials.values()))), "threads": 2,
                     "x_real_time": round(rates["ray"], 1), "ratio_vs_local": round(rates["ray"] / rates["local"], 3)})
    return rows


def warp_rate(quick: bool, device: str | None = None, trial_steps: int | None = None,
              individuals: int | None = None) -> list[dict]:
    """engine=warp against engine=dynamic (every core) on the same grasp genomes and trials, as
    a ratio; skipped (empty) without MuJoCo Warp or, unless `device` names one, a CUDA GPU."""
    import importlib.util

    if importlib.util.find_spec("mujoco_warp") is None:
        return []
    import warp

    if device is None and not warp.is_cuda_available():
        return []
    steps = trial_steps or (100 if quick else 300)
    individuals = individuals or (40 if quick else 400)  # 400: a population a GPU can fill
    overrides = ["+robot=icub", "+task=reach_grasp", f"task.trial_steps={steps}"]
    rates = {}
    for engine in (["engine=dynamic", f"engine.threads={os.cpu_count() or 1}"], ["engine=warp"] + ([f"engine.device={device}"] if device else [])):
        experiment = compile_experiment(compose(overrides + engine))
        params = np.random.default_rng(0).uniform(-5, 5, (individuals, experiment.num_parameters))
        trials = experiment.training_trials(np.random.default_rng(1))
        experiment.evaluate(params, trials)  # warm up: kernels compile, the CUDA graph is captured
        wall = _measure(lambda: experiment.evaluate(params, trials), 1 if quick else 2)
        rates[engine[0]] = individuals * len(next(iter(trials.values()))) * steps * experiment.control_dt / wall
    return [{"case": "reach_grasp-dynamic+warp", "batch": individuals * len(next(iter(trials.values()))), "device": device or "cuda:0",
             "x_real_time": round(rates["engine=warp"], 1), "ratio_vs_dynamic": round(rates["engine=warp"] / rates["engine=dynamic"], 3)}]


# (what is compared, the case, its baseline, whether to show the steps it ran, whether both evaluate the
# same genomes on the same trials, so that their fitness differs only by rounding), each from the same run
COMPARISONS = [
    ("Grasp trials of random genomes, ended once the ball is lost, against run to the end:",
     "reach_grasp-dynamic+early-end", "reach_grasp-dynamic", True, False),
    ("Grasp physics, 6 steps of 8.3 ms per control step against 10 of 5 ms (no early end in either):",
     "reach_grasp-dynamic+6-substeps", "reach_grasp-dynamic", False, False),
    ("Grasp physics with the forearm and wrist as capsules against their convex hulls (the default):",
     "reach_grasp-dynamic+capsule-forearm", "reach_grasp-dynamic", False, False),
    ("Reach trials in one compiled loop (engine.fused, the default: SIMD lanes, farsa's exp and sincos, fused\n"
     "multiply-adds) against farsa's step loop (numpy, the reference):",
     "reach-kinematic+early-end", "reach-kinematic+early-end+step-loop", False, True),
    ("Reach trials of an evolved population (generation 5000) against random genomes, both ended once the arm is still:",
     "reach-kinematic+early-end+evolved", "reach-kinematic+early-end", True, False),
]


def compare(rows: list[dict], old_path: str) -> list[str]:
    """Each row's rate (x_real_time) against the same case and threads in an earlier --out file."""
    try:
        old_rows = json.loads(pathlib.Path(old_path).read_text())
    except (OSError, ValueError) as error:
        raise FarsaError(f"--compare {old_path}: cannot read it as a bench --out file ({error})") from None
    old = {(row.get("case"), row.get("threads")): row for row in old_rows if isinstance(row, dict) and "x_real_time" in row}
    lines = ["", f"Against {old_path} (this run's x_real_time over that run's; below 1: slower now):"]
    for row in rows:
        key = (row.get("case"), row.get("threads"))
        if key in old and old[key]["x_real_time"] > 0 and "x_real_time" in row:
            lines.append(f"  {key[0]:<38} {key[1]} thread(s): {row['x_real_time'] / old[key]['x_real_time']:.2f}x")
        elif "x_real_time" in row:
            lines.append(f"  {key[0]:<38} {key[1]} thread(s): new (not in {old_path})")
    return lines


def comparisons(rows: list[dict]) -> list[str]:
    speed = {(row["case"], row["threads"]): row for row in rows}
    lines = []
    for title, case, baseline, show_steps, same_work in COMPARISONS:
        lines += ["", title]
        for (name, threads), row in speed.items():
            if name == case and (baseline, threads) in speed:
                steps = f"{100 * row['steps_run']:.1f} % of the steps run, " if show_steps else ""
                other = speed[baseline, threads]
                ratio = row["x_real_time"] / other["x_real_time"]
                agree = ""
                if same_work and "fitness" in row and "fitness" in other:
                    agree = f", the summed fitness {abs(row['fitness'] - other['fitness']) / abs(other['fitness']):.1e} apart"
                lines.append(f"  {threads} thread(s): {steps}{ratio:.2f}x the rate{agree}")
    return lines


def budget(rows: list[dict]) -> list[str]:
    lines = ["", "The paper's full reaching replication (5000 generations x 40 individuals x 400 trials x 17.5 s):"]
    for row in rows:
        if row["case"].startswith("reach-"):
            lines.append(f"  {row['case']:<38} {row['threads']} thread(s): {duration(PAPER_REACH_SIM_S / row['x_real_time'])}")
    return lines


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m farsa.bench", description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small batches and short trials: a few minutes")
    parser.add_argument("--out", help="write the rows as JSON to this file")
    parser.add_argument("--compare", metavar="OLD.json", help="print each row's rate against this earlier --out file")
    parser.add_argument("--only", metavar="CASE,...", help="only these rows (names as printed), without the grasp, Ray and GPU extras")
    args = parser.parse_args(argv)
    only = [case.strip() for case in args.only.split(",")] if args.only else None
    for case in only or []:
        if case not in CASES:
            print(f"farsa.bench: error: --only {case}: no such row{closest(case, CASES)}; the rows: {', '.join(CASES)}", file=sys.stderr)
            return 2
    if args.compare:
        try:
            compare([], args.compare)  # an unreadable file is refused before minutes of measuring
        except FarsaError as err:
            print(f"farsa.bench: error: {err}", file=sys.stderr)
            return 2
    print(f"{'case':<38}{'batch':>7}{'threads':>8}{'x_real_time':>14}{'ratio_vs_raw':>14}{'ratio_vs_loop':>15}"
          f"{'ratio_vs_replay':>16}")
    rows = run(args.quick, only)
    if only:
        print("\n".join(comparisons(rows) + budget(rows) + (compare(rows, args.compare) if args.compare else [])))
        return _write(rows, args.out)
    print("\nphysics while 40 hands hold the ball (scripted grasp, steps 200-300):")
    for threads in [os.cpu_count() or 1] if args.quick else sorted({1, os.cpu_count() or 1}):
        contact = grasp_contact_rate(threads)
        rows.append(contact)
        print(f"  {threads} thread(s): {contact['x_real_time']:,.0f}x real time, {contact['x_real_time_per_core']:,.0f}x per core"
              f" ({contact['held']}/40 held)")
    shares = grasp_physics_shares(os.cpu_count() or 1)
    rows.append(shares)
    print(f"\nthe scripted grasp's controls replayed in raw MuJoCo ({shares['held_replayed']}/40 held), {shares['threads']} thread(s):"
          f" {shares['ratio_no_contacts']:.2f}x the rate without contacts, {shares['ratio_no_constraints']:.2f}x without any"
          f" constraint (the ceiling of cheaper contacts)")
    ray_rows = ray_overhead(args.quick)
    if ray_rows:
        print("\nevaluator=ray, 2 workers on this machine, against the local batch on 2 threads (the same genomes and trials):")
    for row in ray_rows:
        print(f"  {row['case']:<38} {row['x_real_time']:>10,.0f}x real time, {row['ratio_vs_local']:.2f}x the local rate")
    rows += ray_rows
    warp_rows = warp_rate(args.quick)
    print("\nengine=warp on the first CUDA GPU, against engine=dynamic on every core (the same genomes and trials):")
    for row in warp_rows:
        print(f"  {row['case']:<38} batch {row['batch']}: {row['x_real_time']:>10,.0f}x real time, {row['ratio_vs_dynamic']:.2f}x dynamic's rate")
    if not warp_rows:
        print('  skipped: needs a CUDA GPU and pip install -e ".[gpu]"')
    rows += warp_rows
    print("\n".join(comparisons(rows) + budget(rows) + (compare(rows, args.compare) if args.compare else [])))
    return _write(rows, args.out)


def _write(rows: list[dict], out: str | None) -> int:
    if out:
        with open(out, "w") as stream:
            json.dump(rows, stream, indent=1)
        print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
