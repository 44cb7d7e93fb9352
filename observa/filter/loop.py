"""The filter's loop, compiled: a whole run over a recording in one call.

The motion step and the measurement function are the physical model's
compiled kernels (:mod:`observa.model.kernels`), inlined here; what is the
filter's own lives here: the process noise of one step, the covariance's
propagation, the updates, and the loop over the samples
(:func:`run_filter`), which :mod:`observa.filter.ekf` calls.  Compiled with
the same options and for the same reasons (see the kernels' notes);
:func:`ready` compiles a command's kernels up front, saying so on stderr
when numba's cache lacks them.
"""

from __future__ import annotations

import math

import numpy as np

from observa.model import kernels
from observa.model.compiling import A1, A2, compile_ahead, forget_stale
from observa.model.compiling import inner as _inner
from observa.model.compiling import jit as _jit
from observa.model.kernels import (
    mul,
    transpose,
    rotation,
    euler_to_body,
    body_to_euler,
    so3_exp,
    so3_log,
    zyx,
    error_motion_into,
    error_ideal_into,
    error_measure_into,
    reset_jacobian,
)

@_inner
def _noise_into(Q, dt, q_a, q_alpha, q_bias, floor):
    """``Q`` of one step of the white-jerk model: see :func:`observa.filter.ekf.process_noise`;
    ``q_bias``: the random-walk intensity of each bias (the states after the 18)."""
    n = Q.shape[0]
    for i in range(n):
        for j in range(n):
            Q[i, j] = 0.0
        Q[i, i] = floor * dt + (q_bias[i - 18] * dt if i >= 18 else 0.0)
    a5, a4, a3, a2 = q_a * (dt**5 / 20), q_a * (dt**4 / 8), q_a * (dt**3 / 6), q_a * (dt**2 / 2)
    for axis in range(3):
        p, v, a = axis, 3 + axis, 6 + axis
        Q[p, p] += a5
        Q[p, v] += a4
        Q[p, a] += a3
        Q[v, p] += a4
        Q[v, v] += q_a * (dt**3 / 3)
        Q[v, a] += a2
        Q[a, p] += a3
        Q[a, v] += a2
        Q[a, a] += q_a * dt
        w, al = 12 + axis, 15 + axis
        Q[w, w] += q_alpha * (dt**3 / 3)
        Q[w, al] += q_alpha * (dt**2 / 2)
        Q[al, w] += q_alpha * (dt**2 / 2)
        Q[al, al] += q_alpha * dt


@_inner
def _propagate_into(F, P, Q, FP, out):
    """``out = F P F^T + Q``, symmetric (``FP`` work space)."""
    n = P.shape[0]
    for i in range(n):
        for j in range(n):
            FP[i, j] = 0.0
        for k in range(n):
            a = F[i, k]
            if a != 0.0:
                for j in range(n):
                    FP[i, j] += a * P[k, j]
    for i in range(n):
        for j in range(i, n):
            s = Q[i, j]
            for k in range(n):
                s += FP[i, k] * F[j, k]
            out[i, j] = s
            out[j, i] = s


@_inner
def _sequential_into(x, P, y, lin, r, H, Ph):
    """The readings one at a time, in place: ``y`` holds ``z - h(lin)``, and
    reading ``i`` enters with innovation ``y_i - H_i (x - lin)`` at the
    current ``x``.  With a diagonal noise covariance this is the batch
    update of a linearised model to rounding (each scalar update is the
    exact conditioning on one more reading), at ``m n²`` instead of
    ``m² n + m³`` operations.  ``P -= (P h)(P h)^T / s`` is written once per
    pair, so ``P`` stays symmetric.  Returns False when an innovation
    variance is not positive.  A reading that is not a number (a
    rangefinder whose ray misses the floor) is no reading: it is skipped.
    ``Ph`` (n): work space."""
    n, m = P.shape[0], H.shape[0]
    for i in range(m):
        e = y[i]
        if not math.isfinite(e):
            continue
        for j in range(n):
            a = H[i, j]
            if a != 0.0:
                e -= a * (x[j] - lin[j])
        s = r[i]
        for a_ in range(n):
            t = 0.0
            for j in range(n):
                h = H[i, j]
                if h != 0.0:
                    t += P[a_, j] * h
            Ph[a_] = t
        for j in range(n):
            h = H[i, j]
            if h != 0.0:
                s += h * Ph[j]
        if not s > 0.0:
            return False
        c = 1.0 / s
        for a_ in range(n):
            x[a_] += Ph[a_] * c * e
            for b in range(a_, n):
                v = P[a_, b] - Ph[a_] * Ph[b] * c
                P[a_, b] = v
                P[b, a_] = v
    return True


@_inner
def _joseph_into(x, P, y, r, H, HP, S, L, IKHt, A, x_new, P_new):
    """Kalman update with innovation ``y``, diagonal noise variances ``r``
    and Jacobian ``H`` into ``x_new`` and ``P_new``; Joseph form
    ``(I-KH) P (I-KH)^T + K R K^T``, symmetric.  ``S`` is solved by Cholesky;
    returns False (and writes nothing) when it is not positive definite.
    Products with ``H`` put it on the left, where its zeros are skipped.
    ``HP`` (m x n), ``S``, ``L`` (m x m), ``IKHt`` and ``A`` (n x n): work space."""
    n, m = P.shape[0], H.shape[0]
    for i in range(m):  # HP = H P = (P H^T)^T, as P is symmetric
        for j in range(n):
            HP[i, j] = 0.0
        for k in range(n):
            a = H[i, k]
            if a != 0.0:
                for j in range(n):
                    HP[i, j] += a * P[k, j]
    for i in range(m):  # S = H (HP)^T + diag(r)
        for j in range(m):
            s = 0.0
            for k in range(n):
                a = H[i, k]
                if a != 0.0:
                    s += a * HP[j, k]
            S[i, j] = s
    for j in range(m):  # Cholesky: S = L L^T
        S[j, j] += r[j]
        d = S[j, j]
        for k in range(j):
            d -= L[j, k] * L[j, k]
        if not d > 0.0:
            return False
        d = math.sqrt(d)
        L[j, j] = d
        for i in range(j + 1, m):
            s = S[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = s / d
    Kt = HP  # solve S K^T = H P in place: L z = HP, then L^T K^T = z, row by row
    for i in range(m):
        for k in range(i):
            c = L[i, k]
            for j in range(n):
                Kt[i, j] -= c * Kt[k, j]
        c = 1.0 / L[i, i]
        for j in range(n):
            Kt[i, j] *= c
    for i in range(m - 1, -1, -1):
        for k in range(i + 1, m):
            c = L[k, i]
            for j in range(n):
                Kt[i, j] -= c * Kt[k, j]
        c = 1.0 / L[i, i]
        for j in range(n):
            Kt[i, j] *= c
    for i in range(n):
        s = x[i]
        for k in range(m):
            s += Kt[k, i] * y[k]
        x_new[i] = s
    for i in range(n):  # IKHt = (I - K H)^T = I - H^T K^T
        for j in range(n):
            IKHt[i, j] = 0.0
        for k in range(m):
            a = H[k, i]
            if a != 0.0:
                for j in range(n):
                    IKHt[i, j] -= a * Kt[k, j]
        IKHt[i, i] += 1.0
    for i in range(n):  # A = P IKHt = ((I - K H) P)^T
        for j in range(n):
            A[i, j] = 0.0
        for k in range(n):
            a = P[i, k]
            if a != 0.0:
                for j in range(n):
                    A[i, j] += a * IKHt[k, j]
    for i in range(n):  # P_new = IKHt^T A, then + (K R) K^T
        for j in range(n):
            P_new[i, j] = 0.0
        for k in range(n):
            a = IKHt[k, i]
            if a != 0.0:
                for j in range(n):
                    P_new[i, j] += a * A[k, j]
    for i in range(n):
        for j in range(n):
            A[i, j] = 0.0
        for k in range(m):
            a = Kt[k, i] * r[k]
            if a != 0.0:
                for j in range(n):
                    A[i, j] += a * Kt[k, j]
        for j in range(n):
            P_new[i, j] += A[i, j]
    for i in range(n):
        for j in range(i + 1, n):
            s = 0.5 * (P_new[i, j] + P_new[j, i])
            P_new[i, j] = s
            P_new[j, i] = s
    return True


@_inner
def turn_attitude(P, A):
    """``P <- T P T^T`` with ``T`` the identity but ``A`` on the attitude block."""
    n = P.shape[0]
    for j in range(n):
        f0, f1, f2 = P[9, j], P[10, j], P[11, j]
        P[9, j] = A[0] * f0 + A[1] * f1 + A[2] * f2
        P[10, j] = A[3] * f0 + A[4] * f1 + A[5] * f2
        P[11, j] = A[6] * f0 + A[7] * f1 + A[8] * f2
    for i in range(n):
        f0, f1, f2 = P[i, 9], P[i, 10], P[i, 11]
        P[i, 9] = A[0] * f0 + A[1] * f1 + A[2] * f2
        P[i, 10] = A[3] * f0 + A[4] * f1 + A[5] * f2
        P[i, 11] = A[6] * f0 + A[7] * f1 + A[8] * f2


@_jit
def process_noise(n, dt, q_a, q_alpha, q_bias, floor):
    """``Q`` of one step of the white-jerk model: see :func:`observa.filter.ekf.process_noise`."""
    Q = np.empty((n, n))
    _noise_into(Q, dt, q_a, q_alpha, q_bias, floor)
    return Q


@_jit
def joseph_update(x, P, y, r, H):
    """``(x, P, ok)`` after the Kalman update (see :func:`_joseph_into`);
    ``(x, P, False)`` unchanged when ``S`` is not positive definite."""
    n, m = P.shape[0], H.shape[0]
    x_new, P_new = np.empty(n), np.empty((n, n))
    ok = _joseph_into(x, P, y, r, H, np.empty((m, n)), np.empty((m, m)), np.zeros((m, m)), np.empty((n, n)),
                      np.empty((n, n)), x_new, P_new)  # fmt: skip
    if not ok:
        return x, P, False
    return x_new, P_new, True


@_jit
def run_filter(times, readings, r, truth, x0, P0, He, Hb, q, q_bias, ideal, read):
    """The filter over a recording: estimates and sigmas per sample, the
    index of the first non-finite sample (``-1``: none) and the last
    covariance.

    An error-state filter on SO(3): it keeps a nominal rotation ``R`` and
    carries the attitude in its covariance as ``dtheta``, ``R_true =
    Exp(dtheta) R``; after each update the estimated ``dtheta`` is folded
    into ``R`` and reset.  So it passes pitch +-90 degrees.  The estimates
    report ``R``'s Z-Y-X angles; ``P0``, the sigmas and the last covariance
    are in the angles (turned by ``d(rpy)/d(dtheta) = E^-1 R^T`` at the estimate,
    or, for the ideal filter, at the truth it is linearised about; singular
    at +-90 degrees, where the state the angles report is not).

    ``ideal`` linearises about ``truth``; ``read=False`` skips the updates
    (a filter that reads nothing).  ``q``: ``(q_a, q_alpha, floor)``
    (``floor`` on ``dtheta``); ``q_bias``: each bias's random-walk
    intensity.  The readings enter one at a time
    (:func:`_sequential_into`), so a step costs in proportion to their
    number.  Every work array is allocated here, once.
    """
    T, n, m = times.shape[0], x0.shape[0], He.shape[0]
    x, P = x0.copy(), P0.copy()
    R = rotation(x0[9], x0[10], x0[11])
    at = truth[0] if ideal else x0  # P0 in the angles at the point the filter is linearised at
    turn_attitude(P, mul(rotation(at[9], at[10], at[11]), euler_to_body(at[9], at[10])))
    x_next, P_next = np.empty(n), np.empty((n, n))
    est, sig = np.empty((T, n)), np.empty((T, n))
    Q, F, FP = np.zeros((n, n)), np.empty((n, n)), np.empty((n, n))
    ref = np.empty(n)
    phi, dphi, hx, H = np.empty(He.shape[1]), np.zeros((He.shape[1], 18)), np.empty(m), np.empty((m, n))
    y, lin, Pq, dx, zero = np.empty(m), np.empty(n), np.empty(n), np.empty(n), np.zeros(n)
    dt_prev = -1.0
    bad = -1
    for k in range(T):
        if k:
            dt = times[k] - times[k - 1]
            if abs(dt - dt_prev) > 1e-9 * dt:  # sample clocks jitter by rounding
                _noise_into(Q, dt, q[0], q[1], q_bias, q[2])
                dt_prev = dt
            if ideal:  # the error about the truth, stepped by F at the truth
                for i in range(n):
                    dx[i] = x[i] - truth[k - 1, i]
                Rt = rotation(truth[k - 1, 9], truth[k - 1, 10], truth[k - 1, 11])
                dx[9], dx[10], dx[11] = so3_log(mul(R, transpose(Rt)))
                Rref = error_ideal_into(truth[k - 1], truth[k], dt, ref, F)
                for i in range(n):  # x = f(truth) + F (x - truth)
                    s = 0.0
                    for j in range(n):
                        s += F[i, j] * dx[j]
                    x_next[i] = ref[i] + s
                R = mul(so3_exp(x_next[9] - ref[9], x_next[10] - ref[10], x_next[11] - ref[11])[0], Rref)
                x_next[9], x_next[10], x_next[11] = zyx(R)
            else:
                R = error_motion_into(x, R, dt, 0.5 * dt, 0.5 * dt * dt, x_next, F)
            x, x_next = x_next, x
            _propagate_into(F, P, Q, FP, P_next)
            P, P_next = P_next, P
        if read:
            if ideal:  # linearised at the truth: the estimate's error about it
                for i in range(n):
                    lin[i] = truth[k, i]
                    dx[i] = x[i] - lin[i]
                Rl = rotation(truth[k, 9], truth[k, 10], truth[k, 11])
                dx[9], dx[10], dx[11] = so3_log(mul(R, transpose(Rl)))
            else:
                for i in range(n):
                    lin[i] = x[i]
                    dx[i] = 0.0
                Rl = R
            error_measure_into(lin, Rl, He, Hb, phi, dphi, hx, H)
            for i in range(m):
                y[i] = readings[k, i] - hx[i]
            if not _sequential_into(dx, P, y, zero, r, H, Pq):
                bad = k
                break
            for i in range(n):  # fold the error into the estimate, and reset it
                x[i] = lin[i] + dx[i]
            R = mul(so3_exp(dx[9], dx[10], dx[11])[0], Rl)
            x[9], x[10], x[11] = zyx(R)
            if not ideal:  # (about the truth the error's coordinates do not move)
                turn_attitude(P, reset_jacobian(dx[9], dx[10], dx[11]))
        total = 0.0
        for i in range(n):
            total += x[i] + P[i, i]
        if not math.isfinite(total):  # a NaN or inf anywhere in x or diag(P)
            bad = k
            break
        at = truth[k] if ideal else x
        G = mul(body_to_euler(at[9], at[10]), transpose(rotation(at[9], at[10], at[11])))
        for i in range(n):
            est[k, i] = x[i]
            sig[k, i] = math.sqrt(max(P[i, i], 0.0))
        for i in range(3):  # the angles' sigmas: G P G^T on the attitude block
            s = 0.0
            for a_ in range(3):
                for b in range(3):
                    s += G[3 * i + a_] * P[9 + a_, 9 + b] * G[3 * i + b]
            sig[k, 9 + i] = math.sqrt(max(s, 0.0))
    if bad >= 0:
        for k in range(bad, T):
            for i in range(n):
                est[k, i] = np.nan
                sig[k, i] = np.inf
    else:
        at = truth[T - 1] if ideal else x
        turn_attitude(P, mul(body_to_euler(at[9], at[10]), transpose(rotation(at[9], at[10], at[11]))))
    return est, sig, bad, P


# -- compiling up front --------------------------------------------------------------

#: What each command needs compiled (the argument types as the Python callers
#: pass them), and about how many seconds each takes to compile on an idle
#: 2-core machine; the physical model's kernels come first, in the same notice.
_GROUPS = {
    "filter": ((run_filter, (A1, A2, A1, A2, A1, A2, A2, A2, A1, A1, "boolean", "boolean"), 3.2),),
    "stepped": ((process_noise, ("int64", "float64", "float64", "float64", A1, "float64"), 0.3),
                (joseph_update, (A1, A2, A1, A1, A2), 1.3)) + kernels.STEPS,
}  # fmt: skip
_ready: set = set()


def ready(need: str) -> None:
    """Compile (or load from the cache) the physical model's kernels and what
    ``need`` adds (``"filter"``: the compiled loop; ``"stepped"``: the steps
    a loop stepped from Python calls), with one notice on stderr when the
    cache lacks any (:func:`observa.model.compiling.compile_ahead`)."""
    if need not in _ready:
        compile_ahead(kernels.MODEL + _GROUPS[need], "the filter", lock_at=kernels.h_and_jacobian)
        _ready.add(need)


forget_stale(run_filter, "loop", (__file__, *kernels.source_files()))
