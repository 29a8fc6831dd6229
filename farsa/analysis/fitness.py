"""`fitness RUN...|SWEEP`: best and mean fitness per generation; mean +- std over seeds.

FARSA's statistics viewer: runs that differ only by seed form one condition, drawn as
the mean of their per-generation best with a band of one standard deviation, and the
mean of their population means dashed. A single run shows its own curves. Conditions
are named by the overrides that differ between them. A multi-objective run (algorithm=nsga2)
also gets its Pareto fronts drawn, objective against objective, at four generations
(`fitness-front.png` beside `fitness.png`).
"""

from __future__ import annotations

import numpy as np

from .plots import condition, figure, load_runs, output_path, save


def add_arguments(parser) -> None:
    parser.add_argument("runs", nargs="+", help="run dirs, or a sweep (multirun) dir")


def condition_curves(runs) -> dict[str, dict]:
    """Runs that differ only by seed as one condition: {name: {"runs", "generation", "best" (runs, G),
    "mean" (runs, G)}}, over the generations all its runs reached; names keep only what differs."""
    groups: dict[str, list] = {}
    for r in runs:
        if len(r.generations):
            groups.setdefault(condition(r), []).append(r.generations)
    shared = set.intersection(*(set(label.split()) for label in groups)) if len(groups) > 1 else set()
    curves = {}
    for label, tables in groups.items():
        length = min(len(t) for t in tables)  # seeds of one sweep may have run for different lengths
        name = " ".join(t for t in label.split() if t not in shared) or label if len(groups) > 1 else label
        curves[name] = {"label": label, "runs": len(tables), "generation": tables[0]["generation"].to_numpy()[:length] + 1,
                        "best": np.array([t["best"].to_numpy()[:length] for t in tables]),
                        "mean": np.array([t["mean"].to_numpy()[:length] for t in tables])}
    return curves


def run(args) -> list:
    runs, where = load_runs(args.runs)
    curves = condition_curves(runs)
    fig, axes = figure(size=(8.0, 4.8 + 0.22 * 2 * len(curves)))
    ax = axes[0, 0]
    colors = iter(["C0", "C1", "C2", "C3", "C4", "C5", "C6", "C7", "C8", "C9"] * 10)
    for name, curve in curves.items():
        color = next(colors)
        x, best, mean = curve["generation"], curve["best"], curve["mean"]
        name = name if len(curves) > 1 else ""
        if curve["runs"] == 1:
            ax.plot(x, best[0], color=color, label=f"{name} best".strip())
            ax.plot(x, mean[0], color=color, linestyle="--", label=f"{name} mean".strip())
        else:
            ax.plot(x, best.mean(axis=0), color=color, label=f"{name} best, mean of {curve['runs']} seeds".strip())
            ax.fill_between(x, best.mean(axis=0) - best.std(axis=0), best.mean(axis=0) + best.std(axis=0), color=color,
                            alpha=0.2, linewidth=0)
            ax.plot(x, mean.mean(axis=0), color=color, linestyle="--", label=f"{name} population mean".strip())
        print(f"{curve['label']}: {curve['runs']} run(s), {len(x)} generations, final best {best[:, -1].mean():.4g}"
              + (f" +- {best[:, -1].std():.3g}" if curve["runs"] > 1 else ""))
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness")
    ax.set_title(f"fitness, {sum(c['runs'] for c in curves.values())} run(s)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=1 if len(curves) > 2 else 2)
    path = output_path(args.out, where, "fitness.png")
    written = [save(fig, path)]
    fronts = [r for r in runs if r.fronts]
    if fronts:
        written.append(save(front_figure(fronts[0].fronts), path.with_name(f"{path.stem}-front.png")))
    return written


def front_figure(fronts: list[dict]):
    """Every pair of objectives: the front at the first, two middle and the last logged generation."""
    names = fronts[0]["objectives"]
    pairs = [(i, j) for i in range(len(names)) for j in range(i + 1, len(names))] or [(0, 0)]
    cols = min(3, len(pairs))
    rows = -(-len(pairs) // cols)
    fig, axes = figure(rows, cols, size=(3.6 * cols, 3.2 * rows))
    shown = sorted({0, len(fronts) // 3, 2 * len(fronts) // 3, len(fronts) - 1})
    for k, (i, j) in enumerate(pairs):
        ax = axes[k // cols, k % cols]
        for n, index in enumerate(shown):
            values = np.asarray(fronts[index]["front"], dtype=float)
            ax.scatter(values[:, i], values[:, j], s=12, color=f"C{n}", label=f"generation {fronts[index]['generation'] + 1}")
        ax.set_xlabel(names[i])
        ax.set_ylabel(names[j])
        ax.set_title(f"{names[i]} vs {names[j]}")
        ax.grid(alpha=0.3)
    for k in range(len(pairs), rows * cols):
        axes[k // cols, k % cols].axis("off")
    axes[0, 0].legend(fontsize=7)
    last = fronts[-1]
    print(f"Pareto front at generation {last['generation'] + 1}: {len(last['front'])} individuals over {', '.join(names)}")
    return fig
