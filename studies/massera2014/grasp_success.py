"""`grasp-success SWEEP`: the paper's Table 2 and the fitness components over generations.

The table (markdown) gives each replication's post-evaluation success (% of trials whose
ball is still held after the paper's 10 steps off the table), beside the stricter figures
(still held after the long hold, 5 s; lifted above its start), overall and by area, and
how far apart the palm ends in the four areas. The plot gives the mean over the best
individual's trials of each fitness component (eqs. 6-11), per generation, averaged over
the replications. A second plot, per replication, shows each area's figures, where the
palm ended against the area's centre, and what touched the ball when the table went: a
controller blind to the ball's place ends its palm in one place for all four areas.
"""

from __future__ import annotations

import numpy as np

from farsa.errors import FarsaError
from farsa.analysis.plots import figure, headline, load_runs, output_path, save

COMPONENTS = {"D": "distance", "T": "touch", "O": "open", "C": "close", "Q": "fingers", "G": "lift"}


def add_arguments(parser) -> None:
    parser.add_argument("runs", nargs="+", help="a sweep (multirun) dir, or run dirs, of the grasp experiment")


# beside the paper's success; held lowered: the same balls, the table lowered before it goes
STRICTER = {"held_long_rate": "held 5 s %", "lifted_rate": "lifted %", "held_lowered_rate": "held lowered %"}


def table(runs) -> str:
    areas = sorted({a for r in runs if r.post_evaluation for a in r.post_evaluation.get("success_percent_by_area", {})})
    head = (["replication", "seed", "generations", "success %"] + list(STRICTER.values()) + ["palm spread cm"]
            + [f"{a.replace('_', ' ')} %" for a in areas])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    rates = []
    for i, r in enumerate(runs, start=1):
        post = r.post_evaluation
        cells = [str(i), str(r.config.seed), str(len(r.generations))]
        if post is None:
            cells += ["not post-evaluated"] + [""] * (len(head) - 4)
        else:
            rates.append(100.0 * post[headline(r)])
            cells += [f"{rates[-1]:.0f}"]
            cells += [f"{100.0 * post[k]:.0f}" if k in post else "not measured" for k in STRICTER]  # older runs lack some
            cells += [f"{post['palm_spread_cm']:.1f}" if "palm_spread_cm" in post else ""]
            cells += [f"{post['success_percent_by_area'].get(a, float('nan')):.0f}" for a in areas]
        lines.append("| " + " | ".join(cells) + " |")
    if rates:
        lines.append(f"| mean of {len(rates)} | | | {np.mean(rates):.1f} +- {np.std(rates):.1f} |" + " |" * (len(head) - 4))
    return "\n".join(lines) + "\n"


def areas_figure(runs, path):
    """Per replication: each area's rates, its palm ends against the areas' centres, and its touches."""
    measured = [r for r in runs if r.post_evaluation and "by_area" in r.post_evaluation]
    if not measured:
        return None
    fig, axes = figure(len(measured), 3, size=(14.0, 3.8 * len(measured)))
    for row, r in zip(axes, measured):
        by_area = r.post_evaluation["by_area"]
        x = np.array([a["area"] for a in by_area])
        rates = [k for k in ("success %", "held_long %", "lifted %", "held lowered %") if k in by_area[0]]
        width = 0.8 / len(rates)
        for j, key in enumerate(rates):
            row[0].bar(x + (j - (len(rates) - 1) / 2) * width, [a[key] for a in by_area], width=width, label=key)
        row[0].set(xlabel="area", ylabel="% of its trials", ylim=(0, 100), xticks=x,
                   title=f"seed {r.config.seed}, generation {r.post_evaluation.get('generation', len(r.generations) - 1)}")
        row[0].legend(fontsize=8)
        centres = np.asarray(r.config.task.areas, dtype=float)
        row[1].scatter(100 * centres[:, 1], 100 * centres[:, 0], marker="s", s=80, c="lightgray", label="area centre")
        ends = np.array([[a["palm y cm"], a["palm x cm"]] for a in by_area], dtype=float)  # None (all unstable): NaN, not drawn
        row[1].scatter(ends[:, 0], ends[:, 1], c=x, cmap="viridis", label="palm's mean end")
        for a, (y, xx) in zip(by_area, ends):
            row[1].annotate(str(a["area"]), (y, xx), textcoords="offset points", xytext=(4, 4))
        row[1].set(xlabel="y (cm, + is the robot's right)", ylabel="x (cm, - is ahead)",
                   title=f"palm ends (spread {r.post_evaluation['palm_spread_cm']:.1f} cm)")
        row[1].set_aspect("equal", adjustable="datalim")
        row[1].legend(fontsize=8)
        parts = [part for part in ("fingers", "palm", "arm", "body") if f"{part} touch %" in by_area[0]]  # older logs: no body
        for j, part in enumerate(parts):
            row[2].bar(x + (j - (len(parts) - 1) / 2) * 0.2, [a[f"{part} touch %"] for a in by_area], width=0.2, label=part)
        row[2].set(xlabel="area", ylabel="% of trials touching", ylim=(0, 100), xticks=x, title="what touched the ball as the table went")
        row[2].legend(fontsize=8)
    return save(fig, path)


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
    written = [md, save(fig, md.with_name("grasp_components.png"))]
    areas = areas_figure(runs, md.with_name("grasp_areas.png"))
    return written + ([areas] if areas else [])
