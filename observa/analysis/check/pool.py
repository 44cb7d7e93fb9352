"""Judging many layouts: in this process, or in a pool of forked worker
processes when the estimated work pays for starting them."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

from observa.analysis.check.judging import LayoutCheck, check_layout
from observa.analysis.check.names import instruments
from observa.layout import Layout, Requirements

#: Estimated seconds of work below which a batch stays in this process:
#: starting worker processes costs more than it saves on a few layouts.
PARALLEL_SECONDS = 2.0
#: Rough seconds per judgement of one (reduced) layout, by view, measured on
#: the bundled layouts; the bound over time costs per sample.
_COST = {"emission": 0.004, "local": 0.002, "dynamic": 0.02}
_COST_PER_SAMPLE = 5e-5


@dataclass(frozen=True)
class Job:
    """One layout to judge: what :func:`check_layout` takes."""

    layout: Layout
    requirements: Requirements
    tables: list | None = None
    stated_in: str = ""
    with_sigma: bool = False


def _cost(job: Job) -> float:
    if hasattr(job, "judge"):  # a robot_localization node (analysis.check.ros.RosJob)
        return job.cost()
    req = job.requirements
    n = len(instruments(job.layout, job.tables))
    judged = 1 + sum(math.comb(n, j) for j in range(1, min(req.redundancy, n) + 1))
    seconds = judged * _COST.get(req.view, 0.01)
    if req.duration is not None and (req.max_sigma or job.with_sigma):
        seconds += req.duration * job.layout.rate * _COST_PER_SAMPLE
    return seconds


def _run(job: Job) -> LayoutCheck:
    if hasattr(job, "judge"):
        return job.judge()
    return check_layout(job.layout, job.requirements, job.tables, job.stated_in, job.with_sigma)


def check_all(jobs: list, processes: int | None = None) -> list:
    """Judge every job, in order.  In this process (the models' caches and
    compiled kernels are shared), or in a pool of forked processes when the
    estimated work passes :data:`PARALLEL_SECONDS` and ``processes`` allows
    more than one (``None``: one per core)."""
    jobs = list(jobs)
    workers = min(processes or os.cpu_count() or 1, len(jobs))
    import multiprocessing

    fork = "fork" in multiprocessing.get_all_start_methods()
    if workers < 2 or not fork or sum(_cost(j) for j in jobs) < PARALLEL_SECONDS:
        return [_run(j) for j in jobs]
    from observa.cluster import PoolRunner

    size = max(1, len(jobs) // (4 * workers))
    done = {}
    with PoolRunner(workers) as pool:  # the pool observa sweep and verify --runs fall back to without dask
        for (first, _), results in pool.map_unordered(_run_chunk, jobs, [(a, min(a + size, len(jobs)))
                                                                         for a in range(0, len(jobs), size)]):
            done.update(enumerate(results, first))
    return [done[k] for k in range(len(jobs))]


def _run_chunk(jobs: list, chunk: tuple) -> list:
    return [_run(jobs[k]) for k in range(*chunk)]
