"""The run log: `<run dir>/run.mcap`, low-rate data as JSON messages.

- metadata `farsa.config` (the resolved YAML), `farsa.overrides`, `farsa.versions`, `farsa.run`
  (`start_ns`: when the run first started, the zero of its replays' clocks);
- attachment `model.xml`, the compiled world;
- `/farsa/generation`: one message per generation (fitness stats, curriculum state);
- `/farsa/best`: the best genome of each generation;
- `/farsa/front`: a multi-objective run's Pareto front per generation (its objectives' names and values);
- `/farsa/archive`: a quality-diversity run's archive per generation (each elite's fitness and descriptors);
- `/farsa/behaviours`: with log.behaviours=true, every individual's descriptors and fitness per generation;
- `/farsa/selection`: the end-of-run candidates' scores on one fixed set of trials (farsa/selection.py);
- `/farsa/post_evaluation`: post-evaluation results of the selected genome.

The log is flushed (chunk closed, file fsynced) after every generation, so a killed run
stays readable up to its last generation; finish() writes the index.
"""

from __future__ import annotations

import json
import logging
import os
import pathlib
import platform
import time
from importlib import metadata

from mcap.writer import CompressionType, Writer

TOPICS = {
    "/farsa/generation": {
        "type": "object",
        "required": ["generation", "best", "mean", "min", "std", "evaluations", "wall_s"],
        "properties": {
            "generation": {"type": "integer"},
            "best": {"type": "number"},
            "mean": {"type": "number"},
            "min": {"type": "number"},
            "std": {"type": "number"},
            "evaluations": {"type": "integer"},
            "wall_s": {"type": "number"},
        },
    },
    "/farsa/best": {
        "type": "object",
        "required": ["generation", "fitness", "genome"],
        "properties": {"genome": {"type": "array", "items": {"type": "number"}}},
    },
    "/farsa/front": {
        "type": "object",
        "required": ["generation", "objectives", "front"],
        "properties": {"objectives": {"type": "array", "items": {"type": "string"}},
                       "front": {"type": "array", "items": {"type": "array", "items": {"type": "number"}}}},
    },
    "/farsa/archive": {
        "type": "object",
        "required": ["generation", "names", "bounds", "cells", "fitness", "descriptors"],
        "properties": {"names": {"type": "array", "items": {"type": "string"}},
                       "fitness": {"type": "array", "items": {"type": "number"}},
                       "descriptors": {"type": "array", "items": {"type": "array", "items": {"type": "number"}}}},
    },
    "/farsa/behaviours": {
        "type": "object",
        "required": ["generation", "names", "bounds", "fitness", "descriptors"],
        "properties": {"fitness": {"type": "array", "items": {"type": "number"}},
                       "descriptors": {"type": "array", "items": {"type": "array", "items": {"type": "number"}}}},
    },
    "/farsa/selection": {
        "type": "object",
        "required": ["trials", "winner", "winner_source", "candidates"],
        "properties": {"candidates": {"type": "array", "items": {"type": "object", "required": ["source", "fitness"]}}},
    },
    "/farsa/post_evaluation": {"type": "object"},
}

PACKAGES = ("farsa", "mujoco", "dm-control", "hydra-core", "omegaconf", "numpy", "mcap", "icub-models", "cma", "pymoo", "ribs")


def versions() -> dict[str, str]:
    found = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            found[name] = "not installed"
    return found


class Mirror:
    """A logger component (logger=tensorboard | wandb | mlflow) fed what the run log writes: each
    generation's numbers and the post-evaluation's. The first failure is warned about once and
    ends the mirror; the run, and its run.mcap, go on."""

    def __init__(self, logger, run_dir, run_name: str, config: dict, resumed: bool):
        self.logger, self.name = logger, logger.name
        self._call("start", pathlib.Path(run_dir), run_name, config, resumed)

    def _call(self, method: str, *args) -> None:
        if self.logger is None:
            return
        try:
            getattr(self.logger, method)(*args)
        except Exception as err:  # noqa: BLE001 - a tracker's trouble is never the run's
            logging.getLogger("farsa").warning("logger=%s failed (%s: %s); the run goes on without it, its run.mcap "
                                               "keeps everything", self.name, type(err).__name__, str(err).splitlines()[0] if str(err) else "")
            self.logger = None

    def write(self, topic: str, payload: dict) -> None:
        numbers = {k: float(v) for k, v in payload.items()
                   if isinstance(v, (int, float)) and not isinstance(v, bool) and k != "generation"}
        if topic == "/farsa/generation":
            self._call("generation", int(payload["generation"]), numbers)
        elif topic == "/farsa/post_evaluation":
            self._call("post_evaluation", int(payload.get("generation", 0)), numbers)

    def close(self) -> None:
        self._call("close")


class RunLog:
    def __init__(self, path: pathlib.Path, config_yaml: str, overrides: list[str], model_xml: str | None = None,
                 run_start_ns: int | None = None, mirror: Mirror | None = None):
        self.path, self.mirror = pathlib.Path(path), mirror
        self.file = open(self.path, "xb")  # never overwrite an earlier run
        self.writer = Writer(self.file, compression=CompressionType.ZSTD)
        self.writer.start(profile="farsa", library=f"farsa {versions()['farsa']}")
        self.channels = {}
        for topic, schema in TOPICS.items():
            schema_id = self.writer.register_schema(
                name=topic.rsplit("/", 1)[-1], encoding="jsonschema", data=json.dumps(schema).encode()
            )
            self.channels[topic] = self.writer.register_channel(topic=topic, message_encoding="json", schema_id=schema_id)
        self.writer.add_metadata("farsa.config", {"yaml": config_yaml})
        self.writer.add_metadata("farsa.overrides", {"json": json.dumps(list(overrides))})
        self.writer.add_metadata("farsa.versions", versions())
        self.run_start_ns = int(run_start_ns or time.time_ns())
        self.writer.add_metadata("farsa.run", {"start_ns": str(self.run_start_ns)})
        if model_xml is not None:
            now = time.time_ns()
            self.writer.add_attachment(now, now, "model.xml", "application/xml", model_xml.encode())
        self.flush()

    def write(self, topic: str, payload: dict) -> None:
        now = time.time_ns()
        self.writer.add_message(self.channels[topic], log_time=now, data=json.dumps(payload).encode(), publish_time=now)
        if self.mirror is not None:
            self.mirror.write(topic, payload)

    def flush(self) -> None:
        self.writer.flush()
        os.fsync(self.file.fileno())

    def finish(self) -> None:
        if self.file.closed:
            return
        if self.mirror is not None:
            self.mirror.close()
        self.writer.finish()
        self.file.flush()
        os.fsync(self.file.fileno())
        self.file.close()
