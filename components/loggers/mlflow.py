"""MLflow: the run's curves as an MLflow run, in a local file store by default (<run
dir>/mlruns; `mlflow ui --backend-store-uri <run dir>/mlruns`), or on the tracking server a
tracking_uri names. The run's config goes in as its parameters; a resumed run continues the
same MLflow run (its id is kept in <run dir>/mlflow_run_id)."""

from __future__ import annotations

import dataclasses
import os
import pathlib
import time
from typing import Optional

from farsa.interfaces import Logger, LoggerConfig
from farsa.registry import register

from ._tracker import flat, run_id, tracker_module


@dataclasses.dataclass
class MlflowConfig(LoggerConfig):
    name: str = "mlflow"
    tracking_uri: Optional[str] = None  # null: a file store in <run dir>/mlruns
    experiment: str = "farsa"


@register("logger", "mlflow")
class Mlflow(Logger):
    Config = MlflowConfig

    def start(self, run_dir, run_name: str, config: dict, resumed: bool) -> None:
        if not self.cfg.tracking_uri:  # MLflow 3 keeps the file store for those who ask for it
            os.environ.setdefault("MLFLOW_ALLOW_FILE_STORE", "true")
        uri = self.cfg.tracking_uri or (pathlib.Path(run_dir).resolve() / "mlruns").as_uri()
        tracking = tracker_module("mlflow.tracking", "mlflow-skinny")
        self.entities = entities = tracker_module("mlflow.entities", "mlflow-skinny")
        self.client = client = tracking.MlflowClient(tracking_uri=uri)
        found = client.get_experiment_by_name(self.cfg.experiment)
        experiment = found.experiment_id if found else client.create_experiment(self.cfg.experiment)

        def new_run() -> str:
            made = client.create_run(experiment, run_name=run_name)
            params = flat(config)
            for start in range(0, len(params), 100):  # MLflow takes at most 100 parameters a batch
                client.log_batch(made.info.run_id, params=[entities.Param(k, str(v)[:500])
                                                           for k, v in list(params.items())[start:start + 100]])
            return made.info.run_id

        self.run_id = run_id(run_dir, "mlflow", resumed, new_run)
        if resumed:
            client.update_run(self.run_id, status="RUNNING")

    def _log(self, prefix: str, step: int, values: dict[str, float]) -> None:
        now = int(time.time() * 1000)
        self.client.log_batch(self.run_id, metrics=[self.entities.Metric(f"{prefix}/{k}", v, now, step) for k, v in values.items()])

    def generation(self, step: int, values: dict[str, float]) -> None:
        self._log("generation", step, values)

    def post_evaluation(self, step: int, values: dict[str, float]) -> None:
        self._log("post_evaluation", step, values)

    def close(self) -> None:
        self.client.set_terminated(self.run_id)
