"""The Pareto front of a sweep: designs no other design beats on cost and
on every accuracy objective at once.

The objectives, all minimised: the cost, then, when some targets have a
requirement (``max_sigma``), the worst of their σ relative to it (σ / bound,
angles in degrees as requirements are written: 1 is just met), and each
target without a requirement by its σ itself.  A design that leaves a
target unobservable reaches no σ and is on no front.  Objectives are
compared to :data:`DIGITS` significant digits: the same bound computed
through another sensor's noise differs in its last bits, and must not keep a
costlier design on the front.
"""

from __future__ import annotations

import math

import numpy as np

#: Significant digits objectives are compared to.
DIGITS = 9


def objectives(spec, sigma: list) -> list | None:
    """The objectives after the cost, from one row's σ (SI); ``None`` when a
    target has no σ.

    >>> from types import SimpleNamespace
    >>> spec = SimpleNamespace(targets=("yaw", "p_z"), max_sigma=(("yaw", 0.5),))
    >>> objectives(spec, [math.radians(1.0), 0.01])
    [2.0, 0.01]
    """
    from observa.model.physical import ANGLES

    if any(s is None or not math.isfinite(s) for s in sigma):
        return None
    bounds = dict(spec.max_sigma)
    by = dict(zip(spec.targets, sigma))
    ratios = [(math.degrees(by[t]) if t in ANGLES else by[t]) / bounds[t] for t in spec.targets if t in bounds]
    goals = ([max(ratios)] if ratios else []) + [by[t] for t in spec.targets if t not in bounds]
    return [float(f"{g:.{DIGITS}g}") for g in goals]


def pareto(points: np.ndarray) -> np.ndarray:
    """Which rows of ``points`` (``(n, k)``, every column minimised; a row
    of NaN is infeasible) no other row dominates (no worse everywhere,
    better somewhere).  Equal rows are all on the front.

    >>> pareto(np.array([[1.0, 5.0], [2.0, 3.0], [3.0, 4.0], [2.0, 3.0], [0.5, np.nan]])).tolist()
    [True, True, False, True, False]
    """
    points = np.asarray(points, float)
    n = len(points)
    keep = np.zeros(n, bool)
    feasible = np.flatnonzero(~np.isnan(points).any(axis=1))
    if not feasible.size:
        return keep
    order = feasible[np.lexsort(points[feasible].T[::-1])]  # by the first column, ties by the next
    if points.shape[1] == 2:  # one sweep: a point is on the front when its second column beats every cheaper one
        best = math.inf
        k = 0
        while k < len(order):  # a run of equal costs: compare with the cheaper ones only
            j = k
            cost = points[order[k], 0]
            while j < len(order) and points[order[j], 0] == cost:
                j += 1
            run = order[k:j]
            low = points[run, 1].min()
            if low < best:
                keep[run[points[run, 1] == low]] = True
                best = low
            k = j
        return keep
    front: list = []
    for i in order:  # sorted, so no later point dominates an earlier one
        p = points[i]
        if not any(np.all(points[f] <= p) and np.any(points[f] < p) for f in front):
            front.append(i)
            keep[i] = True
    return keep
