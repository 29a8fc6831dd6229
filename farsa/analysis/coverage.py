"""`coverage RUNS... [--cells N]`: runs of any algorithms compared as quality-diversity runs, on one grid.

Every individual a run evaluated (/farsa/behaviours: runs with log.behaviours=true) goes
into one passive archive per run, a grid of N x N cells over the task's behaviour
descriptors: its coverage (the share of cells any individual reached), its QD score (the sum
of each cell's best fitness) and the best fitness, by evaluations spent. So a GA's run is
measured as a MAP-Elites run is, on the same cells. The markdown table gives each run's
figures at its end, its post-evaluated headline (and, for a task that reports by area, each
area's), and each algorithm's mean and spread; the plot gives coverage and QD score against
evaluations, one line per run, coloured by algorithm. With --elites K each quality-diversity
run's K fittest elites (from its checkpoint) are post-evaluated too, and a third table gives
the best of them overall and in each area: whether any elite does what the selected one does
not (does any grasp elite hold in areas 1 and 2?).
"""

from __future__ import annotations

import numpy as np

from .. import registry
from ..errors import FarsaError
from ..grid import coverage_and_qd_score
from .plots import figure, headline, load_runs, output_path, save


def add_arguments(parser) -> None:
    parser.add_argument("runs", nargs="+", help="sweep dirs or run dirs, each run with log.behaviours=true")
    parser.add_argument("--cells", type=int, default=10, help="grid cells along each descriptor (default 10, as the QD algorithms')")
    parser.add_argument("--elites", type=int, default=0, help="post-evaluate each QD run's K fittest elites too (default 0: none)")


def curves(run, cells: int) -> dict:
    """The run's passive archive, generation by generation: evaluations, coverage, QD score, best fitness."""
    records = run.behaviours
    if not records:
        raise FarsaError(f"{run.dir} logs no behaviours: run it with log.behaviours=true")
    bounds, fitness, descriptors = records[0]["bounds"], [], []
    out = {"evaluations": [], "coverage": [], "qd_score": [], "best": []}
    for record in records:
        fitness += record["fitness"]
        descriptors += record["descriptors"]
        coverage, qd_score = coverage_and_qd_score(descriptors, fitness, bounds, cells)
        out["evaluations"].append(len(fitness))
        out["coverage"].append(coverage)
        out["qd_score"].append(qd_score)
        out["best"].append(max(fitness))
    return out


def by_area(post: dict) -> dict:
    """A post-evaluation's per-area headline, where the task reports one (the grasp's success by area)."""
    return next((v for k, v in post.items() if k.endswith("_by_area") and isinstance(v, dict)), {})


def spread(values) -> str:
    """Mean +- standard deviation of the values given (None: not measured)."""
    values = [v for v in values if v is not None]
    return f"{np.mean(values):.3g} +- {np.std(values):.2g}" if values else ""


def table(runs, measured: list[dict]) -> str:
    areas = sorted({a for r in runs if r.post_evaluation for a in by_area(r.post_evaluation)})
    head = (["algorithm", "seed", "generations", "evaluations", "best fitness", "coverage %", "QD score", "post-evaluated"]
            + [a.replace("_", " ") for a in areas])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    groups: dict[str, list] = {}
    for r, m in zip(runs, measured):
        post, name = r.post_evaluation or {}, r.config.algorithm.name
        figure_ = headline(r)
        value = f"{figure_} {post[figure_]:.4g}" if figure_ in post else "not post-evaluated"
        cells = [name, str(r.config.seed), str(len(m["evaluations"])), str(m["evaluations"][-1]), f"{m['best'][-1]:.4g}",
                 f"{100 * m['coverage'][-1]:.0f}", f"{m['qd_score'][-1]:.4g}", value]
        cells += [f"{by_area(post).get(a, float('nan')):.0f}" for a in areas]
        lines.append("| " + " | ".join(cells) + " |")
        groups.setdefault(name, []).append((m, post.get(figure_)))
    lines += ["", "| algorithm | runs | best fitness | coverage % | QD score | post-evaluated |", "|---|---|---|---|---|---|"]
    for name, group in groups.items():
        lines.append(f"| {name} | {len(group)} | {spread([m['best'][-1] for m, _ in group])} | "
                     f"{spread([100 * m['coverage'][-1] for m, _ in group])} | {spread([m['qd_score'][-1] for m, _ in group])} | "
                     f"{spread([p for _, p in group])} |")
    return "\n".join(lines) + "\n"


def elite_reports(run, count: int) -> list[dict]:
    """The post-evaluations of a quality-diversity run's `count` fittest elites, each with its cell."""
    from ..runs import checkpoint
    from ..runs.rerun import cell_elites, rebuild

    if not (run.dir / checkpoint.NAME).exists():
        return []
    stored = checkpoint.load(run.dir)
    experiment = rebuild(run)
    found = cell_elites(experiment.make_algorithm(), stored["algorithm"])[:count]
    return [experiment.post_evaluate(genome, curriculum=stored["curriculum"]) | {"cell": list(cell)} for cell, _, genome in found]


def elites_table(runs, count: int) -> str:
    rows, areas = [], set()
    for r in runs:
        reports = elite_reports(r, count)
        if reports:
            rows.append((r, reports))
            areas |= {a for report in reports for a in by_area(report)}
    if not rows:
        return ""
    areas = sorted(areas)
    head = ["algorithm", "seed", "elites re-tested", "best elite (cell)"] + [f"best in {a.replace('_', ' ')}" for a in areas]
    lines = ["", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r, reports in rows:
        figure_ = headline(r)
        sign = 1 if registry.lookup("task", r.config.task.name).headline_higher_is_better else -1
        best = max(reports, key=lambda report: sign * report[figure_])
        cells = [r.config.algorithm.name, str(r.config.seed), str(len(reports)), f"{figure_} {best[figure_]:.4g} ({best['cell']})"]
        cells += [f"{max(by_area(report).get(a, float('nan')) for report in reports):.0f}" for a in areas]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def run(args) -> list:
    runs, where = load_runs(args.runs)
    if args.cells < 1:
        raise FarsaError(f"--cells {args.cells}: give a whole number of cells, at least 1")
    measured = [curves(r, args.cells) for r in runs]
    out = output_path(args.out, where, "coverage.png")
    out.parent.mkdir(parents=True, exist_ok=True)
    md = out.with_suffix(".md")
    md.write_text(table(runs, measured) + (elites_table(runs, args.elites) if args.elites > 0 else ""))
    fig, axes = figure(1, 2, size=(12.0, 4.5))
    names, labelled = sorted({r.config.algorithm.name for r in runs}), set()
    for r, m in zip(runs, measured):
        name = r.config.algorithm.name
        label = None if name in labelled else name  # one legend entry per algorithm
        labelled.add(name)
        for ax, key, scale in zip(axes[0], ("coverage", "qd_score"), (100, 1)):
            ax.plot(m["evaluations"], np.asarray(m[key]) * scale, color=f"C{names.index(name)}", label=label, alpha=0.8)
    axes[0, 0].set_ylabel("cells reached (%)")
    axes[0, 1].set_ylabel("QD score (summed best fitness per cell)")
    for ax in axes[0]:
        ax.set_xlabel("evaluations")
        ax.grid(alpha=0.3)
    axes[0, 0].legend()
    return [save(fig, out), md]
