"""Reading a run back: its config, its generations and its best genomes."""

from __future__ import annotations

import json
import pathlib

import numpy as np
from mcap.reader import NonSeekingReader, make_reader
from omegaconf import DictConfig, OmegaConf

from .errors import FarsaError


class RunRecord:
    def __init__(self, run_dir):
        self.dir = pathlib.Path(run_dir)
        self.path = self.dir / "run.mcap"
        if not self.path.is_file():
            raise FarsaError(f"no run log at {self.path}; point test.run at a run dir made by `python -m farsa`")
        self.metadata: dict[str, dict] = {}
        self.messages: dict[str, list[dict]] = {}
        with open(self.path, "rb") as stream:
            try:
                self._read(make_reader(stream))
            except Exception:
                # a killed run has no summary: read what was flushed, record by record
                stream.seek(0)
                self.metadata, self.messages = {}, {}
                self._read(NonSeekingReader(stream), tolerate_tear=True)

    def _read(self, reader, tolerate_tear: bool = False) -> None:
        try:
            for record in reader.iter_metadata():
                self.metadata[record.name] = dict(record.metadata)
        except Exception:
            if not tolerate_tear:
                raise
        if tolerate_tear:
            return self._read_linear(reader)
        for _, channel, message in reader.iter_messages():
            self.messages.setdefault(channel.topic, []).append(json.loads(message.data))

    def _read_linear(self, reader) -> None:
        from mcap.records import Channel, Message, Metadata

        channels = {}
        try:
            for record in reader.iter_records():
                if isinstance(record, Channel):
                    channels[record.id] = record.topic
                elif isinstance(record, Message):
                    self.messages.setdefault(channels[record.channel_id], []).append(json.loads(record.data))
                elif isinstance(record, Metadata):
                    self.metadata[record.name] = dict(record.metadata)
        except Exception:  # the torn tail: keep everything before it
            pass

    @property
    def config(self) -> DictConfig:
        if "farsa.config" not in self.metadata:
            raise FarsaError(f"{self.path} holds no farsa.config metadata; is it a farsa run log?")
        return OmegaConf.create(self.metadata["farsa.config"]["yaml"])

    @property
    def generations(self) -> list[dict]:
        return self.messages.get("/farsa/generation", [])

    def best_genome(self, generation: int | None = None) -> np.ndarray:
        best = self.messages.get("/farsa/best", [])
        if not best:
            raise FarsaError(f"{self.path} has no best individual yet (no generation finished)")
        chosen = best[-1] if generation is None else next((b for b in best if b["generation"] == generation), None)
        if chosen is None:
            raise FarsaError(f"{self.path} has no generation {generation}; it has 0..{best[-1]['generation']}")
        return np.array(chosen["genome"], dtype=float)

    @property
    def post_evaluation(self) -> dict | None:
        found = self.messages.get("/farsa/post_evaluation", [])
        return found[-1] if found else None
