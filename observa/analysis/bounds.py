"""How well: Cramér–Rao standard deviations from the sensors' noise.

The snapshot bound of one set of readings ``z = H x + e``, ``e ~ N(0, Σ)``
(Σ diagonal, the sensors' noise): the Fisher information is
``F = Hᵀ Σ⁻¹ H``.  Where states are not all observable ``F`` is singular,
and only *estimable* quantities have a bound: a linear function ``cᵀ x``
with ``c`` in the row space of ``H`` has variance at least ``cᵀ F⁺ c``,
every other state acting as a nuisance (its value unknown, estimated
jointly).  Weighted least squares attains it, which is what a test checks
by Monte Carlo.  Confounded and unseen states get no number: nothing bounds
them.

The pseudo-inverse keeps exactly as many singular values as the verdicts'
rank (read from the same matrix with the same tolerance,
:mod:`observa.analysis.linalg`), so a state is given a σ exactly when it is
called observable.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SnapshotBound:
    """Cramér–Rao σ of one set of readings.

    Attributes
    ----------
    sigma : dict
        ``{state: σ or None}``: a number for every observable state, in the
        state's own unit; ``None`` where no bound exists.
    combination_sigma : tuple of float
        σ of each observable combination, in the order the report lists them.
    """

    sigma: dict
    combination_sigma: tuple


def information_pseudoinverse(H: np.ndarray, noise: np.ndarray, rank: int) -> np.ndarray:
    """``F⁺`` of ``F = Hᵀ diag(noise)⁻² H``, truncated to ``rank``.

    Columns are scaled to unit norm first (the bound does not depend on it;
    the truncation then treats metres and radians alike, as the verdicts'
    rank does).  A sensor with zero noise is exact: its weight is taken a
    million times the largest other weight, which sends the σ of what it
    determines to rounding size.
    """
    noise = np.asarray(noise, float)
    positive = noise[noise > 0]
    floor = (positive.min() if positive.size else 1.0) * 1e-3
    W = H / np.maximum(noise, floor)[:, None]
    scale = np.linalg.norm(W, axis=0)
    scale[scale == 0] = 1.0
    _, s, vt = np.linalg.svd(W / scale, full_matrices=False)
    keep = min(rank, int(np.sum(s > 0)))
    V = vt[:keep].T / s[:keep]
    return (V @ V.T) / np.outer(scale, scale)


def snapshot_bound(H: np.ndarray, noise: np.ndarray, states: tuple, observable: tuple, combinations: tuple,
                   rank: int) -> SnapshotBound:  # fmt: skip
    """The snapshot Cramér–Rao bound of every observable state and combination.

    >>> H = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 1.0]])  # x; y + z together
    >>> b = snapshot_bound(H, np.array([0.1, 0.2]), ("x", "y", "z"), ("x",), ({"y": 1.0, "z": 1.0},), 2)
    >>> round(b.sigma["x"], 6), b.sigma["y"], round(b.combination_sigma[0], 6)
    (0.1, None, 0.2)
    """
    Fp = information_pseudoinverse(H, noise, rank)
    index = {s: j for j, s in enumerate(states)}
    sigma = {s: (float(np.sqrt(max(Fp[index[s], index[s]], 0.0))) if s in observable else None) for s in states}
    combo = []
    for c in combinations:
        v = np.zeros(len(states))
        for s, coefficient in c.items():
            v[index[s]] = coefficient
        combo.append(float(np.sqrt(max(v @ Fp @ v, 0.0))))
    return SnapshotBound(sigma, tuple(combo))
