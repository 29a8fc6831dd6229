"""What the analysis scripts share: where outputs go, figures, and runs grouped by condition."""

from __future__ import annotations

import json
import pathlib

from ..errors import FarsaError
from ..runread import log_parts
from . import Run, open_run, open_sweep


def figure(rows: int = 1, cols: int = 1, size=(7.0, 4.5)):
    import matplotlib

    matplotlib.use("Agg")  # files only: no display needed
    import matplotlib.pyplot as plt

    return plt.subplots(rows, cols, figsize=size, squeeze=False)


def save(fig, path: pathlib.Path) -> pathlib.Path:
    import matplotlib.pyplot as plt

    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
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
