"""`archive RUN [--generation G]`: a quality-diversity run's archive as a heat map, with its coverage and QD score.

The heat map shows each filled cell of the grid over the task's two behaviour descriptors,
coloured by its elite's fitness, with a dot where each elite's descriptors lie; beside it, the share of cells filled and the QD score (the
elites' summed fitness) per generation.
"""

from __future__ import annotations

import numpy as np

from ..errors import FarsaError
from ..grid import cell_of
from . import open_run
from .plots import figure, output_path, save


def add_arguments(parser) -> None:
    parser.add_argument("run", help="a run dir of a quality-diversity algorithm (algorithm=map_elites, cma_me or novelty)")
    parser.add_argument("--generation", type=int, default=None, help="whose archive (default: the last)")


def run(args) -> list:
    record = open_run(args.run)
    archives = record.archives
    if not archives:
        raise FarsaError(f"{record.dir} logs no archive: it was not run with a quality-diversity algorithm (algorithm=map_elites, cma_me or novelty)")
    chosen = archives[-1] if args.generation is None else next((a for a in archives if a["generation"] == args.generation), None)
    if chosen is None:
        raise FarsaError(f"--generation {args.generation}: {record.dir} logs archives for generations "
                         f"{archives[0]['generation']}..{archives[-1]['generation']}")
    if len(chosen["names"]) != 2:
        raise FarsaError(f"the heat map draws two descriptors; this archive has {len(chosen['names'])} ({', '.join(chosen['names'])})")
    cells, (xb, yb) = chosen["cells"], chosen["bounds"]
    grid = np.full((cells, cells), np.nan)
    for (i, j), fitness in zip(cell_of(chosen["descriptors"], chosen["bounds"], cells), chosen["fitness"]):
        grid[j, i] = fitness if np.isnan(grid[j, i]) else max(grid[j, i], fitness)
    fig, axes = figure(1, 2, size=(11.0, 4.5))
    heat, curve = axes[0, 0], axes[0, 1]
    shown = heat.imshow(grid, origin="lower", extent=[*xb, *yb], aspect="auto", cmap="viridis")
    fig.colorbar(shown, ax=heat, label="elite's fitness")
    elites = np.asarray(chosen["descriptors"], dtype=float).reshape(-1, 2)
    heat.scatter(elites[:, 0], elites[:, 1], s=6, c="white", edgecolors="black", linewidths=0.3)  # each elite's own place
    heat.set_xlabel(chosen["names"][0])
    heat.set_ylabel(chosen["names"][1])
    heat.set_title(f"generation {chosen['generation'] + 1}: {len(chosen['fitness'])} of {cells * cells} cells filled")
    generations = record.generations
    curve.plot(generations["generation"] + 1, 100 * generations["coverage"], label="coverage %")
    curve.set_xlabel("generation")
    curve.set_ylabel("cells filled (%)")
    twin = curve.twinx()
    twin.plot(generations["generation"] + 1, generations["qd_score"], color="tab:orange", label="QD score")
    twin.set_ylabel("QD score (summed elite fitness)")
    curve.grid(alpha=0.3)
    return [save(fig, output_path(args.out, record.dir, "archive.png"))]
