"""Reading a run back: its config, its generations, its best genomes and its replays.

A run's log is run.mcap, plus run.part01.mcap, ... for each resume, read in order. A
file torn by a kill (no summary, a partial last record) is read record by record up to
the tear.
"""

from __future__ import annotations

import json
import pathlib
import struct

import numpy as np
from omegaconf import DictConfig, OmegaConf

from .errors import FarsaError


def log_parts(run_dir: pathlib.Path) -> list[pathlib.Path]:
    """run.mcap then run.part01.mcap, run.part02.mcap, ...: one per start of the run."""
    return [p for p in [run_dir / "run.mcap"] + sorted(run_dir.glob("run.part[0-9][0-9].mcap")) if p.is_file()]


def read_records(path: pathlib.Path):
    """Every record of an MCAP file in order; a torn tail ends the sequence, silently."""
    from mcap.exceptions import McapError
    from mcap.stream_reader import StreamReader

    with open(path, "rb") as stream:
        try:
            yield from StreamReader(stream, validate_crcs=True).records
        except (McapError, EOFError, ValueError, struct.error):
            return  # a kill cut the last record short: everything before it is good


class RunRecord:
    def __init__(self, run_dir):
        self.dir = pathlib.Path(run_dir)
        self.parts = log_parts(self.dir)
        if not self.parts:
            raise FarsaError(f"no run log at {self.dir / 'run.mcap'}; point test.run at a run dir made by `python -m farsa`")
        self.path = self.parts[0]
        self.metadata: dict[str, dict] = {}
        self.messages: dict[str, list[dict]] = {}
        self.torn: list[pathlib.Path] = []
        self.first_log_ns: int | None = None
        for part in self.parts:
            self._read(part)

    def _read(self, path: pathlib.Path) -> None:
        from mcap.records import Channel, DataEnd, Footer, Message, Metadata

        channels, complete = {}, False
        for record in read_records(path):
            if isinstance(record, Channel):
                channels[record.id] = record.topic
            elif isinstance(record, Message):
                self.messages.setdefault(channels[record.channel_id], []).append(json.loads(record.data))
                if self.first_log_ns is None:
                    self.first_log_ns = record.log_time
            elif isinstance(record, Metadata):
                self.metadata.setdefault(record.name, dict(record.metadata))
            elif isinstance(record, (DataEnd, Footer)):
                complete = True
        if not complete:
            self.torn.append(path)

    @property
    def config(self) -> DictConfig:
        if "farsa.config" not in self.metadata:
            raise FarsaError(f"{self.path} holds no farsa.config metadata; is it a farsa run log?")
        return OmegaConf.create(self.metadata["farsa.config"]["yaml"])

    def _by_generation(self, topic: str) -> list[dict]:
        # a resume redoes the generation a kill interrupted: keep its last record
        latest = {m["generation"]: m for m in self.messages.get(topic, [])}
        return [latest[g] for g in sorted(latest)]

    @property
    def generations(self):
        """A pandas DataFrame: one row per generation, a column per /farsa/generation field."""
        import pandas as pd

        return pd.DataFrame.from_records(self._by_generation("/farsa/generation"))

    @property
    def generation_stats(self) -> list[dict]:
        """The /farsa/generation records as written, one per generation."""
        return self._by_generation("/farsa/generation")

    @property
    def best(self) -> list[dict]:
        """The /farsa/best records, one per generation: genome, fitness, champion's trials."""
        return self._by_generation("/farsa/best")

    @property
    def fronts(self) -> list[dict]:
        """The /farsa/front records of a multi-objective run, one per generation: objectives, front."""
        return self._by_generation("/farsa/front")

    @property
    def archives(self) -> list[dict]:
        """The /farsa/archive records of a quality-diversity run, one per generation: the filled
        cells' fitness and descriptors, with the descriptors' names and bounds."""
        return self._by_generation("/farsa/archive")

    @property
    def archive(self) -> dict | None:
        """The last generation's archive, or None for a run that keeps none."""
        found = self.archives
        return found[-1] if found else None

    @property
    def behaviours(self) -> list[dict]:
        """The /farsa/behaviours records (log.behaviours=true), one per generation: every individual's
        fitness and descriptors, with the descriptors' names and bounds."""
        return self._by_generation("/farsa/behaviours")

    @property
    def start_ns(self) -> int:
        """When the run first started (ns since the epoch): the zero of its replays' clocks."""
        start = self.metadata.get("farsa.run", {}).get("start_ns")
        return int(start) if start else int(self.first_log_ns or 0)

    @property
    def replays(self) -> list[pathlib.Path]:
        """The run's replay logs (replays/gen*_trial*.mcap), oldest generation first."""
        return sorted((self.dir / "replays").glob("gen*_trial*.mcap"))

    def best_genome(self, generation: int | None = None) -> np.ndarray:
        best = self.best
        if not best:
            raise FarsaError(f"{self.path} has no best individual yet (no generation finished)")
        chosen = best[-1] if generation is None else next((b for b in best if b["generation"] == generation), None)
        if chosen is None:
            raise FarsaError(f"{self.path} has no generation {generation}; it has 0..{best[-1]['generation']}")
        return np.array(chosen["genome"], dtype=float)

    @property
    def post_evaluations(self) -> list[dict]:
        """Every /farsa/post_evaluation, oldest first: a run continued in chunks has one per chunk."""
        return list(self.messages.get("/farsa/post_evaluation", []))

    @property
    def post_evaluation(self) -> dict | None:
        found = self.messages.get("/farsa/post_evaluation", [])
        return found[-1] if found else None
