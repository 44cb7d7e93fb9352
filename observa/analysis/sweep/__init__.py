"""``observa sweep``: a trade study over the product of ``[[vary]]`` tables.

:func:`read_spec` checks the spec whole; :func:`open_store` the results
file and its journal; :func:`run_sweep` computes the designs still
missing, in chunks, where :mod:`observa.cluster` runs them, keeping each
chunk as it completes, and writes the results with their Pareto front.

A chunk's rows are a function of the spec and the designs' indices only
(:mod:`observa.analysis.sweep.designs`), so the results file is the same,
byte for byte, whatever ran it: one process, a pool, a LocalCluster, a
cluster elsewhere (of the same installation), and however it was chunked.
"""

from __future__ import annotations

import contextlib
import math
import time
from dataclasses import dataclass

from observa.analysis.sweep.designs import needs, rows
from observa.analysis.sweep.spec import MAX_DESIGNS, SpecError, SweepSpec, read_spec
from observa.analysis.sweep.store import Store, StoreError, open_store

#: Seconds of work a chunk aims at: the per-task cost of a cluster (a few
#: milliseconds to send, schedule and return) stays under 1 %.
CHUNK_SECONDS = 0.5
#: At least this many chunks per worker: the last ones balance the load,
#: and an interruption loses little.
CHUNKS_PER_WORKER = 4
#: A sweep estimated below this many seconds runs in this process unless
#: workers or a scheduler are asked for: starting workers costs more.  The
#: estimate is by table (:func:`estimate`), never by a clock, so that where a
#: sweep runs, and what it says, does not depend on how busy the machine is.
IN_PROCESS_SECONDS = 1.0
#: Rough seconds per design of ``analysis = "rank"`` by view, measured on
#: robosub on an idle 2-core machine; the bound over time costs per sample.
SECONDS_EACH = {"emission": 0.007, "local": 0.004, "dynamic": 0.08}
SECONDS_PER_SAMPLE = 5e-5


@dataclass(frozen=True)
class SweepReport:
    """What a sweep did and found."""

    spec: SweepSpec
    output: str
    computed: int  # designs computed by this call
    kept: int  # designs kept from an earlier, interrupted call
    front: tuple  # the rows on the Pareto front, as written (design order)
    feasible: int  # designs that reach a σ for every target
    where: str
    seconds: float
    notes: tuple = ()

    @property
    def designs(self) -> int:
        return self.spec.designs

    @property
    def meeting(self):
        """The cheapest design on the front that meets every requirement
        (``max_sigma``; ``None`` when there is none, or no requirement)."""
        from observa.analysis.sweep.front import objectives

        spec = self.spec
        if not spec.max_sigma:
            return None
        n, k = len(spec.vary), len(spec.targets)
        met = [r for r in self.front if objectives(spec, r[2 + n: 2 + n + k])[0] <= 1.0]
        return min(met, key=lambda r: (r[n + 1], r[0])) if met else None


def chunks(runs: list, size: int) -> list:
    """Runs of designs ``[(first, stop)]`` cut into chunks of at most ``size``.

    >>> chunks([(0, 5), (7, 9)], 2)
    [(0, 2), (2, 4), (4, 5), (7, 9)]
    """
    out = []
    for first, stop in runs:
        for a in range(first, stop, size):
            out.append((a, min(a + size, stop)))
    return out


def chunk_size(seconds_each: float, remaining: int, workers: int) -> int:
    """Designs per chunk: about :data:`CHUNK_SECONDS` of work, and at least
    :data:`CHUNKS_PER_WORKER` chunks for each worker.

    >>> chunk_size(0.004, 512, 2), chunk_size(0.004, 100_000, 2), chunk_size(3.0, 40, 2)
    (64, 125, 1)
    """
    by_time = max(1, int(CHUNK_SECONDS / max(seconds_each, 1e-6)))
    by_balance = max(1, math.ceil(remaining / (CHUNKS_PER_WORKER * max(1, workers))))
    return max(1, min(by_time, by_balance))


def estimate(spec: SweepSpec) -> float:
    """Seconds one design takes, by table.

    >>> from types import SimpleNamespace
    >>> estimate(SimpleNamespace(analysis="rank", view="local"))
    0.004
    """
    if spec.analysis == "sigma":
        return spec.duration * (spec.rate or 100.0) * SECONDS_PER_SAMPLE
    return SECONDS_EACH[spec.view]


def _compute(spec: SweepSpec, chunk: tuple) -> list:
    """A worker's task: the rows of the designs ``chunk = (first, stop)``."""
    return rows(spec, range(*chunk))


def run_sweep(spec: SweepSpec, store: Store, where, progress=None, show=None) -> SweepReport:
    """Compute every design the store lacks and write the results.

    ``where``: a :class:`observa.cluster.Where` (``workers=None``: the
    machine's cores, or this process for a sweep estimated below
    :data:`IN_PROCESS_SECONDS`), or a :class:`observa.cluster.Runner`
    already started (left running).  ``progress(kept, total)`` after each
    chunk.  Ctrl-C (``KeyboardInterrupt``) stops the workers and leaves
    the journal for ``--resume``."""
    from dataclasses import replace

    from observa import cluster

    start = time.perf_counter()
    kept = store.count
    if store.complete:
        front, feasible = store.front_of_complete()
        return SweepReport(spec, str(store.path), 0, kept, front, feasible, "nothing to compute", 0.0,
                           tuple(store.notes))  # fmt: skip
    runs = store.missing_runs()
    todo = sum(b - a for a, b in runs)
    done_here = 0
    label = "in this process"
    with contextlib.ExitStack() as stack:
        stack.callback(store.close)
        run = where if isinstance(where, cluster.Runner) else None  # one the caller started (and stops)
        if run is None and todo and (where.scheduler is not None or where.workers is not None):
            run = stack.enter_context(cluster.runner(where, needs(spec), show))  # reached before any work
        store.start()
        if progress:
            progress(store.count, spec.designs)
        # Where the workers are asked for, the chunks are sized by table and every design goes to
        # them.  Left to choose, the first designs run in this process: the kernels load, and the
        # second one's time sizes the chunks (computing them here would hold the workers up by this
        # process's own kernel load, 0.6 s, a third of a 512-design sweep on two workers).
        each = estimate(spec)
        for _ in range(min(2, todo) if run is None else 0):
            first = runs[0][0]
            t = time.perf_counter()
            done_here += store.append(first, _compute(spec, (first, first + 1)))
            each = time.perf_counter() - t
            runs = [(first + 1, runs[0][1])] + runs[1:] if runs[0][1] > first + 1 else runs[1:]
            if progress:
                progress(store.count, spec.designs)
        remaining = todo - done_here
        if remaining and run is None:
            workers = cluster.cores() if estimate(spec) * remaining >= IN_PROCESS_SECONDS else 0
            run = stack.enter_context(cluster.runner(replace(where, workers=workers), needs(spec), show))
        if remaining:
            label = run.where
            size = chunk_size(each, remaining, run.workers)
            for (first, _), result in run.map_unordered(_compute, spec, chunks(runs, size)):
                done_here += store.append(first, result)
                if progress:
                    progress(store.count, spec.designs)
        missing = spec.designs - store.count
        if missing:  # a bug, not an input: every chunk came back
            raise RuntimeError(f"{missing} designs came back from no chunk")
        front, feasible = store.finish()
    return SweepReport(spec, str(store.path), done_here, kept, front, feasible, label,
                       time.perf_counter() - start, tuple(store.notes))  # fmt: skip


__all__ = ["MAX_DESIGNS", "SpecError", "StoreError", "SweepReport", "SweepSpec", "open_store", "read_spec",
           "run_sweep"]
