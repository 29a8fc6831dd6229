"""What the analysis scripts share: where outputs go, figures, and runs grouped by condition."""

from __future__ import annotations

import json
import pathlib

import numpy as np

from ..errors import FarsaError
from ..runread import log_parts
from . import Run, open_run, open_sweep


def figure(rows: int = 1, cols: int = 1, size=(7.0, 4.5)):
    import matplotlib

    matplotlib.use("Agg")  # files only: no display needed
    import matplotlib.pyplot as plt

    return plt.subplots(rows, cols, figsize=size, squeeze=False)


def plotted(fig) -> list[dict]:
    """What each axes of fig shows, as numbers: its lines, its points and its bars."""
    from matplotlib.collections import PathCollection
    from matplotlib.patches import Rectangle

    def numbers(values):
        return np.asarray(values, dtype=float).tolist()

    return [{"title": ax.get_title(), "xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(),
             "lines": [{"label": line.get_label(), "x": numbers(line.get_xdata()), "y": numbers(line.get_ydata())}
                       for line in ax.get_lines()],
             "points": [numbers(c.get_offsets()) for c in ax.collections if isinstance(c, PathCollection)],
             "bars": [float(p.get_height()) for p in ax.patches if isinstance(p, Rectangle)]}
            for ax in fig.axes if ax.get_label() != "<colorbar>"]


def save(fig, path: pathlib.Path) -> pathlib.Path:
    """The figure as a PNG at path, and the numbers it shows beside it (path.json: `plotted`)."""
    import matplotlib.pyplot as plt

    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    path.with_suffix(".json").write_text(json.dumps(plotted(fig)))
    plt.close(fig)
    return path


def output_path(out, where: pathlib.Path, name: str) -> pathlib.Path:
    """--out if given, else <where>/analysis/<name>."""
    return pathlib.Path(out) if out else pathlib.Path(where) / "analysis" / name


def condition(run: Run) -> str:
    """A run's overrides without its seed (and Hydra's own): what a sweep varied besides the seed."""
    overrides = json.loads(run.metadata.get("farsa.overrides", {}).get("json", "[]"))
    kept = [o.lstrip("+") for o in overrides if not o.lstrip("+~").startswith(("seed=", "hydra.", "robot=", "task="))]
    return " ".join(kept) or "default"


def headline(run: Run) -> str:
    """The post-evaluation key of the run's task's main figure."""
    from .. import registry

    return registry.lookup("task", run.config.task.name).headline


def load_runs(paths) -> tuple[list[Run], pathlib.Path]:
    """Runs from run dirs and sweep dirs (every job of a sweep), and where outputs go by default."""
    runs = []
    for path in map(pathlib.Path, paths):
        if log_parts(path):
            runs.append(open_run(path))
        elif path.is_dir():
            runs.extend(open_sweep(path).runs.values())
        else:
            raise FarsaError(f"{path} is neither a run dir (with run.mcap) nor a sweep dir")
    if not runs:
        raise FarsaError("no runs given")
    return runs, pathlib.Path(paths[0])
