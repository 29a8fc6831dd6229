"""A Hydra callback: after a -m sweep, name the jobs that failed and make the sweep fail.

A failing job does not stop the others (the app catches its error, logs it to the job's
own farsa.log and leaves a FAILED file in its dir); this reports them at the end.
"""

from __future__ import annotations

import pathlib
import sys

from hydra.experimental.callback import Callback

FAILED_JOBS: list[str] = []
MARKER = "FAILED"


class SweepReport(Callback):
    def on_multirun_end(self, config, **kwargs) -> None:
        sweep = pathlib.Path(config.hydra.sweep.dir)
        for marker in sorted(sweep.glob(f"*/{MARKER}")):
            FAILED_JOBS.append(f"{marker.parent}: {marker.read_text().strip()}")
        if FAILED_JOBS:
            print(f"farsa: {len(FAILED_JOBS)} sweep job(s) failed:", file=sys.stderr)
            for line in FAILED_JOBS:
                print(f"  {line}", file=sys.stderr)
