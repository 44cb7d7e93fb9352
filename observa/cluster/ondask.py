"""The :class:`observa.cluster.Runner` on dask.distributed: imported only
when dask is asked for (it takes a third of a second to import)."""

from __future__ import annotations

import json
from functools import partial

from distributed.diagnostics.plugin import WorkerPlugin

from observa.cluster import DASHBOARD, ClusterError, Runner, Where, prepare
from observa.errors import InputError, ObservaError



def _dask_config() -> dict:
    """No HTTP routes on the scheduler or the workers: nothing listens but
    dask's own protocol, unless the dashboard is asked for."""
    return {"distributed.scheduler.http.routes": [], "distributed.worker.http.routes": []}


class DaskRunner(Runner):
    """A LocalCluster of single-threaded worker processes on 127.0.0.1, or a
    cluster at ``where.scheduler``.  A worker that dies has its tasks
    retried on the others (dask's scheduler reschedules them); a task lost
    more often than the scheduler allows (``distributed.scheduler.
    allowed-failures``, 3) ends the run."""

    def __init__(self, where: Where, ready: tuple = (), show=None):
        super().__init__(ready)
        import logging
        import multiprocessing

        import dask
        from distributed import Client, LocalCluster

        self.cluster = None
        self.futures = []
        config = {} if where.dashboard else _dask_config()
        local = not where.scheduler
        if local and "forkserver" in multiprocessing.get_all_start_methods():
            config["distributed.worker.multiprocessing-method"] = "forkserver"
        self._config = dask.config.set(config)
        self._config.__enter__()
        if local and config.get("distributed.worker.multiprocessing-method") == "forkserver":
            _preload(self.ready)
        try:
            if where.scheduler:
                import observa.cluster

                address = where.scheduler
                timeout = where.timeout or observa.cluster.CONNECT_SECONDS
                try:
                    self.client = Client(address, timeout=timeout, set_as_default=False)
                except (OSError, TimeoutError, ValueError) as exc:
                    raise InputError(f"scheduler {address}: no dask scheduler answered within {timeout:g} s "
                                     f"({type(exc).__name__})") from None  # fmt: skip
                self.workers = max(1, sum(w.get("nthreads", 1) for w in
                                          self.client.scheduler_info()["workers"].values()))  # fmt: skip
                self.where = f"on the dask cluster at {address} ({self.workers} worker threads)"
            else:
                if where.dashboard:
                    import importlib.util

                    if importlib.util.find_spec("bokeh") is None:
                        raise InputError("the dashboard needs bokeh (dask draws it with bokeh): pip install bokeh")
                self.workers = where.workers
                self.cluster = LocalCluster(n_workers=where.workers, threads_per_worker=1, processes=True,
                                            host="127.0.0.1",
                                            dashboard_address=DASHBOARD if where.dashboard else "127.0.0.1:0",
                                            scheduler_kwargs={"dashboard": where.dashboard},
                                            worker_dashboard_address=None, silence_logs=logging.ERROR)  # fmt: skip
                _preloaded()
                self.client = Client(self.cluster, set_as_default=False)
                plural = "es" if where.workers != 1 else ""
                self.where = f"on {where.workers} dask worker process{plural} of this machine"
                if where.dashboard and show is not None:
                    show(f"dask dashboard at {self.cluster.dashboard_link}")
            self.client.register_plugin(Prepare(self.ready), name="observa-prepare")
        except BaseException:
            _preloaded()
            self.close()
            raise

    def map_unordered(self, fn, shared, tasks):
        from distributed import as_completed

        # each task carries the shared data itself: a few kilobytes, and a
        # worker that dies takes no scattered copy with it
        self.futures = [self.client.submit(fn, shared, task, pure=False) for task in tasks]
        order = {f.key: task for f, task in zip(self.futures, tasks)}
        try:
            for future in as_completed(self.futures, loop=self.client.loop):
                try:
                    result = future.result()
                except ObservaError:
                    raise
                except Exception as exc:  # noqa: BLE001 - the cluster's own failures, in words
                    if type(exc).__name__ == "KilledWorker":
                        raise ClusterError(f"a task was lost with {exc.args[-1] if exc.args else 'its worker'} "
                                           "more often than the scheduler allows; the cluster is failing") from None
                    raise
                yield order[future.key], result
                future.release()
        finally:
            self.client.cancel(self.futures)
            self.futures = []

    def close(self) -> None:
        client, cluster = getattr(self, "client", None), self.cluster
        self.client, self.cluster = None, None
        try:
            if client is not None:
                client.close(timeout=5)
            if cluster is not None:
                cluster.close(timeout=10)
        except Exception:  # noqa: BLE001 - stopping must not hide why we stopped
            pass
        config, self._config = getattr(self, "_config", None), None
        if config is not None:
            config.__exit__(None, None, None)


#: What the forkserver imports once, before it forks each worker of a
#: LocalCluster: a worker then starts in a tenth of a second instead of
#: importing dask, numpy and numba itself (spawn's 2 s of CPU each), with
#: the kernels its tasks use loaded (:mod:`observa.cluster.warm`).
PRELOAD = ("distributed", "numpy", "numba", "observa.cluster", "observa.model.kernels", "observa.filter.loop",
           "observa.cluster.warm")


def _preload(ready: tuple) -> None:
    """Set the forkserver's preload (after dask's own first call, which
    would otherwise set its shorter list when the first worker starts), and
    name ``ready`` for it to call.  The forkserver starts with this
    process's first forked worker and lives as long: a later cluster whose
    tasks need other kernels has its workers load them (the plugin)."""
    import os

    from distributed.utils import get_mp_context

    from observa.cluster import warm

    os.environ[warm.VARIABLE] = json.dumps([_named(f) for f in ready])
    get_mp_context().set_forkserver_preload(list(PRELOAD))


def _preloaded() -> None:
    """The forkserver has read its list (it starts with the cluster's first worker): this process's
    environment is the caller's again."""
    import os

    from observa.cluster import warm

    os.environ.pop(warm.VARIABLE, None)


def _named(f) -> list:
    """``[module, function, args]`` of a module function or a partial of one."""
    args = ()
    if isinstance(f, partial) and not f.keywords:
        f, args = f.func, f.args
    return [f.__module__, f.__qualname__, list(args)]


class Prepare(WorkerPlugin):
    """Loads the kernels once per worker, before its first task (in a
    thread: the worker keeps answering its scheduler meanwhile)."""

    def __init__(self, ready: tuple):
        self.ready = tuple(ready)

    async def setup(self, worker):
        import asyncio

        await asyncio.get_running_loop().run_in_executor(None, prepare, self.ready)
