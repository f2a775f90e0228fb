"""The Dask side of a sweep: the client on a local cluster of worker processes (no dashboard) or
on a scheduler given by address (checked first, :mod:`.probe`), and the runner that keeps a
bounded window of cases in flight and yields their outcomes as they finish."""

# dask.distributed's Client, LocalCluster, as_completed and wait are not annotated

from __future__ import annotations

import contextlib
import itertools
import os
import time
from collections.abc import Iterator, Sequence
from typing import Any

from ..errors import InvalidInputError
from .cases import CaseOutcome, CaseTask, SweepJob, _reason, solve_case
from .probe import SCHEDULER_TIMEOUT, _parse_scheduler_address, _probe_scheduler, _scheduler_error

__all__ = ["TASK_RETRIES"]

#: Retries of a task that raised (a lost worker's tasks are re-run by the scheduler itself).
TASK_RETRIES = 2
#: The local cluster's settings.  Cases are short (see benchmarks/DESIGN_MEASUREMENTS.md) and
#: independent, so the scheduler sends each worker its share at once instead of queueing them
#: (worker-saturation), there is nothing to steal, and the statistical profiler and the monitors
#: would only take CPU from the cases on a small machine.
#:
#: No dashboard: distributed's scheduler opens its HTTP server whatever it is told (even with
#: ``dashboard_address=None`` it listens on port 8787, and a second cluster then warns that the
#: port is in use; dask/distributed#7207), and no option or config key stops it
#: (``distributed.dashboard.link`` only formats the link it prints).  So the cluster is given no
#: dashboard (``dashboard=False``: no Bokeh application), its HTTP servers no routes (they serve
#: nothing), and the scheduler's server an ephemeral port on the loopback interface
#: (``127.0.0.1:0``; ``":0"`` would listen on every interface), where it collides with nothing.
_LOCAL_CONFIG = {
    "distributed.scheduler.worker-saturation": float("inf"),
    "distributed.scheduler.work-stealing": False,
    "distributed.worker.profile.enabled": False,
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.scheduler.http.routes": [],
    "distributed.worker.http.routes": [],
}
#: The scheduler's HTTP server (which cannot be switched off): loopback, any free port.
_LOCAL_HTTP_ADDRESS = "127.0.0.1:0"


@contextlib.contextmanager
def _client(address: str | None, workers: int | None) -> Iterator[Any]:
    """A Dask client: on the scheduler at ``address``, or on a local cluster of ``workers``
    processes (default: one per core) started for the run and stopped after it."""
    if address is not None:
        client = _remote_client(address)
        try:
            yield client
        finally:
            with contextlib.suppress(Exception):
                client.close()
        return
    from distributed import Client

    cluster = _local_cluster(workers)
    client = Client(cluster)
    try:
        yield client
    finally:
        with contextlib.suppress(Exception):
            client.close()
        with contextlib.suppress(Exception):
            cluster.close()


def _local_cluster(workers: int | None) -> Any:
    """A LocalCluster of ``workers`` processes (default: one per core), one thread each, with
    :data:`_LOCAL_CONFIG`, started with SIGINT ignored so that the workers inherit it."""
    import logging
    import signal
    import threading

    import dask
    from distributed import LocalCluster

    n = workers if workers is not None else max(1, os.cpu_count() or 1)
    # the workers start with SIGINT ignored (inherited through exec), so that Ctrl-C at a
    # terminal, which signals the whole process group, stops only the client: it then
    # collects the cases in flight instead of losing them with their workers
    # Dask's own logs are silenced up to CRITICAL: what a case or a worker suffers is reported in the
    # sweep's rows (a failed row with its message, a lost worker's cases recomputed), and on Ctrl-C a
    # worker's heartbeat to the scheduler being shut down logged an ERROR with its traceback on the
    # command's stderr, breaking its one line
    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main_thread else None
    try:
        with dask.config.set(_LOCAL_CONFIG):
            return LocalCluster(
                n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None,
                worker_dashboard_address=None, silence_logs=logging.CRITICAL,
                scheduler_kwargs={"dashboard": False, "dashboard_address": _LOCAL_HTTP_ADDRESS},
            )  # fmt: skip
    finally:
        if main_thread:
            signal.signal(signal.SIGINT, previous)


def _remote_client(address: str) -> Any:
    """A client on the scheduler at ``address``, which is first checked by hand: within
    :data:`SCHEDULER_TIMEOUT` seconds in all, something must listen there and greet like a Dask
    server.  (distributed's own connect waits for more than its timeout when nothing listens,
    takes the first bytes of any other server for a message length, and so tries to allocate
    exabytes for an HTTP server's answer, and raises TypeError on tls:// without certificates.)"""
    from distributed import Client

    scheme, host, port = _parse_scheduler_address(address)
    context = _tls_context(address) if scheme == "tls" else None
    deadline = time.monotonic() + SCHEDULER_TIMEOUT
    _probe_scheduler(address, host, port, context, deadline)
    try:
        client = Client(address if "://" in address else f"tcp://{address.strip()}", timeout=SCHEDULER_TIMEOUT)
    except Exception as exc:  # it greeted like Dask, but is not a scheduler that takes clients (a worker)
        reason = f"it is a Dask server, but not a scheduler that takes clients: {_reason(exc)}"
        raise _scheduler_error(address, reason) from None
    try:
        kind = client.scheduler_info().get("type", "Scheduler")
    except Exception as exc:
        kind = f"unknown ({_reason(exc)})"
    if kind != "Scheduler":
        with contextlib.suppress(Exception):
            client.close()
        raise _scheduler_error(address, f"it is a Dask {kind}, not a scheduler")
    return client


def _tls_context(address: str) -> Any:
    """The client's SSL context from Dask's TLS settings, or InvalidInputError when none are configured."""
    from distributed.security import Security

    context = Security().get_connection_args("client").get("ssl_context")
    if context is None:
        raise InvalidInputError(
            "--scheduler", address,
            "a tcp://HOST:PORT address of a Dask scheduler; tls:// needs Dask's TLS settings "
            "(distributed.comm.tls.ca-file, .client.cert and .client.key), and none are configured",
        )  # fmt: skip
    return context


class _Runner:
    """The cases ``todo`` on the client, a bounded number in flight (each bound just before it is
    submitted, so a sweep of a million cases holds only its window), outcomes as they finish."""

    def __init__(self, client: Any, job: SweepJob, todo: Sequence[int], first: CaseTask, fingerprint: str) -> None:
        from distributed import as_completed

        self.client, self.job, self.first, self.fingerprint = client, job, first, fingerprint
        self.queue = iter(todo)
        self.pending: dict[str, tuple[int, Any]] = {}
        # results come with the completions, in batches: one future.result() per case would be
        # a round trip to the client's event loop each, most of the overhead of a short case
        # (see benchmarks/DESIGN_MEASUREMENTS.md)
        self.completed = as_completed(with_results=True, raise_errors=False)
        info = client.scheduler_info().get("workers", {})
        threads = sum(w.get("nthreads", 1) for w in info.values()) or 1
        # cases go out in chunks of one client.map each (a graph per case costs the client
        # more CPU), keeping about two chunks in flight
        self.chunk = max(16, 8 * threads)

    def outcomes(self) -> Iterator[CaseOutcome]:
        self._submit(2 * self.chunk)
        for batch in self.completed.batches():
            outcomes = [self._collect(future, result) for future, result in batch]
            if len(self.pending) < self.chunk:
                self._submit(self.chunk)
            yield from outcomes

    def drain(self, timeout: float = 20.0) -> Iterator[CaseOutcome]:
        """After an interrupt: submit nothing more, and collect the cases in flight that finish
        within ``timeout`` seconds (they are usually short), so that none is computed twice."""
        from distributed import wait

        futures = [future for _, future in self.pending.values()]
        with contextlib.suppress(Exception):  # a timeout or a dying cluster: keep what finished
            wait(futures, timeout=timeout)
        for future in futures:
            if future.key in self.pending and future.status == "finished":
                yield self._collect(future, future.result())

    def _submit(self, count: int) -> None:
        """Submit the next ``count`` cases, each with its own task key."""
        indices = list(itertools.islice(self.queue, count))
        if not indices:
            return
        tasks = [self.first if i == self.first.index else self.job.task(i) for i in indices]
        keys = [f"pretwist-{self.fingerprint[:12]}-case-{i}" for i in indices]
        for index, future in zip(
            indices, self.client.map(solve_case, tasks, key=keys, retries=TASK_RETRIES), strict=True
        ):
            self.pending[future.key] = (index, future)
            self.completed.add(future)

    def _collect(self, future: Any, result: Any) -> CaseOutcome:
        index, _ = self.pending.pop(future.key)
        future.release()
        if isinstance(result, CaseOutcome):
            return result
        # an exception: lost workers beyond Dask's allowed failures, or a bug in a case
        return CaseOutcome(index, error=f"{type(result).__name__}: {' '.join(str(result).split())[:500]}")
