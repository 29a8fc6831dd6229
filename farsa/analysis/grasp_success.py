"""`grasp-success SWEEP`: the paper's Table 2 and the fitness components over generations.

The table (markdown) gives each replication's post-evaluation success (% of trials whose
ball is still held, off the table), overall and by area. The plot gives the mean over
the best individual's trials of each fitness component (eqs. 6-11), per generation,
averaged over the replications.
"""

from __future__ import annotations

import numpy as np

from ..errors import FarsaError
from .plots import figure, headline, load_runs, output_path, save

COMPONENTS = {"D": "distance", "T": "touch", "O": "open", "C": "close", "Q": "fingers", "G": "lift"}


def add_arguments(parser) -> None:
    parser.add_argument("runs", nargs="+", help="a sweep (multirun) dir, or run dirs, of the grasp experiment")


def table(runs) -> str:
    areas = sorted({a for r in runs if r.post_evaluation for a in r.post_evaluation.get("success_percent_by_area", {})})
    head = ["replication", "seed", "generations", "success %"] + [f"{a.replace('_', ' ')} %" for a in areas]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    rates = []
    for i, r in enumerate(runs, start=1):
        post = r.post_evaluation
        cells = [str(i), str(r.config.seed), str(len(r.generations))]
        if post is None:
            cells += ["not post-evaluated"] + [""] * len(areas)
        else:
            rates.append(100.0 * post[headline(r)])
            cells += [f"{rates[-1]:.0f}"] + [f"{post['success_percent_by_area'].get(a, float('nan')):.0f}" for a in areas]
        lines.append("| " + " | ".join(cells) + " |")
    if rates:
        lines.append(f"| mean of {len(rates)} | | | {np.mean(rates):.1f} +- {np.std(rates):.1f} |" + " |" * len(areas))
    return "\n".join(lines) + "\n"


def run(args) -> list:
    runs, where = load_runs(args.runs)
    # the grasp runs: their champions' trials carry eqs. 6-11's components
    runs = [r for r in runs if r.best and set(COMPONENTS) <= set(r.best[0].get("trials", {}))]
    if not runs:
        raise FarsaError(f"no run of the grasp experiment (fitness components {', '.join(COMPONENTS)}) in {', '.join(args.runs)}")
    md = output_path(args.out, where, "grasp_success.md")
    md.parent.mkdir(parents=True, exist_ok=True)
    md.write_text(f"# Grasp success per replication ({len(runs)} runs)\n\n" + table(runs))
    print(md.read_text())

    fig, axes = figure()
    ax = axes[0, 0]
    curves = {}
    for r in runs:
        for key in COMPONENTS:
            curves.setdefault(key, []).append([np.mean(b["trials"][key]) for b in r.best if key in b.get("trials", {})])
    window = 1
    for key, name in COMPONENTS.items():
        length = min(map(len, curves[key]))
        if length:
            values = np.array([c[:length] for c in curves[key]]).mean(axis=0)
            window = max(1, length // 25)  # the champion changes every generation: smooth the noise
            smooth = np.convolve(values, np.ones(window) / window, mode="valid")
            ax.plot(np.arange(window, length + 1), smooth, label=f"{key}: {name}")
    ax.set_xlabel("generation")
    ax.set_ylabel("mean over the best's trials")
    ax.set_title(f"fitness components (eqs. 6-11), {len(runs)} run(s)"
                 + (f", running mean of {window} generations" if window > 1 else ""))
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=6, loc="upper center", bbox_to_anchor=(0.5, -0.15))
    return [md, save(fig, md.with_name("grasp_components.png"))]
