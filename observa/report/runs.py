"""``observa verify --runs N --json``: the Monte Carlo consistency of the filters."""

from __future__ import annotations


def verify_or_runs_json(result, **context) -> dict:
    """``observa verify``'s builder: one run's report, or the runs' (``--runs``)."""
    from observa.filter.runs import MonteCarloReport
    from observa.report import verify_json

    return runs_json(result) if isinstance(result, MonteCarloReport) else verify_json(result, **context)


def runs_json(r) -> dict:
    """The contract keys are the standard EKF's (the filter ``verify`` judges);
    ``filters`` has each filter's, the invariant EKF and the bound's ideal
    filter beside it.  SI units, angles in radians."""
    std = r.standard
    return {
        "layout": r.layout,
        "motion": r.motion,
        "duration": r.duration,
        "rate": r.rate,
        "seed": r.seed,
        "runs": r.runs,
        "states": list(r.states),
        "nees_bounds": list(std.bounds),
        "confidence": 0.95,
        "anees": std.anees,
        "consistent": std.consistent,
        "rmse": std.rmse,
        "sigma_bound": r.sigma_bound,
        "overconfident": list(r.overconfident),
        "units": dict(r.units),
        "filters": [
            {"name": f.name, "anees": f.anees, "consistent": f.consistent, "rmse": f.rmse, "runs": f.counted,
             "diverged": f.diverged, "nees_bounds": list(f.bounds)}
            for f in r.filters
        ],
    }
