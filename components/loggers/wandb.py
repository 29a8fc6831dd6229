"""Weights & Biases: the run's curves as a W&B run, offline by default (its files in <run
dir>/wandb, read with `wandb leet`, uploaded only by `wandb sync`); it calls the network only
where mode=online is configured. The run's config goes in as the W&B run's config; a resumed
run continues the same W&B run (its id is kept in <run dir>/wandb_run_id)."""

from __future__ import annotations

import dataclasses
import pathlib
from typing import Optional

from farsa.errors import FarsaError
from farsa.interfaces import Logger, LoggerConfig
from farsa.registry import register

from ._tracker import flat, run_id, tracker_module

MODES = ("offline", "online", "disabled")


@dataclasses.dataclass
class WandbConfig(LoggerConfig):
    name: str = "wandb"
    mode: str = "offline"  # offline (no network: files to sync later) | online | disabled
    project: str = "farsa"
    entity: Optional[str] = None  # the W&B team or user (online only)
    dir: Optional[str] = None  # where its files go; null: the run dir


@register("logger", "wandb")
class Wandb(Logger):
    Config = WandbConfig

    @staticmethod
    def validate(cfg) -> None:
        if cfg.mode not in MODES:
            raise FarsaError(f"logger.mode={cfg.mode}: give one of {', '.join(MODES)}")

    def start(self, run_dir, run_name: str, config: dict, resumed: bool) -> None:
        wandb = tracker_module("wandb", "wandb")
        where = pathlib.Path(self.cfg.dir) if self.cfg.dir else pathlib.Path(run_dir)
        self.run = wandb.init(project=self.cfg.project, entity=self.cfg.entity, mode=self.cfg.mode, dir=str(where),
                              name=run_name, id=run_id(run_dir, "wandb", resumed), resume="allow", config=flat(config),
                              settings=wandb.Settings(silent=True, console="off", disable_git=True, save_code=False))

    def generation(self, step: int, values: dict[str, float]) -> None:
        self.run.log({f"generation/{k}": v for k, v in values.items()}, step=step)

    def post_evaluation(self, step: int, values: dict[str, float]) -> None:
        for key, value in values.items():
            self.run.summary[f"post_evaluation/{key}"] = value

    def close(self) -> None:
        self.run.finish()
