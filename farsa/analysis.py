"""Reading runs for analysis scripts: `farsa.analysis.open_run(run_dir)`.

Reads run.mcap and every run.partNN.mcap of resumed runs, in order, and torn files (a
killed run) up to their last flushed generation.
"""

from __future__ import annotations

from .runread import RunRecord


def open_run(run_dir) -> RunRecord:
    """The run in run_dir: .config, .generations, .best_genome(), .post_evaluation, .torn."""
    return RunRecord(run_dir)
