"""engine=warp's check on a GPU machine (issue 14), as one short script:

    python tests/gpu_check.py                      # on a CUDA GPU, about 5 minutes
    python tests/gpu_check.py --device cpu --quick  # MuJoCo Warp's CPU device, small sizes

1. the scripted grasp holds in the same placements as on engine=dynamic;
2. a reach post-evaluation (a fixed genome, MuJoCo physics) matches engine=dynamic within 5 mm;
3. engine=warp's rate beside engine=dynamic's, at the paper's batch and at larger ones until
   the device's memory runs out, as ratios from the same run (farsa.bench.warp_rate).
It prints one JSON line per check and exits 1 if check 1 or 2 fails.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

import farsa  # noqa: E402
from farsa.bench import warp_rate  # noqa: E402
from test_reach_grasp import placements, scripted_grasp  # noqa: E402


def grasp_holds(device: list[str], quick: bool) -> dict:
    held = {}
    for engine in (["engine=dynamic"], ["engine=warp", *device]):
        experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp", *engine]))
        balls = placements(experiment.task)[: 2 if quick else 20]
        _, per_trial, details = scripted_grasp(experiment, balls)
        held[engine[0]] = details["success"][0].astype(bool).tolist(), per_trial[0]
    (cpu, cpu_fitness), (gpu, gpu_fitness) = held["engine=dynamic"], held["engine=warp"]
    return {"check": "scripted grasp", "ok": cpu == gpu and all(cpu), "held_dynamic": sum(cpu), "held_warp": sum(gpu),
            "placements": len(cpu), "max_fitness_difference": float(np.abs(cpu_fitness - gpu_fitness).max())}


def reach_matches(device: list[str], quick: bool) -> dict:
    distances = {}
    for engine in (["engine=dynamic"], ["engine=warp", *device]):
        experiment = farsa.compile(farsa.compose(["+robot=icub", "+task=reach", *engine]
                                                 + (["task.duration_s=2"] if quick else [])))
        targets = experiment.task.reachable_targets[:: 144 if quick else 1]
        genome = np.random.default_rng(0).uniform(-5, 5, (1, experiment.num_parameters))
        _, _, details = experiment.evaluate(genome, {"targets": targets})
        distances[engine[0]] = np.asarray(details["distance"][0])
    gap = np.abs(distances["engine=dynamic"] - distances["engine=warp"])
    return {"check": "reach post-evaluation", "ok": bool(gap.max() < 0.005), "targets": len(gap),
            "max_distance_difference_m": float(gap.max()), "mean_distance_difference_m": float(gap.mean())}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--device", help="engine.device (default: the first CUDA GPU)")
    parser.add_argument("--quick", action="store_true", help="2 placements, 16 targets, 5-step bench trials")
    args = parser.parse_args(argv)
    device = [f"engine.device={args.device}"] if args.device else []
    results = [grasp_holds(device, args.quick), reach_matches(device, args.quick)]
    for row in results:
        print(json.dumps(row), flush=True)
    for individuals in (40, 400, 4000) if not args.quick else (40,):  # 160, 1600, 16000 worlds at 4 trials
        try:
            rows = warp_rate(args.quick, device=args.device, trial_steps=5 if args.quick else None, individuals=individuals)
        except Exception as err:  # the device's memory, most likely: the batch before was the largest that fits
            print(json.dumps({"check": "bench", "individuals": individuals, "stopped": str(err).splitlines()[0][:200]}))
            break
        for row in rows:
            print(json.dumps({"check": "bench"} | row), flush=True)
    return 0 if all(row["ok"] for row in results) else 1


if __name__ == "__main__":
    sys.exit(main())
