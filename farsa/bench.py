"""`python -m farsa.bench [--quick] [--out FILE] [--compare OLD.json]`: throughput, as ratios measured side by side.

The cases are the studies' (`bench:` in each studies/NAME/study.yaml: their workloads, the
comparisons between them, the budgets to time, and rows of their own). For each case it
measures, in the same run:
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
import importlib
import json
import os
import pathlib
import sys
import time

import mujoco
import mujoco.batch
import numpy as np

from .runs import checkpoint
from . import compile as compile_experiment
from . import compose
from .errors import FarsaError, closest
from .progress import duration

ROOT = pathlib.Path(__file__).resolve().parents[1]  # a case's evolved population is a run dir in the checkout
INDIVIDUALS = 40  # genomes per case: the paper's population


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


def evolved_population(experiment, run_dir: pathlib.Path) -> np.ndarray:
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
    fitness = float(np.sum(experiment.evaluate(params, trials).fitness))  # and warm up: allocation, JIT
    wall = _measure(lambda: experiment.evaluate(params, trials), repeats)
    nominal = individuals * len(next(iter(trials.values()))) * experiment.task.trial_steps  # early-ended steps count as done
    recorded = []

    def record_controls(step, sim, inputs, outputs):
        if step >= 0:  # what the actuators wrote for this step
            recorded.append(sim.ctrl.copy())

    steps_run = experiment.evaluate(params, trials, observer=record_controls).steps_run
    return (nominal / wall, nominal * experiment.control_dt / wall, np.stack(recorded, axis=1), steps_run / nominal,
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


def _studies_bench() -> dict:
    """Every study's `bench:` section (cases, ray, warp, comparisons, budgets, extras), merged in study order."""
    from .study import load, studies

    merged = {"cases": {}, "ray": {}, "warp": None, "comparisons": [], "budgets": [], "extras": []}
    for name in studies():
        section = load(name).get("bench") or {}
        merged["cases"].update(section.get("cases") or {})
        merged["ray"].update(section.get("ray") or {})
        merged["warp"] = section.get("warp") or merged["warp"]
        merged["comparisons"] += section.get("comparisons") or []
        merged["budgets"] += section.get("budgets") or []
        if section.get("extras"):
            merged["extras"].append(f"farsa.studies.{name}.{section['extras']}")
    return merged


BENCH = _studies_bench()
CASES = BENCH["cases"]  # name: {overrides, quick, full, evolved}; "+early-end" and the rest: see the study.yaml


def run(quick: bool, only: list[str] | None = None) -> list[dict]:
    cores = os.cpu_count() or 1
    rows = []
    for case, spec in CASES.items():
        if only and case not in only:
            continue
        evolved = ROOT / spec["evolved"] if spec.get("evolved") else None
        if evolved and not (evolved / "checkpoint.npz").exists():
            print(f"{case:<38} skipped: no snapshot at {evolved} (run from a checkout)", flush=True)
            continue
        extra = list(spec.get("quick" if quick else "full") or [])
        for threads in sorted({1, cores}):
            cfg_overrides = list(spec["overrides"]) + extra + [f"engine.threads={threads}"]
            experiment = compile_experiment(compose(cfg_overrides))
            nsim = INDIVIDUALS * len(next(iter(experiment.training_trials(np.random.default_rng(1)).values())))
            dynamic = experiment.cfg.engine.name == "dynamic"
            # best of several: a kinematic evaluation takes a fraction of a second, and one is at the mercy of the load
            repeats = (1 if dynamic else 3) if quick else 2
            params = evolved_population(experiment, evolved) if evolved else None
            steps_per_s, x_real_time, controls, steps_run, fitness = _farsa_rate(experiment, INDIVIDUALS, repeats, params)
            kinematic_only = ("engine.fused=",)  # the raw and loop baselines run MuJoCo physics of the same case
            physics = experiment if dynamic else compile_experiment(compose(
                [o for o in cfg_overrides if not o.startswith(kinematic_only)] + ["engine=dynamic"]))
            raw = _raw_rate(physics, nsim, threads, 20 if quick else 60, repeats=2)
            loop = _loop_rate(physics, 100 if quick else 400)
            row = {"case": case, "batch": nsim, "threads": threads, "x_real_time": round(x_real_time, 1),
                   "ratio_vs_raw": round(steps_per_s / raw, 3), "ratio_vs_loop": round(steps_per_s / loop, 2),
                   "steps_run": round(steps_run, 4), "fitness": fitness}
            if dynamic:  # the same physics as farsa's: only sensors, network and actuators differ
                row["ratio_vs_replay"] = _ratio_vs_replay(experiment, INDIVIDUALS, params, controls, threads, 3 if quick else 4)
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


def ray_overhead(quick: bool) -> list[dict]:
    """evaluator=ray with 2 workers on this machine against the local batch on 2 threads, on
    the same genomes and trials: what a cluster user pays per generation (startup not counted)."""
    import importlib.util

    if importlib.util.find_spec("ray") is None:
        return []
    rows = []
    for case, base in BENCH["ray"].items():  # the case's workload on its preset's engine, with the case's quick or full trials
        overrides = list(base) + list(CASES[case].get("quick" if quick else "full") or [])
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


def gym_overhead(quick: bool) -> list[dict]:
    """farsa.gym's vector env against farsa's own step loop on the same batch, trials and commands:
    what an RL library pays for stepping farsa one call at a time (its score every step included)."""
    import importlib.util

    if importlib.util.find_spec("gymnasium") is None:
        return []
    from .gym import FarsaVectorEnv

    rows = []
    # the env runs every trial to its end, and so does the loop here
    cases = (("icub_reach", 1000, {"task__settle__steps": 0}, {"task__duration_s": 4.0}),
             ("icub_reach_grasp", 40, {"task__end_lost_trials": "false"}, {"task__trial_steps": 100}))
    for experiment_name, num_envs, full_length, shorter in cases:
        settings = full_length | (shorter if quick else {})
        envs = FarsaVectorEnv(experiment_name, num_envs=num_envs, **settings)
        experiment, steps = envs.experiment, envs.experiment.task.trial_steps
        commands = np.random.default_rng(0).uniform(0, 1, (num_envs, envs.single_action_space.shape[0]))

        def episode():
            envs.reset(seed=1)
            for _ in range(steps):
                envs.step(commands)

        def loop():  # the env's trials, through farsa's step loop
            experiment.evaluate(None, envs.episodes.trials, controller=lambda step, sensed, sim: commands,
                                simulation=envs.episodes.sim)

        envs.reset(seed=1)
        episode(), loop()  # warm up
        best = _measure_side_by_side({"env": episode, "loop": loop}, 2 if quick else 3)
        rate = num_envs * steps / best["env"]
        rows.append({"case": f"{experiment_name}-gym-vector-env", "batch": num_envs, "threads": 1,
                     "x_real_time": round(rate * experiment.control_dt, 1),
                     "ratio_vs_step_loop": round(best["loop"] / best["env"], 3)})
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
    if not BENCH["warp"]:
        return []
    overrides = list(BENCH["warp"]) + [f"task.trial_steps={steps}"]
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
    for each in BENCH["comparisons"]:  # the studies' own: a case against its baseline from the same run
        title, case, baseline = each["title"], each["case"], each["baseline"]
        show_steps, same_work = each.get("steps", False), each.get("same_work", False)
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
    """How long each study's budget (`budgets:`, simulated seconds) takes at the rate of the rows it names."""
    lines = []
    for each in BENCH["budgets"]:
        lines += ["", each["title"]]
        for row in rows:
            if row["case"].startswith(each["rows"]) and "ratio_vs_raw" in row:
                lines.append(f"  {row['case']:<38} {row['threads']} thread(s): {duration(each['simulated_s'] / row['x_real_time'])}")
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
    for module in BENCH["extras"]:  # a study's own rows, such as the grasp's held-ball physics
        extra_rows, lines = importlib.import_module(module).rows(args.quick)
        rows += extra_rows
        print("\n".join(lines))
    ray_rows = ray_overhead(args.quick)
    if ray_rows:
        print("\nevaluator=ray, 2 workers on this machine, against the local batch on 2 threads (the same genomes and trials):")
    for row in ray_rows:
        print(f"  {row['case']:<38} {row['x_real_time']:>10,.0f}x real time, {row['ratio_vs_local']:.2f}x the local rate")
    rows += ray_rows
    gym_rows = gym_overhead(args.quick)
    if gym_rows:
        print("\nfarsa.gym's vector env, one call a step, against farsa's step loop on the same batch and commands:")
    for row in gym_rows:
        print(f"  {row['case']:<38} batch {row['batch']}: {row['x_real_time']:>10,.0f}x real time, "
              f"{row['ratio_vs_step_loop']:.2f}x the step loop's rate")
    rows += gym_rows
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
