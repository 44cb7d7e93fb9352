"""Choosing k candidates: greedy with lazy evaluation, then swaps, then a
continuous refinement inside the box; the convex relaxation of Joshi and
Boyd (2009) bounds the best k-set from above; exhaustive search for the
benchmark and the tests.

Joshi, S. and Boyd, S., "Sensor selection via convex optimization", IEEE
Trans. Signal Processing 57(2), 2009: maximise ``log det Σ z_i F_i`` over
``0 ≤ z_i ≤ 1``, ``Σ z_i = k``.  Here the objective is the targets' Schur
complement, ``log det S(F₀ + Σ z_i F_i)``, still concave (the Schur
complement is matrix-concave in ``F`` and log det is concave and
increasing).  Any k-set is a feasible ``z``, so the relaxed optimum
bounds the best k-set from above.  The relaxed optimum is not needed
exactly: at any feasible ``z`` concavity gives the certified bound
``f(z) + max_s ∇f(z)·(s − z)`` (the Frank–Wolfe gap, a sort of the
gradient), so the relaxation is solved on a small support by Newton's method
on a log barrier and the support grown by the candidates of largest
gradient until that gap is small (column generation).
"""

from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass

import numpy as np

from observa.analysis.placement.criteria import RIDGE, Problem

#: A swap or a refinement step must gain this much (relative) to count.
GAIN_TOL = 1e-10
MAX_SWAP_PASSES = 20
#: At most this many candidate sets for an exhaustive search.
MAX_EXHAUSTIVE = 200_000
#: Bytes of one exhaustive batch's informations (the Schur complements take a
#: few times more): a window's 200 columns made 4,096 sets 1.3 GB.
BATCH_BYTES = 16e6


def greedy(problem: Problem, k: int, repeat: bool = False) -> list:
    """``k`` candidates chosen one at a time, each the best addition.

    For ``d`` the evaluation is lazy (Minoux): a candidate's last gain is an
    upper bound of its next one when gains diminish, as they do for the log
    det of the whole information; with nuisance states that is a heuristic,
    and the swaps that follow check every exchange.  ``a`` and ``e`` are
    evaluated for every candidate at each step.  ``repeat``: a candidate may
    be taken more than once (a part without a position).
    """
    C = len(problem.info)
    F = problem.base.copy()
    chosen: list = []
    current = float(problem.value(F))
    gains = problem.value(F[None] + problem.info) - current
    if problem.criterion != "d":
        for _ in range(k):
            vals = problem.value(F[None] + problem.info)
            if not repeat:
                vals[chosen] = -np.inf
            best = int(np.argmax(vals))
            chosen.append(best)
            F = F + problem.info[best]
        return chosen
    heap = [(-g, i) for i, g in enumerate(gains)]
    heapq.heapify(heap)
    for _ in range(min(k, C) if not repeat else k):
        while True:
            _, i = heapq.heappop(heap)
            fresh = float(problem.value(F + problem.info[i])) - current
            if not heap or fresh >= -heap[0][0] - GAIN_TOL * max(1.0, abs(current)):
                break
            heapq.heappush(heap, (-fresh, i))
        chosen.append(i)
        F = F + problem.info[i]
        current += fresh
        if repeat:
            heapq.heappush(heap, (-fresh, i))
    return chosen


def swaps(problem: Problem, chosen: list, repeat: bool = False) -> list:
    """Exchange one chosen candidate for another while the criterion gains."""
    chosen = list(chosen)
    best_value = problem.of(chosen)
    for _ in range(MAX_SWAP_PASSES):
        improved = False
        for pos in range(len(chosen)):
            rest = chosen[:pos] + chosen[pos + 1 :]
            F = problem.base + problem.info[rest].sum(axis=0)
            vals = problem.value(F[None] + problem.info)
            if not repeat:
                vals[rest] = -np.inf
            i = int(np.argmax(vals))
            if vals[i] > best_value + GAIN_TOL * max(1.0, abs(best_value)):
                chosen[pos], best_value, improved = i, float(vals[i]), True
        if not improved:
            break
    return chosen


def choose(problem: Problem, k: int, repeat: bool = False) -> tuple:
    """``(chosen, relaxation or None)``: greedy then swaps; for ``d`` also
    swaps from the relaxation's ``k`` heaviest weights (Joshi and Boyd's
    rounding, then local exchanges), the better set kept, and the
    relaxation itself (its bound is the gap's denominator)."""
    chosen = swaps(problem, greedy(problem, k, repeat), repeat)
    if problem.criterion != "d" or not k:
        return chosen, None
    relaxed = relaxation(problem, k, upper=float(k) if repeat else 1.0, start=chosen)
    if not repeat:
        rounded = swaps(problem, [int(i) for i in np.argsort(-relaxed.z, kind="stable")[:k]])
        if problem.of(rounded) > problem.of(chosen) + GAIN_TOL * max(1.0, abs(problem.of(chosen))):
            chosen = rounded
    return chosen, relaxed


def exhaustive(problem: Problem, k: int, batch: int = 4096) -> tuple:
    """``(best set, its value)`` over every k-set of distinct candidates,
    a batch of sets at a time (at most :data:`BATCH_BYTES` of informations)."""
    C, n = len(problem.info), problem.info.shape[-1]
    from math import comb

    batch = max(1, min(batch, int(BATCH_BYTES / (8 * n * n))))

    if comb(C, k) > MAX_EXHAUSTIVE:
        raise ValueError(f"{comb(C, k)} sets: too many for an exhaustive search")
    best, best_value = None, -np.inf
    sets = itertools.combinations(range(C), k)
    while True:
        chunk = list(itertools.islice(sets, batch))
        if not chunk:
            break
        idx = np.array(chunk)
        vals = problem.value(problem.base[None] + problem.info[idx].sum(axis=1))
        j = int(np.argmax(vals))
        if vals[j] > best_value:
            best, best_value = tuple(int(v) for v in idx[j]), float(vals[j])
    return best, best_value


def refine(problem: Problem, positions: np.ndarray, information, box, steps: int = 40) -> tuple:
    """Projected gradient ascent of the criterion over the chosen points,
    inside the box (central-difference gradient, backtracking step).

    ``information(P)`` gives the whole information with the sensors at the
    points ``P`` ``(k, 3)``; returns ``(positions, value)``.
    """
    lo, hi = np.array(box[0], float), np.array(box[1], float)
    extent = float((hi - lo).max())
    P = np.clip(np.array(positions, float), lo, hi)

    def value(P):
        return float(problem.value(information(P)))

    current = value(P)
    step = 0.1 * extent
    h = 1e-6 * extent
    for _ in range(steps):
        grad = np.zeros_like(P)
        for i in range(len(P)):
            for c in range(3):
                up, down = P.copy(), P.copy()
                up[i, c] += h
                down[i, c] -= h
                grad[i, c] = (value(up) - value(down)) / (2 * h)
        norm = np.linalg.norm(grad)
        if not np.isfinite(norm) or norm == 0:
            break
        moved = False
        while step > 1e-6 * extent:
            trial = np.clip(P + step * grad / norm, lo, hi)
            v = value(trial)
            if v > current + GAIN_TOL * max(1.0, abs(current)):
                P, current, moved = trial, v, True
                step *= 1.5
                break
            step /= 2
        if not moved:
            break
    return P, current


@dataclass(frozen=True)
class Relaxation:
    """The relaxation's answer: weights ``z`` (zero off the support), the
    relaxed ``log det S`` there, and a certified upper bound on every k-set.

    ``bound`` is ``value`` plus the Frank–Wolfe gap at ``z`` (for a concave
    ``f`` over the polytope, ``f(s) <= f(z) + ∇f(z)·(s − z)`` for every
    feasible ``s``), taken over every candidate, or the barrier's duality
    gap when that is smaller and the support holds every candidate;
    ``bound - value`` is at most ``tol`` unless ``rounds`` reached
    :data:`MAX_ROUNDS` (the bound is valid either way, only looser).
    """

    z: np.ndarray
    value: float
    bound: float
    newton_steps: int
    rounds: int = 1
    support: int = 0
    tol: float = 0.0


#: The certified bound stops at this many nats per target above the relaxed
#: value: the reported bound gap (n-th root) moves by at most 1e-4 of itself.
BOUND_TOL = 1e-4
#: Rounds of column generation at most (the bound is certified each round).
MAX_ROUNDS = 30
#: Candidates in the first support besides the start set, and added a round.
FIRST_SUPPORT = 48
ADD_PER_ROUND = 24


def value_gradient(problem: Problem, z: np.ndarray) -> tuple:
    """``(f, ∇f)`` of ``f(z) = log det S(F₀ + Σ z_i F_i)`` (scaled states, with
    the ridge; add ``2 Σ log scale`` for SI units) over every candidate:
    ``∂f/∂z_i = tr(G_i B G_iᵀ)`` with ``B = Q_{:t} P⁻¹ Q_{t:}``, ``Q = F⁻¹``,
    ``P = Q_tt``; ``B = U Uᵀ`` has the targets' rank, so the gradient is
    ``|G_i U|²``: ``O(C r n k)``."""
    t_idx = list(problem.targets)
    n = problem.base.shape[0]
    F = problem.base + np.einsum("c,cij->ij", z, problem.info) + RIDGE * np.eye(n)
    Q = np.linalg.inv(F)
    Q = (Q + Q.T) / 2
    P = Q[np.ix_(t_idx, t_idx)]
    f = -np.linalg.slogdet(P)[1]
    GU = problem.rows @ target_root(Q, P, t_idx)
    return float(f), (GU * GU).sum(axis=(1, 2))


def target_root(Q: np.ndarray, P: np.ndarray, t_idx: list) -> np.ndarray:
    """``U`` with ``U Uᵀ = Q_{:t} P⁻¹ Q_{t:}`` (``n × k``, ``P = Q_tt``)."""
    w, V = np.linalg.eigh(np.linalg.inv(P))
    return Q[:, t_idx] @ (V * np.sqrt(np.clip(w, 0.0, None)))


def linear_max(g: np.ndarray, k: float, upper: float) -> float:
    """``max g·s`` over ``0 <= s <= upper``, ``Σ s = k``: the largest entries
    filled to ``upper`` until ``k`` is spent."""
    full = int(np.floor(k / upper + 1e-12))
    rest = k - full * upper
    top = min(len(g), full + (1 if rest > 1e-12 else 0))
    idx = np.argpartition(-g, top - 1)[:top] if top < len(g) else np.arange(len(g))
    vals = np.sort(g[idx])[::-1]
    return float(upper * vals[:full].sum() + (rest * vals[full] if full < len(vals) else 0.0))


def relaxation(problem: Problem, k: int, upper: float = 1.0, start=(), tol: float | None = None,
               first: int = FIRST_SUPPORT, grow: int = ADD_PER_ROUND) -> Relaxation:  # fmt: skip
    """Joshi and Boyd's relaxation of choosing ``k`` candidates for the ``d``
    criterion, by column generation: the relaxation restricted to a support
    (``start``, the chosen set, and the candidates with the largest
    gradient) is solved by :func:`barrier`; the Frank–Wolfe gap over every
    candidate certifies the bound and names the candidates to add, until the
    gap is below ``tol`` nats (default :data:`BOUND_TOL` per target).
    ``upper``: the most copies of one candidate (1, or k for a part without
    a position); ``first``, ``grow``: candidates in the first support besides
    ``start``, and added a round."""
    C = len(problem.info)
    const = 2 * np.log(problem.scale[list(problem.targets)]).sum()
    tol = BOUND_TOL * len(problem.targets) if tol is None else tol
    if k / C >= upper * (1 - 1e-12):  # the only feasible weights: every candidate at its most
        F = problem.base + upper * problem.info.sum(axis=0)
        value = float(problem.value(F))
        return Relaxation(np.full(C, float(upper)), value, value, 0, 0, C, tol)
    _, g = value_gradient(problem, np.full(C, k / C))
    support = _grow(list(dict.fromkeys(int(i) for i in start)), g, first, k, upper)
    best = None
    steps = 0
    for rounds in range(1, MAX_ROUNDS + 1):
        zs, barrier_gap, used = barrier(problem, k, upper, np.array(support), tol / 2)
        steps += used
        z = np.zeros(C)
        z[support] = zs
        f, g = value_gradient(problem, z)
        gap = linear_max(g, k, upper) - float(g @ z)
        if len(support) == C:
            gap = min(gap, barrier_gap)
        if best is None or f + gap < best[1] + best[2]:
            best = (z, f, max(gap, 0.0))
        if gap <= tol or len(support) == C:
            break
        support = _grow(support, g, grow, k, upper)
    z, f, gap = best
    return Relaxation(z, float(f + const), float(f + const + gap), steps, rounds, len(support), tol)


def _grow(support: list, g: np.ndarray, m: int, k: float, upper: float) -> list:
    """``support`` with the ``m`` candidates of largest gradient outside it,
    and at least enough that ``k`` fits strictly inside the caps."""
    inside = np.zeros(len(g), bool)
    inside[support] = True
    order = [int(i) for i in np.argsort(-g, kind="stable") if not inside[i]]
    need = max(m, int(np.floor(k / upper)) + 2 - len(support))
    return sorted(support + order[:need])


def hessian_by_rows(Gall: np.ndarray, info: np.ndarray, Q: np.ndarray, B: np.ndarray) -> np.ndarray:
    """The barrier's Hessian of ``-log det P`` in the weights, from the rows:
    ``X = G Q Gᵀ``, ``Y = G B Gᵀ`` and each candidate pair's block sums of
    ``-2 X∘Y + Y∘Y``: ``(C r)²`` entries (a window of 30 samples of 90
    candidates made 8,100 × 8,100 matrices).  The check of :func:`low_rank_parts`."""
    C = len(info)
    r = len(Gall) // C
    X = Gall @ Q @ Gall.T
    Y = Gall @ B @ Gall.T
    return (-2 * X * Y + Y * Y).reshape(C, r, C, r).sum(axis=(1, 3))


def low_rank_parts(info: np.ndarray, Q: np.ndarray, U: np.ndarray) -> tuple:
    """``(gradient, Hessian)`` of ``-log det P`` in the weights, with
    ``B = U Uᵀ`` (rank: the targets).  With ``A_c = G_cᵀ G_c``, over the rows
    ``i`` of candidate ``c`` and ``j`` of ``d``: ``Σ X_ij Y_ij = tr((A_c U)ᵀ Q
    (A_d U))`` and ``Σ Y_ij² = tr(S_c S_d)``, ``S_c = Uᵀ A_c U``; the gradient
    is ``tr S_c``.  ``C n² k`` work instead of :func:`hessian_by_rows`'s
    ``(C r)² n``.

    >>> rng = np.random.default_rng(0)
    >>> G = rng.normal(size=(4, 3, 5))
    >>> A = np.einsum("cri,crj->cij", G, G)
    >>> M = rng.normal(size=(5, 5)); Q = M @ M.T; U = Q[:, :2]
    >>> g, H = low_rank_parts(A, Q, U)
    >>> bool(np.allclose(H, hessian_by_rows(G.reshape(12, 5), A, Q, U @ U.T)))
    True
    """
    C = len(info)
    R = info @ U  # (C, n, k)
    S = np.swapaxes(R, 1, 2) @ U  # (C, k, k): Uᵀ A_c U
    T = Q @ R
    Hxy = R.reshape(C, -1) @ T.reshape(C, -1).T
    Hyy = S.reshape(C, -1) @ np.swapaxes(S, 1, 2).reshape(C, -1).T
    return np.trace(S, axis1=1, axis2=2), -2 * Hxy + Hyy


def barrier(problem: Problem, k: int, upper: float, idx: np.ndarray, gap_tol: float) -> tuple:
    """``(z, duality gap, Newton steps)``: the relaxation restricted to the
    candidates ``idx`` by Newton's method on ``t·f(z) + Σ log z_i + log(upper −
    z_i)`` with ``Σ z_i = k``, ``t`` raised twenty-fold until the barrier's
    duality gap ``2C/t`` is below ``gap_tol`` nats."""
    G = problem.rows[idx]
    info = problem.info[idx]
    C, r, n = G.shape
    t_idx = list(problem.targets)
    z = np.full(C, k / C)

    def parts(z, need_hessian):
        F = problem.base + np.einsum("c,cij->ij", z, info) + RIDGE * np.eye(n)
        Q = np.linalg.inv(F)
        Q = (Q + Q.T) / 2
        P = Q[np.ix_(t_idx, t_idx)]
        logdetP = np.linalg.slogdet(P)[1]
        f = -logdetP
        if need_hessian is None:  # the line search needs the value alone
            return f, None, None
        # B = Q_t P⁻¹ Q_tᵀ = U Uᵀ: rank of the targets, so the sums over rows shrink to k × k traces
        grad, Hf = low_rank_parts(info, Q, target_root(Q, P, t_idx))
        return f, grad, (Hf if need_hessian else None)

    def phi(z, t):
        f = parts(z, None)[0]
        return t * f + np.log(z).sum() + np.log(upper - z).sum()

    t = max(1.0, 2 * C / 10.0)
    steps = 0
    while True:
        for _ in range(50):
            _, g, Hf = parts(z, True)
            steps += 1
            grad = t * g + 1 / z - 1 / (upper - z)
            H = t * Hf - np.diag(1 / z**2 + 1 / (upper - z) ** 2)
            # Newton step on the plane sum z = k: [H 1; 1' 0] [dz; w] = [-grad; 0]
            K = np.zeros((C + 1, C + 1))
            K[:C, :C], K[:C, C], K[C, :C] = H, 1.0, 1.0
            rhs = np.concatenate([-grad, [0.0]])
            try:
                dz = np.linalg.solve(K, rhs)[:C]
            except np.linalg.LinAlgError:
                dz = np.linalg.lstsq(K, rhs, rcond=None)[0][:C]
            decrement = float(-dz @ H @ dz)
            if decrement / 2 < 1e-9:
                break
            s = 1.0
            neg, pos = dz < 0, dz > 0
            if neg.any():
                s = min(s, 0.99 * float(np.min(-z[neg] / dz[neg])))
            if pos.any():
                s = min(s, 0.99 * float(np.min((upper - z[pos]) / dz[pos])))
            base_phi = phi(z, t)
            slope = float(grad @ dz)
            while s > 1e-12 and phi(z + s * dz, t) < base_phi + 0.25 * s * slope:
                s /= 2
            z = z + s * dz
        if 2 * C / t < gap_tol:
            break
        t *= 20
    return z, 2 * C / t, steps
