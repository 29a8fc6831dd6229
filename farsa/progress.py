"""One progress line per generation: fitness, throughput and time left."""

from __future__ import annotations

import logging
import time

log = logging.getLogger("farsa")


def duration(seconds: float) -> str:
    seconds = int(max(seconds, 0))
    hours, rest = divmod(seconds, 3600)
    minutes, secs = divmod(rest, 60)
    return f"{hours}h{minutes:02d}m" if hours else f"{minutes}m{secs:02d}s"


class Progress:
    def __init__(self, total: int, start: int = 0):
        self.total, self.start = total, start
        self.started = time.perf_counter()
        self.evaluations = 0

    def update(self, generation: int, best: float, mean: float, evaluations: int, extra: str = "") -> None:
        self.evaluations += evaluations
        elapsed = time.perf_counter() - self.started
        done = generation + 1 - self.start
        eta = elapsed / done * (self.total - generation - 1)
        log.info(
            "gen %d/%d  best %.3f  mean %.3f  %.1f eval/s  elapsed %s  ETA %s%s",
            generation + 1, self.total, best, mean, self.evaluations / max(elapsed, 1e-9),
            duration(elapsed), duration(eta), f"  {extra}" if extra else "",
        )
