"""`lesion RUN`: every single-neuron lesion of the best individual, and what each costs.

Each sensor, hidden and motor neuron in turn is silenced (its output held at 0, as
FARSA's lesion tool did) and the individual is post-evaluated; the plot shows the drop in
post-evaluation fitness per neuron, the markdown table next to it the task's report.
"""

from __future__ import annotations

import pathlib
import time

import numpy as np

from ..progress import duration
from ..runs.rerun import rebuild
from . import open_run
from .plots import figure, output_path, save


def add_arguments(parser) -> None:
    parser.add_argument("run", help="a run dir")
    parser.add_argument("--layers", default="sensor,hidden,motor", help="which layers' neurons to lesion (comma-separated)")


def run(args) -> list:
    record = open_run(args.run)
    experiment = rebuild(record)
    network = experiment.network
    layers = [layer.strip() for layer in args.layers.split(",")]
    neurons = [n for n in network.neuron_labels() if n.split(".")[0] in layers]
    genome = record.best_genome()
    baseline = experiment.post_evaluate(genome)
    rows, started = [], time.perf_counter()
    for i, neuron in enumerate(neurons):
        network.set_clamp({neuron: 0.0})
        rows.append((neuron, experiment.post_evaluate(genome)))
        elapsed = time.perf_counter() - started
        print(f"lesion {i + 1}/{len(neurons)} {neuron}: fitness {rows[-1][1]['fitness']:.4g} "
              f"(baseline {baseline['fitness']:.4g})  ETA {duration(elapsed / (i + 1) * (len(neurons) - i - 1))}", flush=True)
    network.set_clamp({})
    drop = np.array([baseline["fitness"] - report["fitness"] for _, report in rows])
    names = [neuron for neuron, _ in rows]

    fig, axes = figure(size=(max(6.0, 0.35 * len(names) + 2), 4.2))
    ax = axes[0, 0]
    colors = ["C0" if n.startswith("sensor") else "C1" if n.startswith("hidden") else "C2" for n in names]
    ax.bar(range(len(names)), drop, color=colors)
    ax.set_xticks(range(len(names)), names, rotation=90, fontsize=7)
    ax.axhline(0, color="k", linewidth=0.8)
    ax.set_ylabel("fitness drop (baseline - lesioned;\n< 0: the lesion helps)")
    ax.set_title(f"single-neuron lesions (baseline fitness {baseline['fitness']:.4g})")
    ax.grid(axis="y", alpha=0.3)
    png = save(fig, output_path(args.out, pathlib.Path(args.run), "lesions.png"))

    key = experiment.task.headline  # the task's main post-evaluation figure
    head = f"| neuron | label | fitness | drop | {key} |"
    lines = [head, "|" + "---|" * (head.count("|") - 1), f"| none | | {baseline['fitness']:.4g} | 0 | {baseline[key]:.4g} |"]
    labels = dict(zip(network.neuron_labels(), network.inputs + [f"hidden {j}" for j in range(network.n_hidden)] + network.outputs))
    for (neuron, report), d in zip(rows, drop):
        lines.append(f"| {neuron} | {labels[neuron]} | {report['fitness']:.4g} | {d:.4g} | {report[key]:.4g} |")
    md = png.with_suffix(".md")
    md.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return [png, md]
