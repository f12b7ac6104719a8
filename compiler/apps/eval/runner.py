"""Running a sweep's episodes on Ray: one Ray task per episode.

Local by default: ``ray.init()`` starts Ray on this machine with one CPU per
worker (``--workers``, default every core), no dashboard, on 127.0.0.1 only,
workers at normal priority.
With ``--address`` it joins a running cluster (``ray.init(address=…)``) and
uses its CPUs.  The driver keeps one task per CPU running and one more per CPU
queued in Ray, so a worker never waits for the driver; a task's time-out
counts from when it got its CPU.

Failures of the machinery, not of the robot, are retried once: a task that
runs past its time-out is cancelled (``ray.cancel(force=True)`` ends its
worker) and submitted again; a task whose worker died (a crash in a native
library, the out-of-memory killer, a lost node) likewise.  The second failure
is recorded as an ``error`` episode, so the sweep always finishes and no
episode is lost.  An episode that raises inside the world is an ``error``
record straight away (it would raise again).
"""

from __future__ import annotations

import logging
import os
import time
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from .episodes import Compiled, Episode, run_episode

Execute = Callable[[Episode, Compiled], dict[str, Any]]
RETRIES = 1
"""How often an episode whose task timed out or whose worker died is tried again."""
QUEUED_PER_CPU = 1
"""Tasks queued in Ray beyond one per CPU: a worker that finishes starts the next at once,
without waiting for the driver to write the record and submit again."""


@dataclass(slots=True)
class RaySession:
    """A Ray connection for one sweep; :meth:`close` shuts down only what it started."""

    capacity: int
    """Episodes run at once: the workers (local) or the cluster's CPUs (capped by --workers)."""
    started: bool
    cpus: int = 0
    """The CPUs Ray has: when the sweep may use them all, tasks can wait in Ray's queue."""

    @property
    def queued(self) -> int:
        """Tasks to keep waiting in Ray's queue (none when Ray could run them beyond capacity)."""
        return self.capacity * QUEUED_PER_CPU if self.capacity >= self.cpus else 0

    def close(self) -> None:
        """Shut Ray down if this session started it."""
        if self.started:
            import ray

            ray.shutdown()


def start_ray(address: str | None = None, workers: int | None = None) -> RaySession:
    """Connect to Ray: a new local instance, a cluster at ``address``, or the one already up."""
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")  # no usage report leaves the machine
    if not address:
        # a one-machine Ray, as on macOS: every process binds and talks on 127.0.0.1 only
        # (otherwise Ray picks the address other machines would reach); read on import
        os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
        # episodes at the priority of `skillc run`: at Ray's default (nice 15) a sweep
        # yields to every other process and is slower than the loop it replaces
        os.environ.setdefault("RAY_worker_niceness", "0")
    import ray

    started = False
    if not address and not ray.is_initialized():
        _loopback_only(ray)
    if not ray.is_initialized():
        quiet: dict[str, Any] = {"log_to_driver": False, "logging_level": logging.WARNING,
                                 "configure_logging": True}
        if address:
            ray.init(address=address, **quiet)
        else:
            ray.init(num_cpus=workers or os.cpu_count() or 1, include_dashboard=False,
                     **quiet)
        started = True
    cpus = int(ray.cluster_resources().get("CPU", 1)) or 1
    return RaySession(min(cpus, workers) if workers else cpus, started, cpus)


def _loopback_only(ray: Any) -> None:
    """Keep a local Ray on 127.0.0.1 even when Ray was imported before the variable was set."""
    constants = getattr(getattr(ray, "_private", None), "ray_constants", None)
    if os.environ.get("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER") == "0" and constants is not None:
        constants.ENABLE_RAY_CLUSTER = False  # what the variable sets when read on import


def _error_record(episode: Episode, reasons: list[str], wall: float) -> dict[str, Any]:
    record = episode.labels()
    record.update(status="error", result=None, success=False, goal_report=[], ticks=None,
                  sim_time=None, messages=reasons, wall_time=round(wall, 6), worker=None,
                  attempts=len(reasons),
                  failure=f"{reasons[-1]} (tried {len(reasons)} times)")
    return record


@dataclass(slots=True)
class _Attempt:
    episode: Episode
    reasons: list[str]
    """Why the earlier attempts of this episode failed."""
    submitted: float
    started: float | None = None
    """When it got a CPU (estimated: at submission, or when an earlier task freed one)."""


def run_episodes(
    episodes: Iterable[Episode],
    compiled: dict[str, Compiled],
    on_record: Callable[[dict[str, Any]], None],
    *,
    capacity: int,
    timeout: float,
    queued: int = 0,
    execute: Execute = run_episode,
) -> None:
    """Run ``episodes`` as Ray tasks, calling ``on_record`` with each record as it finishes.

    ``compiled`` maps a program hash to its compiled program (shipped to the
    cluster once).  ``capacity`` tasks run at once and ``queued`` more wait in
    Ray's queue (only when Ray has no more than ``capacity`` CPUs: it would run
    them too, :attr:`RaySession.queued`); a task's time-out counts from when it
    got a CPU.  Needs Ray started (:func:`start_ray`).
    """
    import ray
    from ray.exceptions import GetTimeoutError, RayError

    task = ray.remote(num_cpus=1, max_retries=0)(execute)  # retries are ours: counted, recorded
    shipped = {h: ray.put(c) for h, c in compiled.items()}
    pending: deque[tuple[Episode, list[str]]] = deque((e, []) for e in episodes)
    inflight: dict[Any, _Attempt] = {}  # in submission order: the queued ones start in turn
    poll = min(1.0, max(0.05, timeout / 10))

    def submit() -> None:
        while pending and len(inflight) < capacity + queued:
            episode, reasons = pending.popleft()
            ref = task.remote(episode, shipped[episode.program_hash])
            inflight[ref] = _Attempt(episode, reasons, time.monotonic())
        now = time.monotonic()
        running = sum(1 for a in inflight.values() if a.started is not None)
        for attempt in inflight.values():
            if running >= capacity:
                break
            if attempt.started is None:
                attempt.started = now
                running += 1

    def failed(attempt: _Attempt, reason: str) -> dict[str, Any] | None:
        reasons = [*attempt.reasons, reason]
        if len(reasons) <= RETRIES:
            pending.appendleft((attempt.episode, reasons))
            return None
        return _error_record(attempt.episode, reasons, time.monotonic() - attempt.submitted)

    try:
        while pending or inflight:
            submit()
            ready, _ = ray.wait(list(inflight), num_returns=1, timeout=poll)
            if ready:
                rest = [r for r in inflight if r not in ready]
                more, _ = ray.wait(rest, num_returns=len(rest), timeout=0) if rest else ([], [])
                ready = [*ready, *more]
            records = []
            try:
                values: list[Any] = ray.get(ready, timeout=timeout)  # one call for all: cheaper
            except (RayError, GetTimeoutError):
                values = [None] * len(ready)  # one of them failed: fetch them one by one
            for ref, value in zip(ready, values, strict=True):
                attempt = inflight.pop(ref)
                try:
                    record = value if value is not None else ray.get(ref, timeout=timeout)
                except (RayError, GetTimeoutError) as exc:
                    records.append(failed(attempt, _reason(exc)))
                    continue
                record["attempts"] = len(attempt.reasons) + 1
                if attempt.reasons:
                    record["retried_after"] = attempt.reasons
                records.append(record)
            now = time.monotonic()
            for ref, attempt in list(inflight.items()):
                if attempt.started is not None and now - attempt.started > timeout:
                    del inflight[ref]
                    ray.cancel(ref, force=True)  # ends the worker: a hung episode holds nothing
                    records.append(failed(attempt, f"timed out after {timeout:g} s"))
            submit()  # before writing: the workers go on while the records are made durable
            for done in records:
                if done is not None:
                    on_record(done)
    finally:
        for ref in inflight:  # interrupted: nothing keeps running for a sweep that is gone
            ray.cancel(ref, force=True)


def _reason(exc: BaseException) -> str:
    """One line saying why a task did not return a record."""
    from ray.exceptions import RayTaskError, TaskCancelledError, WorkerCrashedError

    if isinstance(exc, WorkerCrashedError):
        return "the worker died while running the episode"
    if isinstance(exc, TaskCancelledError):
        return "the task was cancelled"
    if isinstance(exc, RayTaskError):
        cause = exc.cause if getattr(exc, "cause", None) is not None else exc
        return f"the episode raised {type(cause).__name__}: {cause}".splitlines()[0]
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0] if text else ''}".rstrip(": ")
