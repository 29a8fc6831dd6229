"""Evaluations spread over Ray actors: one run, many machines (pip install -e ".[cluster]").

Each actor compiles the experiment once, from the run's resolved config (with the local
evaluator and engine.threads = cpus_per_worker), and evaluates slices of the batch: a
slice of the individuals, or of the trials when there are fewer individuals than workers
(a post-evaluation). The driver gathers them in order. A simulation's result depends only
on its genome and trial, so the gathered batch is bit-identical to evaluator=local.

A worker that dies mid-generation (killed, node lost) costs only time: Ray restarts the
actor (`restarts`) and its slice is sent again to the next worker, up to `retries` times,
with a warning in the run's log. When no worker is left, the run stops with one line at
its last checkpoint (a generation is checkpointed only once it is whole).

Ray's control plane is not for open networks. farsa's own Ray (address null) listens on
127.0.0.1 only (Ray's single-machine mode) with Ray's token authentication on; a cluster
given by `address` is the user's, and must sit on a private network (docs: guides/scaling-out.md).
"""

from __future__ import annotations

import dataclasses
import logging
import os
from typing import Optional

import numpy as np
from omegaconf import OmegaConf

from farsa.errors import FarsaError
from farsa.interfaces import Evaluation, Evaluator, EvaluatorConfig
from farsa.registry import register
from farsa.ranges import ranged

log = logging.getLogger("farsa")


@dataclasses.dataclass
class RayEvaluatorConfig(EvaluatorConfig):
    name: str = "ray"
    address: Optional[str] = None  # null: start a Ray of our own on this machine; auto or host:port: join that cluster
    workers: int = ranged(2, ge=1, le=4096)  # actors, each compiling the experiment once
    cpus_per_worker: int = ranged(1, ge=1, le=1024)  # Ray CPUs per actor, and its engine.threads
    restarts: int = ranged(3, ge=0, le=1000)  # times Ray restarts a dead actor (max_restarts)
    retries: int = ranged(3, ge=0, le=1000)  # times one slice is sent again after its worker died


def _ray(own: bool = False):
    """The ray module; own: for a Ray of farsa's own, on 127.0.0.1 only and with token auth."""
    if own:
        # Ray's single-machine mode (its default on macOS) keeps every server on the loopback
        # address; it is read when ray is first imported
        os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
        os.environ.setdefault("RAY_AUTH_MODE", "token")
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    try:
        import ray
    except ImportError:
        raise FarsaError('evaluator=ray needs Ray: pip install -e ".[cluster]"') from None
    return ray


class _Worker:
    """One Ray actor: the experiment compiled once, evaluating slices in this process."""

    def __init__(self, config_yaml: str, threads: int):
        from farsa.experiment import Experiment

        cfg = OmegaConf.create(config_yaml)
        cfg.evaluator = {"name": "local"}
        if "threads" in cfg.engine:
            cfg.engine.threads = threads
        self.experiment = Experiment(cfg)

    def evaluate(self, params, trials, curriculum):
        return self.experiment.evaluate_here(params, trials, curriculum)

    def pid(self) -> int:
        return os.getpid()


CONNECT_TIMEOUT_S = 5.0


# Ray >= 2.61 starts a cluster with token authentication: the token first, on every node
START_ONE = ("start one with `ray get-auth-token --generate` and `ray start --head` (docs: tutorials/cluster.md), "
             "or give evaluator.address=null for a local one")


def _check_reachable(address: str) -> None:
    """A cluster's host:port must answer within seconds: Ray's own client waits for minutes on a dead one."""
    import socket

    host, _, port = address.removeprefix("ray://").rpartition(":")
    if not host or not port.isdigit():
        raise FarsaError(f"evaluator.address={address} is not host:port (or ray://host:port, auto, or null for a local Ray)")
    try:
        socket.create_connection((host, int(port)), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as err:
        raise FarsaError(f"evaluator.address={address}: no Ray cluster answers there ({err.strerror or err}); "
                         + START_ONE) from None


def split(individuals: int, trials: int, workers: int) -> tuple[int, list[tuple[int, int]]]:
    """(axis, [(start, stop), ...]): slices of the individuals (axis 0), or of the trials
    (axis 1) when there are fewer individuals than workers; no slice is empty."""
    axis, count = (0, individuals) if individuals >= workers or trials == 1 else (1, trials)
    edges = np.linspace(0, count, min(workers, count) + 1).round().astype(int)
    return axis, [(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:])]


def gather(axis: int, parts: list[Evaluation]) -> Evaluation:
    """The slices' results as one batch's, in order; fitness summed as Rollout sums it."""
    per_trial = np.concatenate([p.per_trial for p in parts], axis=axis)
    details = {k: np.concatenate([p.details[k] for p in parts], axis=axis) for k in parts[0].details}
    return Evaluation(per_trial.sum(axis=1), per_trial, details, sum(int(p.steps_run) for p in parts))


@register("evaluator", "ray")
class RayEvaluator(Evaluator):
    Config = RayEvaluatorConfig

    def __init__(self, cfg):
        super().__init__(cfg)
        self.actors, self.pids, self.started_ray = [], [], False
        self.failures = 0  # worker deaths survived, over the evaluator's life
        if cfg.address not in (None, "auto", "local"):
            _check_reachable(cfg.address)

    def start(self, config_yaml: str, here) -> None:
        """Start the workers, each compiling the experiment from `config_yaml`, once."""
        if self.actors:
            return
        ray = _ray(own=self.cfg.address is None)
        if not ray.is_initialized():
            try:
                ray.init(address="local" if self.cfg.address is None else self.cfg.address,
                         num_cpus=self.cfg.workers * self.cfg.cpus_per_worker if self.cfg.address is None else None,
                         include_dashboard=False, configure_logging=False, log_to_driver=False)
            except ConnectionError as err:
                raise FarsaError(f"evaluator.address={self.cfg.address}: no Ray cluster answers there ({err}); "
                                 + START_ONE) from None
            self.started_ray = True
        remote = ray.remote(num_cpus=self.cfg.cpus_per_worker, max_restarts=self.cfg.restarts)(_Worker)
        self.actors = [remote.remote(config_yaml, self.cfg.cpus_per_worker) for _ in range(self.cfg.workers)]
        try:  # each compiles the experiment now, so that a broken worker shows before the first generation
            self.pids = ray.get([actor.pid.remote() for actor in self.actors])
        except ray.exceptions.RayError as err:
            self.close()
            raise FarsaError(f"evaluator=ray: the workers could not compile the experiment: {_cause(err)}") from None
        log.info("evaluator=ray: %d workers (pids %s) on %s", len(self.pids), ", ".join(map(str, self.pids)),
                 "a local Ray" if self.cfg.address is None else self.cfg.address)

    def evaluate(self, params, trials, curriculum):  # Experiment.evaluate has called start
        ray = _ray()
        axis, slices = split(len(params), len(next(iter(trials.values()))), len(self.actors))

        def submit(index: int, worker: int):
            a, b = slices[index]
            part = (params[a:b], trials) if axis == 0 else (params, {k: v[a:b] for k, v in trials.items()})
            return self.actors[worker].evaluate.remote(*part, curriculum)

        pending = {submit(i, i): (i, i, 0) for i in range(len(slices))}  # ref: (slice, worker, tries)
        parts = [None] * len(slices)
        while pending:
            (ref,), _ = ray.wait(list(pending), num_returns=1)
            index, worker, tries = pending.pop(ref)
            try:
                parts[index] = ray.get(ref)
            except ray.exceptions.RayTaskError as err:  # the evaluation itself failed: that is the error
                raise _cause(err) from None
            except ray.exceptions.RayError as err:  # the worker died or is unreachable
                self.failures += 1
                if tries >= self.cfg.retries:
                    raise FarsaError(f"evaluator=ray: no worker left to evaluate slice {index} after {tries + 1} tries "
                                     f"({type(err).__name__}); the run's last checkpoint stands: bring the workers back "
                                     "and resume with resume=true") from None
                other = (worker + 1) % len(self.actors)
                log.warning("evaluator=ray: worker %d died evaluating slice %d (%s); evaluating it again on worker %d",
                            worker, index, type(err).__name__, other)
                pending[submit(index, other)] = (index, other, tries + 1)
        return gather(axis, parts)

    def close(self) -> None:
        if not self.actors and not self.started_ray:
            return
        ray = _ray()
        for actor in self.actors:
            ray.kill(actor, no_restart=True)
        self.actors = []
        if self.started_ray:
            ray.shutdown()
            self.started_ray = False

    def describe(self) -> dict:
        return {"name": self.name, "address": self.cfg.address, "workers": self.cfg.workers,
                "cpus_per_worker": self.cfg.cpus_per_worker}


def _cause(err) -> Exception:
    """The exception raised inside the worker, where Ray carries one."""
    cause = getattr(err, "cause", None)
    return cause if isinstance(cause, Exception) else err
