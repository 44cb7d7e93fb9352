"""``observa verify --runs N``: is the filter consistent? Monte Carlo NEES.

One run is an anecdote: whether a filter's σ is honest takes many.  Each
of ``N`` runs draws its own seeded motion, sensor noise, biases and start
(from the prior), records them with the independent simulator, and runs
the standard EKF, the invariant EKF (:mod:`observa.filter.invariant`) and
the bound (the filter linearised about the truth).  At the end of each run
and for each state, the normalised estimation error squared is
``e² / σ²`` (the filter's own σ).  A consistent filter's errors are
``N(0, σ²)``, so the sum over runs of that NEES is χ² with ``N`` degrees of
freedom, and its average, the ANEES, lies in

    [χ²_N(0.025) / N,  χ²_N(0.975) / N]

with 95 % probability: above, the filter is overconfident (its σ too
small for its errors); below, it is pessimistic.  Beside it, the RMS error
over runs and the bound's σ (RMS over runs of the Cramér–Rao σ): a filter
that attains the bound has an RMS error near it.

A run's seeds are ``(seed, run index)`` through numpy's ``SeedSequence``:
never the worker's, so the answer is the same wherever the runs go
(:mod:`observa.cluster`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from observa.filter.chi2 import chi2_quantile
from observa.layout import Layout

#: The two-sided probability the NEES bounds hold for a consistent filter.
CONFIDENCE = 0.95
#: The filters each run compares: the standard EKF first (the one ``verify`` judges).
FILTERS = ("standard EKF", "invariant EKF", "bound")
MAX_RUNS = 100_000


@dataclass(frozen=True)
class Run:
    """One seeded run, what a worker sends back: per filter, the end's error
    and σ of every state, and the bound's σ; and when a filter diverged."""

    index: int
    errors: dict  # {filter: (n,)}
    sigmas: dict  # {filter: (n,)}
    bound: np.ndarray  # (n,) the Cramér–Rao σ at the end
    diverged: dict  # {filter: time (s) or None}


@dataclass(frozen=True)
class FilterConsistency:
    """One filter over the runs: ANEES per state, whether it lies in the
    bounds, the RMS error; runs that diverged are left out (``counted``)."""

    name: str
    anees: dict
    consistent: dict
    rmse: dict
    counted: int
    diverged: int
    bounds: tuple  # (low, high) for ``counted`` runs


@dataclass(frozen=True)
class MonteCarloReport:
    layout: str
    motion: str
    duration: float
    rate: float
    seed: int
    runs: int
    states: tuple
    nees_bounds: tuple  # (low, high) for ``runs`` runs
    filters: tuple  # FilterConsistency, the standard EKF first
    sigma_bound: dict  # {state: RMS over runs of the bound's σ at the end}
    units: dict
    where: str = "in this process"

    @property
    def standard(self) -> FilterConsistency:
        return self.filters[0]

    @property
    def consistent(self) -> bool:
        return all(self.standard.consistent.values())

    @property
    def overconfident(self) -> tuple:
        """States whose standard-EKF ANEES lies above the bound."""
        return tuple(s for s in self.states if self.standard.anees[s] > self.standard.bounds[1])


def nees_bounds(runs: int, confidence: float = CONFIDENCE) -> tuple:
    """``(low, high)``: the two-sided ``confidence`` interval of the ANEES of
    one state over ``runs`` runs of a consistent filter.

    >>> [round(b, 4) for b in nees_bounds(40)]
    [0.6108, 1.4835]
    """
    tail = (1.0 - confidence) / 2
    return chi2_quantile(tail, runs) / runs, chi2_quantile(1.0 - tail, runs) / runs


def run_seeds(seed: int, index: int) -> tuple:
    """``(motion and noise seed, start seed)`` of run ``index``: distinct
    streams for every run and purpose (``SeedSequence``), so that no two
    runs share a draw.

    >>> run_seeds(0, 1) == run_seeds(0, 1) != run_seeds(0, 2)
    True
    """
    a, b = np.random.SeedSequence([seed, index]).generate_state(2)
    return int(a), int(b)


@dataclass(frozen=True)
class Plan:
    """What every run shares (a worker's task carries it)."""

    layout: Layout
    motion: str
    duration: float
    rate: float
    seed: int


def one_run(plan: Plan, index: int) -> Run:
    """Run ``index`` of ``plan``: simulate, filter three ways, keep the end."""
    from observa.filter.ekf import run_filter
    from observa.filter.invariant import run_invariant
    from observa.filter.simulate import Motion, record
    from observa.filter.stochastic import prior_sigma, process_model
    from observa.model.physical import PhysicalModel

    model = PhysicalModel.of(plan.layout)
    motion_seed, start_seed = run_seeds(plan.seed, index)
    rec = record(plan.layout, Motion.named(plan.motion, motion_seed), plan.duration, plan.rate, motion_seed)
    sigma0 = prior_sigma(model)
    x0 = rec.truth[0] + np.random.default_rng(start_seed).normal(0.0, 1.0, len(sigma0)) * sigma0
    P0 = np.diag(sigma0**2)
    process = process_model(plan.layout)
    args = (model, rec.times, rec.readings, rec.noise, rec.truth, x0, P0, process)
    standard = run_filter(*args)
    invariant = run_invariant(*args)
    bound = run_filter(*args, ideal=True)  # its σ reads no numbers: the bound; its estimate, the ideal filter's
    out = {FILTERS[0]: standard, FILTERS[1]: invariant, FILTERS[2]: bound}
    return Run(index, {k: r.errors[-1].copy() for k, r in out.items()}, {k: r.sigmas[-1].copy() for k, r in out.items()},
               bound.sigmas[-1].copy(), {k: r.diverged_at for k, r in out.items()})  # fmt: skip


def _task(plan: Plan, chunk: tuple) -> list:
    return [one_run(plan, i) for i in range(*chunk)]


def monte_carlo(layout: Layout, motion: str = "excite", duration: float = 20.0, rate: float = 100.0, seed: int = 0,
                runs: int = 40, where=None, progress=None) -> MonteCarloReport:  # fmt: skip
    """``runs`` seeded runs, where :mod:`observa.cluster` puts them
    (``where``: a :class:`observa.cluster.Where`, default this process)."""
    from functools import partial

    from observa import cluster
    from observa.errors import InputError
    from observa.filter import loop
    from observa.filter.verify import check_size
    from observa.model.physical import PhysicalModel
    from observa.model.units import state_units
    from observa.sensors import REGISTRY
    from observa.vocabulary import MOTIONS

    if motion not in MOTIONS:
        raise InputError(f"motion {motion!r}: one of {', '.join(MOTIONS)}")
    if not 2 <= runs <= MAX_RUNS:
        raise InputError(f"runs {runs}: between 2 and {MAX_RUNS:,} (the χ² bounds need at least 2)")
    resting = [s.type for s in layout.sensors if REGISTRY[s.type].needs_rest]
    if motion != "still" and resting:
        raise InputError(f"a {resting[0]} sensor asserts w = 0: verify it with the still motion")
    if not (math.isfinite(duration) and math.isfinite(rate)) or duration <= 0 or rate <= 0 or duration * rate < 10:
        raise InputError("duration times rate must give at least 10 samples")
    model = PhysicalModel.of(layout)
    check_size(len(model.states), duration, rate)
    plan = Plan(layout, motion, duration, rate, seed)
    where = where or cluster.Where(workers=0)
    results: dict = {}
    need = "filter" if model.compiled else "stepped"
    with cluster.runner(where, (partial(loop.ready, need, "invariant", "measure"),)) as run:
        size = max(1, math.ceil(runs / (4 * max(1, run.workers)))) if run.workers > 1 else 1
        tasks = [(a, min(a + size, runs)) for a in range(0, runs, size)]
        for _, chunk in run.map_unordered(_task, plan, tasks):
            for r in chunk:
                results[r.index] = r
            if progress:
                progress(len(results), runs)
        label = run.where
    ordered = [results[i] for i in range(runs)]  # by index: the same sums whatever order they came in
    states = model.states
    bounds = nees_bounds(runs)
    filters = []
    for name in FILTERS:
        kept = [r for r in ordered if r.diverged[name] is None]
        e = np.array([r.errors[name] for r in kept]) if kept else np.full((0, len(states)), np.nan)
        s = np.array([r.sigmas[name] for r in kept]) if kept else np.full((0, len(states)), np.nan)
        with np.errstate(divide="ignore", invalid="ignore"):
            nees = e**2 / s**2
        anees = nees.mean(axis=0) if kept else np.full(len(states), np.nan)
        rmse = np.sqrt((e**2).mean(axis=0)) if kept else np.full(len(states), np.nan)
        counted = len(kept)
        b = nees_bounds(counted) if counted >= 2 else (math.nan, math.nan)
        filters.append(FilterConsistency(
            name, {st: float(v) for st, v in zip(states, anees)},
            {st: bool(b[0] <= v <= b[1]) for st, v in zip(states, anees)},
            {st: float(v) for st, v in zip(states, rmse)}, counted, runs - counted, b))  # fmt: skip
    bound = np.sqrt(np.mean(np.array([r.bound for r in ordered]) ** 2, axis=0))
    return MonteCarloReport(layout.name or layout.source, motion, duration, rate, seed, runs, states, bounds,
                            tuple(filters), {st: float(v) for st, v in zip(states, bound)},
                            state_units(states, layout), label)  # fmt: skip
