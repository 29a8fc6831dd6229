"""TensorBoard: the run's curves as event files in <run dir>/tensorboard (tensorboardX writes
them), one scalar per number of the generation record and of the post-evaluation. A sweep's
jobs each have their own: `tensorboard --logdir SWEEP` shows one curve per job. A resumed run
writes a new event file from its first generation on, purging what the old one holds after it."""

from __future__ import annotations

import dataclasses
import pathlib
from typing import Optional

from farsa.interfaces import Logger, LoggerConfig
from farsa.registry import register

from ._tracker import tracker_module


@dataclasses.dataclass
class TensorBoardConfig(LoggerConfig):
    name: str = "tensorboard"
    dir: Optional[str] = None  # where the event files go; null: <run dir>/tensorboard


@register("logger", "tensorboard")
class TensorBoard(Logger):
    Config = TensorBoardConfig

    def start(self, run_dir, run_name: str, config: dict, resumed: bool) -> None:
        self.writer, self.first = None, True
        self.where = pathlib.Path(self.cfg.dir) if self.cfg.dir else pathlib.Path(run_dir) / "tensorboard"
        self.tensorboardx = tracker_module("tensorboardX", "tensorboardX")
        self.run_name = run_name

    def _writer(self, step: int):
        if self.writer is None:  # at the first record: a resumed run purges the old file's steps from here on
            self.writer = self.tensorboardx.SummaryWriter(logdir=str(self.where), purge_step=step, flush_secs=5)
            self.writer.add_text("run", self.run_name, step)
        return self.writer

    def generation(self, step: int, values: dict[str, float]) -> None:
        writer = self._writer(step)
        for key, value in values.items():
            writer.add_scalar(f"generation/{key}", value, step)
        writer.flush()

    def post_evaluation(self, step: int, values: dict[str, float]) -> None:
        writer = self._writer(step)
        for key, value in values.items():
            writer.add_scalar(f"post_evaluation/{key}", value, step)
        writer.flush()

    def close(self) -> None:
        if self.writer is not None:
            self.writer.close()
