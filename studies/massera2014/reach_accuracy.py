"""`reach-accuracy SWEEP`: the paper's Figure 2, from post-evaluations over the 2304 targets.

A box plot per condition (steady or unsteady encoding x incremental or not) of the % of
targets each run reaches within task.success_distance (5 cm), and a map of the targets
coloured by the % of runs that miss them, seen from above and from the side.
"""

from __future__ import annotations

import numpy as np

from farsa.errors import FarsaError
from farsa.analysis.plots import figure, headline, load_runs, output_path, save


def add_arguments(parser) -> None:
    parser.add_argument("runs", nargs="+", help="a sweep (multirun) dir, or run dirs, of the reaching experiment")


def label(cfg) -> str:
    return f"{cfg.task.encoding}\n{'incremental' if cfg.task.incremental else 'non-incremental'}"


def run(args) -> list:
    from farsa.runs.rerun import rebuild

    runs, where = load_runs(args.runs)
    done = [r for r in runs if r.post_evaluation and "distances_m" in r.post_evaluation]  # post-evaluated on targets
    if not done:
        raise FarsaError(f"no finished reaching run with a post-evaluation over targets in {', '.join(args.runs)}")
    order = [f"{e}\n{i}" for e in ("steady", "unsteady") for i in ("non-incremental", "incremental")]
    by_condition: dict[str, list[float]] = {}
    for r in done:
        by_condition.setdefault(label(r.config), []).append(r.post_evaluation[headline(r)])
    names = [c for c in order if c in by_condition] + [c for c in by_condition if c not in order]
    targets = rebuild(done[0], engine="kinematic").task.output("reachable_targets", None)
    distances = np.array([r.post_evaluation["distances_m"] for r in done])
    if distances.shape[1] != len(targets):
        raise FarsaError(f"post-evaluations cover {distances.shape[1]} targets, the task has {len(targets)}")
    missed = 100.0 * (distances > done[0].config.task.success_distance).mean(axis=0)

    fig, axes = figure(1, 3, size=(15.0, 4.8))
    box = axes[0, 0]
    box.boxplot([by_condition[c] for c in names], tick_labels=[f"{c}\n(n={len(by_condition[c])})" for c in names])
    for i, c in enumerate(names, start=1):
        box.scatter(np.full(len(by_condition[c]), i) + np.linspace(-0.08, 0.08, len(by_condition[c])), by_condition[c],
                    s=12, color="k", zorder=3)
    box.set_ylabel(f"% of {len(targets)} targets within {100 * done[0].config.task.success_distance:.0f} cm")
    box.set_title("reaching accuracy per condition (Fig. 2)")
    box.grid(axis="y", alpha=0.3)
    for ax, (i, j, name) in zip(axes[0, 1:], ((0, 1, "from above: x, y"), (0, 2, "from the side: x, z"))):
        shown = ax.scatter(targets[:, i], targets[:, j], c=missed, cmap="RdYlGn_r", vmin=0, vmax=100, s=10)
        ax.set_xlabel("xyz"[i] + " (m)")
        ax.set_ylabel("xyz"[j] + " (m)")
        ax.set_aspect("equal")
        ax.set_title(f"targets missed, {name}")
    fig.colorbar(shown, ax=axes[0, 2], label=f"% of {len(done)} runs that miss the target")
    for c in names:
        values = np.array(by_condition[c])
        print(f"{c.replace(chr(10), ', ')}: {len(values)} run(s), reached median {np.median(values):.1f} %, "
              f"range {values.min():.1f}-{values.max():.1f} %")
    print(f"targets missed by every run: {int((missed == 100).sum())} of {len(targets)}")
    return [save(fig, output_path(args.out, where, "reach_accuracy.png"))]
