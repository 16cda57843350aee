"""Where a sweep's chunks run: in this process, on a local Dask cluster, or on a remote one.

* ``sync`` - one chunk after the other in this process;
* ``local`` - a :class:`distributed.LocalCluster` of worker processes on this machine's
  cores (one thread each: the work is Python and NumPy on small arrays);
* a scheduler address (``--scheduler tcp://HOST:PORT`` or ``DASK_SCHEDULER_ADDRESS``) - an
  existing cluster, whose workers have the same ``sccli`` installed;
* ``auto`` (the default) - a sweep of more than ``BREAK_EVEN / MIN_CASE_SECONDS`` cases goes
  to a local cluster at once; otherwise the first few cases (:data:`PROBE_CASES` after the
  first, which pays for imports) run here and are timed; when the rest would take less than
  :data:`BREAK_EVEN` seconds in this process, the sweep stays here (starting a cluster costs
  about 3 s), else it moves to a local cluster.

Work is shipped in chunks of cases (one task per case would cost more in scheduling than
the case itself); at most :data:`WINDOW` chunks per worker are in flight, so a killed worker
or Ctrl-C loses at most those. When a worker dies, Dask gives its chunks to the others.
``distributed`` is imported only when a cluster is used.
"""

from __future__ import annotations

import logging
import math
import os
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass

from sccli.sweep.work import Job, run_chunk

MODES = ("auto", "local", "sync")
#: Largest chunk (cases per task) chosen by default.
MAX_CHUNK = 64
#: Default chunks per worker over a sweep (enough to balance the load).
CHUNKS_PER_WORKER = 4
#: Chunks per worker kept in flight.
WINDOW = 2
#: ``auto`` moves to a local cluster only when the remaining work would take longer than
#: this (seconds, in this process): twice the start-up of a two-worker cluster.
BREAK_EVEN = 6.0
#: Fewest seconds any case takes (a five-bar classification with compiled kernels takes
#: about 10 ms): ``auto`` goes to a local cluster at once when even this adds up to more than
#: :data:`BREAK_EVEN`, without timing cases here first.
MIN_CASE_SECONDS = 2e-3
#: Cases ``auto`` times in this process (after the first) before it decides.
PROBE_CASES = 3
#: Seconds to wait for a remote scheduler to answer.
CONNECT_TIMEOUT = 10.0
#: Seconds a remote cluster may have no worker before the sweep gives up.
NO_WORKER_TIMEOUT = 120.0
_POLL = 2.0


class EngineError(RuntimeError):
    """The engine could not be reached or lost every worker (exit 3, or 2 for a bad address)."""


@dataclass(frozen=True)
class Choice:
    """How to run: ``mode`` of :data:`MODES`, a scheduler address, worker count, chunk size."""

    mode: str = "auto"
    scheduler: str | None = None
    workers: int | None = None
    chunk: int | None = None


@dataclass
class Report:
    """What ran: the engine's name, its workers, the chunk size, chunks that failed."""

    engine: str = "synchronous"
    workers: int = 1
    chunk: int = 1
    lost: list | None = None


def cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def chunk_size(todo: int, workers: int, chunk: int | None = None) -> int:
    """Cases per task: as asked, else enough chunks to balance ``workers``, at most
    :data:`MAX_CHUNK`."""
    if chunk:
        return chunk
    return max(1, min(MAX_CHUNK, math.ceil(todo / (workers * CHUNKS_PER_WORKER))))


def execute(job: Job, cases: list, choice: Choice, done: Callable, tick=None) -> Report:
    """Run ``cases`` (a list of :class:`sccli.sweep.cases.Case`) and hand over their rows.

    Parameters
    ----------
    job : Job
    cases : list of Case
        The cases still to do.
    choice : Choice
    done : callable(rows)
        Called with the rows of every finished chunk (in completion order).
    tick : callable() or None
        Called after each case computed in this process (for a live progress bar).

    Returns
    -------
    Report
        ``lost`` lists ``(first case index, number of cases, message)`` of chunks that
        failed on the cluster (not handed over; a re-run retries them).
    """
    address = choice.scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS") or None
    workers = choice.workers or cores()
    report = Report(lost=[])
    if address:
        with remote_client(address) as client:
            report.engine, report.workers = address, max(1, len(client.nthreads()))
            report.chunk = chunk_size(len(cases), report.workers, choice.chunk)
            _on_cluster(client, job, _chunks(cases, report.chunk), report, done)
        return report
    report.chunk = chunk_size(len(cases), workers, choice.chunk)
    chunks = _chunks(cases, report.chunk)
    if choice.mode == "local" and workers > 0:
        return _local(job, chunks, workers, report, done)
    if choice.mode == "auto" and workers > 1 and len(cases) * MIN_CASE_SECONDS > BREAK_EVEN:
        return _local(job, chunks, workers, report, done)  # surely long: no probe here
    if choice.mode == "auto" and chunks and workers > 1:
        times = []
        while chunks and len(times) <= PROBE_CASES:
            rows, spent = _timed(job, chunks[0], tick)
            done(rows)
            times += spent
            chunks = chunks[1:]
        # the first case pays for imports and warm-up: leave it out of the estimate
        estimate = _median(times[1:] or times) * sum(len(c) for c in chunks)
        if estimate > BREAK_EVEN:
            return _local(job, chunks, workers, report, done)
    for chunk in chunks:
        done(run_chunk(job, chunk, tick))
    return report


def _local(job, chunks, workers, report, done) -> Report:
    with local_client(workers) as client:
        report.engine, report.workers = "local cluster", workers
        _on_cluster(client, job, chunks, report, done)
    return report


def _timed(job, chunk, tick):
    stamps = [time.perf_counter()]

    def each():
        stamps.append(time.perf_counter())
        if tick is not None:
            tick()

    rows = run_chunk(job, chunk, each)
    return rows, [b - a for a, b in zip(stamps[:-1], stamps[1:], strict=True)]


def _median(values) -> float:
    values = sorted(values)
    return values[len(values) // 2] if values else 0.0


def _chunks(cases: list, size: int) -> list[list]:
    return [cases[i : i + size] for i in range(0, len(cases), size)]


@contextmanager
def local_client(workers: int):
    """A client of a fresh local cluster of ``workers`` single-threaded processes on
    127.0.0.1 (no dashboard)."""
    from distributed import Client, LocalCluster

    cluster = LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
        dashboard_address=None, silence_logs=logging.ERROR,
    )  # fmt: skip
    try:
        with Client(cluster) as client:
            yield client
    finally:
        cluster.close()


@contextmanager
def remote_client(address: str):
    """A client of the cluster at ``address``; EngineError if it cannot be reached."""
    from distributed import Client

    try:
        client = Client(address, timeout=f"{CONNECT_TIMEOUT}s")
    except (OSError, TimeoutError, ValueError) as e:
        raise EngineError(f"cannot reach the Dask scheduler at {address}: {e}") from None
    try:
        yield client
    finally:
        client.close()


def _on_cluster(client, job: Job, chunks: list, report: Report, done: Callable) -> None:
    """Keep :data:`WINDOW` chunks per worker in flight until all are done."""
    from distributed import wait

    queue: Iterator = iter(chunks)
    flight = {}

    def submit():
        limit = WINDOW * max(1, len(client.nthreads()))
        while len(flight) < limit:
            chunk = next(queue, None)
            if chunk is None:
                return
            future = client.submit(run_chunk, job, chunk, pure=False)
            flight[future] = chunk

    submit()
    idle_since = None
    try:
        while flight:
            try:
                finished, _ = wait(list(flight), timeout=_POLL, return_when="FIRST_COMPLETED")
            except TimeoutError:
                idle_since = _check_workers(client, idle_since)
                continue
            idle_since = None
            for future in finished:
                chunk = flight.pop(future)
                try:
                    rows = future.result()
                except Exception as e:  # a chunk whose workers died, or a bug on the worker
                    report.lost.append((chunk[0].index, len(chunk), f"{type(e).__name__}: {e}"))
                    continue
                done(rows)
            submit()
    finally:
        if flight:
            client.cancel(list(flight))


def _check_workers(client, idle_since):
    if client.nthreads():
        return None
    now = time.monotonic()
    if idle_since is None:
        return now
    if now - idle_since > NO_WORKER_TIMEOUT:
        raise EngineError(f"the Dask cluster has had no worker for {NO_WORKER_TIMEOUT:g} s")
    return idle_since
