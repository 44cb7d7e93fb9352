"""Imported once by the forkserver a LocalCluster's workers fork from
(:data:`observa.cluster.ondask.PRELOAD`): it calls the ``ready`` callables
:func:`observa.cluster.ondask._preload` named in ``OBSERVA_CLUSTER_READY``,
so that every worker forks with the compiled kernels already loaded (a
worker loading them itself spends ~0.9 s of CPU in numba's cache).

Only observa's own functions are called, and a failure is left to each
worker's own ``ready`` (the plugin calls it again), which reports it."""

from __future__ import annotations

import importlib
import json
import os

#: The environment variable the forkserver reads at its start: a JSON list of
#: ``[module, function, args]``.
VARIABLE = "OBSERVA_CLUSTER_READY"
#: What this process loaded, in that form, and the process that did: the
#: forkserver's in its forked workers (for the tests).
loaded: list = []
by = os.getpid()


def _load() -> None:
    try:
        named = json.loads(os.environ.get(VARIABLE, "[]"))
    except ValueError:
        return
    for module, function, args in named:
        if not (module == "observa" or module.startswith("observa.")):
            continue
        try:
            getattr(importlib.import_module(module), function)(*args)
        except Exception:  # noqa: BLE001 - each worker's ready says what failed
            continue
        loaded.append([module, function, args])


_load()
