"""Reading runs and sweeps for analysis: `open_run(run_dir)`, `open_sweep(multirun_dir)`.

Both read run.mcap and every run.partNN.mcap of resumed runs, in order, and torn files
(a killed run) up to their last flushed generation. The scripts over them are
`python -m farsa.analysis <command>` (see farsa/analysis/__main__.py).
"""

from __future__ import annotations

import pathlib

import yaml

from ..errors import FarsaError
from ..runread import RunRecord, log_parts
from ..runs.sweep_report import MARKER

Run = RunRecord


def open_run(run_dir) -> Run:
    """The run in run_dir: .config, .generations (DataFrame), .best_genome(g), .post_evaluation, .replays."""
    return Run(run_dir)


def _scalars(tree: dict, prefix: str) -> dict:
    """The numbers and strings of a nested dict, as flat prefixed columns (lists are left out)."""
    out = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            out |= _scalars(value, f"{prefix}{key}.")
        elif not isinstance(value, list):
            out[f"{prefix}{key}"] = value
    return out


class Sweep:
    """A Hydra multirun dir: one Run per job, and `.jobs`, a DataFrame of one row per job."""

    def __init__(self, multirun_dir):
        self.dir = pathlib.Path(multirun_dir)
        dirs = sorted((d for d in self.dir.iterdir() if d.is_dir() and (log_parts(d) or (d / MARKER).exists())),
                      key=lambda d: (not d.name.isdigit(), int(d.name) if d.name.isdigit() else 0, d.name)) \
            if self.dir.is_dir() else []
        if not dirs:
            raise FarsaError(f"no sweep jobs in {self.dir}: expected job dirs 0/, 1/, ... made by `python -m farsa -m ...`")
        self.job_dirs = dirs
        self.runs = {d.name: Run(d) for d in dirs if log_parts(d)}

    @staticmethod
    def overrides(job_dir: pathlib.Path, run: Run | None) -> dict:
        """The job's command-line overrides, key -> value (Hydra's record, else the run log's)."""
        hydra_file = job_dir / ".hydra" / "overrides.yaml"
        lines = yaml.safe_load(hydra_file.read_text()) if hydra_file.is_file() else None
        if lines is None and run is not None:
            import json

            lines = json.loads(run.metadata.get("farsa.overrides", {}).get("json", "[]"))
        parsed = {}
        for line in lines or []:
            key, _, value = str(line).lstrip("+~").partition("=")
            parsed[key] = yaml.safe_load(value) if value else None
        return parsed

    @property
    def jobs(self):
        import pandas as pd

        rows = []
        for job_dir in self.job_dirs:
            run = self.runs.get(job_dir.name)
            row = {"job": job_dir.name, "dir": str(job_dir)} | self.overrides(job_dir, run)
            if run is None:
                row["status"] = "failed"
                rows.append(row)
                continue
            generations = run.generations
            row["status"] = "failed" if (job_dir / MARKER).exists() else "torn" if run.torn else \
                "finished" if run.post_evaluation is not None else "running"
            row["generations"] = len(generations)
            row["best"] = float(generations["best"].iloc[-1]) if len(generations) else float("nan")
            row |= _scalars(run.post_evaluation or {}, "post.")
            rows.append(row)
        return pd.DataFrame.from_records(rows)

    def __len__(self) -> int:
        return len(self.job_dirs)


def open_sweep(multirun_dir) -> Sweep:
    """Every job of a multirun dir: .runs (job -> Run) and .jobs (DataFrame, overrides as columns)."""
    return Sweep(multirun_dir)
