"""Where many independent pieces of work run: in this process, in a pool of
forked processes, or on dask.distributed (a LocalCluster of this machine's
cores, or a cluster already running somewhere).

One interface for ``observa sweep`` and ``observa verify --runs``: a
:class:`Runner` maps a function over tasks and yields each result as it
completes, in whatever order the workers finish; callers key results by
what the task names (a design's index, a run's seed), never by the worker
or the order, so that every answer is the same wherever it ran.

Safe by default: a LocalCluster listens on 127.0.0.1 only and serves no
dashboard (nor any other HTTP route) unless asked; a scheduler address is
contacted only when given.  Joining a cluster means trusting it: tasks and
results travel pickled (docs/scale.md says how to use dask's TLS).

dask is the ``cluster`` extra; without it the pool stands in for
``--workers`` and joining a cluster says which extra to install.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass

from observa.errors import InputError, ObservaError

#: How to get dask.distributed (not a core dependency).
CLUSTER_HINT = "pip install 'observa-sensors[cluster]' (or, in a clone of observa, pip install '.[cluster]')"
#: Seconds a scheduler has to answer before joining it is refused.
CONNECT_SECONDS = 10.0
#: The dashboard's usual port, on the loopback interface (dask takes a free
#: one if it is busy, and the link says which).
DASHBOARD = "127.0.0.1:8787"


class ClusterError(ObservaError, RuntimeError):
    """The work could not go on where it ran: a pool whose worker died, a
    cluster that lost a task more often than it allows.  What completed is
    kept by the caller."""


def have_dask() -> bool:
    import importlib.util

    return importlib.util.find_spec("distributed") is not None


def cores() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


@dataclass(frozen=True)
class Where:
    """Where to run, as asked: ``workers`` (0: in this process; ``None``:
    the caller decides) or a ``scheduler`` address; ``pool`` forces the
    process pool."""

    workers: int | None = 0
    scheduler: str | None = None
    dashboard: bool = False
    pool: bool = False
    timeout: float | None = None  # seconds a scheduler has to answer (None: CONNECT_SECONDS)


def runner(where: Where, ready=(), show=None):
    """The :class:`Runner` for ``where``: dask when it is asked for or
    installed, the process pool otherwise.  ``ready``: callables (picklable:
    module functions, or partials of them) every worker calls once before
    its first task, to load the compiled kernels under numba's cache lock.  ``show(line)``:
    where to say what was started (the dashboard's link)."""
    if where.scheduler:
        if not have_dask():
            raise InputError(f"joining a cluster needs dask.distributed: {CLUSTER_HINT}")
        from observa.cluster.ondask import DaskRunner

        return DaskRunner(where, tuple(ready), show)
    if not where.workers and not where.pool:
        return InProcess(tuple(ready))
    if where.pool or not have_dask():
        if where.dashboard:
            raise InputError(f"the dashboard is dask's: {CLUSTER_HINT}")
        return PoolRunner(max(1, where.workers), tuple(ready))
    from observa.cluster.ondask import DaskRunner

    return DaskRunner(where, tuple(ready), show)


class Runner:
    """Maps ``fn(shared, task)`` over tasks; a context manager that stops
    what it started (workers, a cluster) on the way out, Ctrl-C included."""

    workers = 1
    where = "in this process"

    def __init__(self, ready: tuple = ()):
        self.ready = ready

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        pass

    def map_unordered(self, fn, shared, tasks):
        """Yield ``(task, fn(shared, task))`` for every task, as each completes."""
        raise NotImplementedError


def prepare(ready: tuple) -> None:
    """What a worker does once before its first task: one BLAS thread (the
    matrices are small), and each of ``ready`` called: the callables that
    load the compiled kernels its tasks use (under numba's cache lock)."""
    from threadpoolctl import threadpool_limits

    _LIMITS.append(threadpool_limits(limits=1, user_api="blas"))  # for the worker's life: it runs observa's tasks only
    for load in ready:
        load()


class InProcess(Runner):
    def map_unordered(self, fn, shared, tasks):
        for load in self.ready:
            load()
        for task in tasks:
            yield task, fn(shared, task)


# --------------------------------------------------------------------------
# The process pool: forked workers, the shared data inherited at the fork

_SHARED: dict = {}
_LIMITS: list = []


def _start(ready: tuple) -> None:
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle: it stops the pool
    prepare(ready)


def _call(fn, key, task):
    return fn(_SHARED[key], task)


class PoolRunner(Runner):
    """Forked worker processes (``concurrent.futures``): the pool ``observa
    check`` uses.  A worker that dies breaks the pool (no retry elsewhere:
    that is dask's); the caller keeps what completed."""

    def __init__(self, workers: int, ready: tuple = ()):
        super().__init__(ready)
        import multiprocessing

        if "fork" not in multiprocessing.get_all_start_methods():
            raise InputError("a process pool needs fork (not on this system): install dask.distributed, "
                             + CLUSTER_HINT)  # fmt: skip
        self.workers = workers
        plural = "es" if workers != 1 else ""
        self.where = f"on {workers} worker process{plural} (a pool: dask.distributed is not installed)"
        self.pool = None

    def map_unordered(self, fn, shared, tasks):
        import multiprocessing
        from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
        from concurrent.futures.process import BrokenProcessPool

        key = id(shared)
        _SHARED[key] = shared  # the forked workers inherit it: sent once, not per task
        try:
            self.pool = ProcessPoolExecutor(self.workers, mp_context=multiprocessing.get_context("fork"),
                                            initializer=_start, initargs=(self.ready,))  # fmt: skip
            tasks = list(tasks)
            pending = {}
            queue = iter(tasks)
            for task in queue:  # at most two tasks per worker in flight: results stream as they complete
                pending[self.pool.submit(_call, fn, key, task)] = task
                if len(pending) >= 2 * self.workers:
                    break
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    task = pending.pop(future)
                    try:
                        result = future.result()
                    except BrokenProcessPool:
                        raise ClusterError("a worker process died (killed, or out of memory); the process pool "
                                           "does not retry elsewhere: dask.distributed does, "
                                           + CLUSTER_HINT) from None  # fmt: skip
                    yield task, result
                    for more in queue:
                        pending[self.pool.submit(_call, fn, key, more)] = more
                        break
        finally:
            _SHARED.pop(key, None)
            self.close()

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)
            self.pool = None


__all__ = ["CLUSTER_HINT", "ClusterError", "Runner", "Where", "cores", "have_dask", "runner"]
