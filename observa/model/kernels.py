"""The motion model, the measurement function and the filter loop, compiled.

A 21-state EKF step is some twenty products and one solve of matrices of
about 20 x 20; in numpy each costs a microsecond of call overhead or more
(``inv`` of 22 x 22: 15-20 us), so a Python loop spends its time calling,
not computing.  These functions are compiled with numba (``cache=True``: the
first run of an installation compiles them, later runs load them) and are
the only implementation: :mod:`observa.model.physical` and :mod:`observa.filter.ekf` call
them from Python, and the filter loop calls them compiled.

Small dense products are plain loops; numba's ``@`` would need SciPy's BLAS,
a dependency this does not justify.  numpy's error model: a division by
zero (``1/cos(pitch)`` at the chart's singularity) gives inf or NaN, which
the loop reports as divergence, not an exception; it also compiles about a
third faster.  The state layout is fixed: the 18
kinematic states (:data:`observa.model.physical.KINEMATIC`), then the biases.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from observa.model import _features
from observa.model.kinematics import rotation_zyx_rad

_jit = njit(cache=True, fastmath={"reassoc", "contract"}, error_model="numpy")

features_into = _jit(_features.features_into)
rotation = _jit(rotation_zyx_rad)


@_jit
def mm(A, B):
    """``A @ B`` for small matrices (skips the zeros of ``A``)."""
    n, k = A.shape
    m = B.shape[1]
    out = np.zeros((n, m))
    for i in range(n):
        for l in range(k):
            a = A[i, l]
            if a != 0.0:
                for j in range(m):
                    out[i, j] += a * B[l, j]
    return out


@_jit
def skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


@_jit
def euler_to_body(roll, pitch):
    """``E`` with ``w_body = E @ (roll', pitch', yaw')`` for Z-Y-X angles."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    return np.array([[1.0, 0.0, -sp], [0.0, cr, sr * cp], [0.0, -sr, cr * cp]])


@_jit
def body_to_euler(roll, pitch):
    """``E^-1`` in closed form (singular at pitch = +-90 degrees)."""
    cr, sr, cp, tp = math.cos(roll), math.sin(roll), math.cos(pitch), math.tan(pitch)
    return np.array([[1.0, sr * tp, cr * tp], [0.0, cr, -sr], [0.0, sr / cp, cr / cp]])


@_jit
def zyx_angles(R):
    """Z-Y-X angles (radians) of a rotation matrix."""
    return np.array(
        [math.atan2(R[2, 1], R[2, 2]), -math.asin(min(1.0, max(-1.0, R[2, 0]))), math.atan2(R[1, 0], R[0, 0])]
    )


@_jit
def so3_exp(phi):
    """``(Exp(phi), J_r(phi))``: the rotation of the vector ``phi`` and its
    right Jacobian, with series near zero."""
    theta = math.sqrt(phi[0] ** 2 + phi[1] ** 2 + phi[2] ** 2)
    K = skew(phi)
    if theta < 1e-5:
        a, b, c = 1.0 - theta**2 / 6, 0.5 - theta**2 / 24, 1 / 6 - theta**2 / 120
    else:
        a = math.sin(theta) / theta
        b = (1 - math.cos(theta)) / theta**2
        c = (theta - math.sin(theta)) / theta**3
    K2 = mm(K, K)
    return np.eye(3) + a * K + b * K2, np.eye(3) - b * K + c * K2


@_jit
def motion_step(x, dt, euler):
    """The discrete motion model and its exact Jacobian: see
    :func:`observa.model.physical.motion_step`."""
    n = x.shape[0]
    new = x.copy()
    h2 = 0.0 if euler else 0.5 * dt * dt
    turn = np.empty(3)
    for i in range(3):
        new[i] = x[i] + dt * x[3 + i] + h2 * x[6 + i]
        new[3 + i] = x[3 + i] + dt * x[6 + i]
        new[12 + i] = x[12 + i] + dt * x[15 + i]
        turn[i] = dt * x[12 + i] if euler else dt * (x[12 + i] + 0.5 * dt * x[15 + i])
    Exp, Jr = so3_exp(turn)
    new[9:12] = zyx_angles(mm(rotation(x[9], x[10], x[11]), Exp))
    F = np.eye(n)
    for i in range(3):
        F[i, i + 3] = dt
        F[i, i + 6] = h2
        F[i + 3, i + 6] = dt
        F[i + 12, i + 15] = dt
    # Body-frame perturbations: d(theta') = Exp^T E d(rpy) + Jr d(phi);
    # back to angles through E(rpy')^-1.
    E_inv_next = body_to_euler(new[9], new[10])
    A = mm(mm(E_inv_next, Exp.T.copy()), euler_to_body(x[9], x[10]))
    B = mm(E_inv_next, Jr)
    for i in range(3):
        for j in range(3):
            F[9 + i, 9 + j] = A[i, j]
            F[9 + i, 12 + j] = B[i, j] * dt
            F[9 + i, 15 + j] = 0.0 if euler else B[i, j] * h2
    return new, F


@_jit
def ideal_transition(before, after, dt):
    """``(f(before), F)`` for the filter linearised about the true trajectory,
    with the step's process noise held in the body frame: see
    :func:`observa.filter.ekf.ideal_transition`."""
    ref, F = motion_step(before, dt, False)
    RE = mm(rotation(before[9], before[10], before[11]), euler_to_body(before[9], before[10]))
    for i in (0, 3, 6):  # p, v, a
        F[i : i + 3, 9:12] -= mm(skew(after[i : i + 3] - ref[i : i + 3]), RE)
    # the attitude's own residual, R_after = R_ref D, likewise held in the body frame
    D = mm(rotation(ref[9], ref[10], ref[11]).T.copy(), rotation(after[9], after[10], after[11]))
    M = mm(mm(body_to_euler(after[9], after[10]), D.T.copy()), euler_to_body(ref[9], ref[10]))
    F[9:12] = mm(M, F[9:12].copy())
    return ref, F


@_jit
def h_and_jacobian(x, He, Hb):
    """``h = He phi(x) + Hb b`` and ``dh/dx = [He dphi/dx, Hb]``."""
    phi = np.empty(He.shape[1])
    dphi = np.zeros((He.shape[1], 18))
    features_into(x, phi, dphi)
    m, nf, nb = He.shape[0], He.shape[1], Hb.shape[1]
    h = np.zeros(m)
    H = np.zeros((m, 18 + nb))
    for i in range(m):
        s = 0.0
        for k in range(nf):
            c = He[i, k]
            if c != 0.0:
                s += c * phi[k]
                for j in range(18):
                    H[i, j] += c * dphi[k, j]
        for b in range(nb):
            s += Hb[i, b] * x[18 + b]
            H[i, 18 + b] = Hb[i, b]
        h[i] = s
    return h, H


@_jit
def process_noise(n, dt, q_a, q_alpha, q_bias, floor):
    """``Q`` of one step of the white-jerk model: see :func:`observa.filter.ekf.process_noise`."""
    Q = np.zeros((n, n))
    for i in range(n):
        Q[i, i] = floor * dt + (q_bias * dt if i >= 18 else 0.0)
    c3 = np.array([[dt**5 / 20, dt**4 / 8, dt**3 / 6], [dt**4 / 8, dt**3 / 3, dt**2 / 2],
                   [dt**3 / 6, dt**2 / 2, dt]])  # fmt: skip
    c2 = np.array([[dt**3 / 3, dt**2 / 2], [dt**2 / 2, dt]])
    for axis in range(3):
        chain = (axis, 3 + axis, 6 + axis)  # p, v, a
        for r in range(3):
            for c in range(3):
                Q[chain[r], chain[c]] += q_a * c3[r, c]
        spin = (12 + axis, 15 + axis)  # w, alpha
        for r in range(2):
            for c in range(2):
                Q[spin[r], spin[c]] += q_alpha * c2[r, c]
    return Q


@_jit
def _propagate(F, P, Q):
    """``F P F^T + Q``, symmetric."""
    FP = mm(F, P)
    n = P.shape[0]
    out = np.empty((n, n))
    for i in range(n):
        for j in range(i, n):
            s = Q[i, j]
            for k in range(n):
                s += FP[i, k] * F[j, k]
            out[i, j] = s
            out[j, i] = s
    return out


@_jit
def _substitute(L, X, transposed):
    """Solve ``L Y = X`` (or ``L^T Y = X``) in place, ``L`` lower triangular,
    row by row (each row of ``X`` a contiguous run)."""
    m, n = X.shape
    for step in range(m):
        i = m - 1 - step if transposed else step
        for k in range(i + 1, m) if transposed else range(i):
            c = L[k, i] if transposed else L[i, k]
            for j in range(n):
                X[i, j] -= c * X[k, j]
        c = 1.0 / L[i, i]
        for j in range(n):
            X[i, j] *= c


@_jit
def joseph_update(x, P, y, r, H):
    """Kalman update with innovation ``y``, diagonal noise variances ``r``
    and Jacobian ``H``; Joseph form ``(I-KH) P (I-KH)^T + K R K^T``,
    symmetric.  ``S`` is solved by Cholesky; returns ``ok=False`` when it is
    not positive definite.  Products with ``H`` put it on the left, where
    :func:`mm` skips its zeros."""
    n, m = P.shape[0], H.shape[0]
    Ht = H.T.copy()
    HP = mm(H, P)  # (P H^T)^T, as P is symmetric
    S = mm(H, HP.T.copy())
    L = np.zeros((m, m))
    for j in range(m):
        S[j, j] += r[j]
        d = S[j, j]
        for k in range(j):
            d -= L[j, k] * L[j, k]
        if not d > 0.0:
            return x, P, False
        d = math.sqrt(d)
        L[j, j] = d
        for i in range(j + 1, m):
            s = S[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = s / d
    Kt = HP  # solve S K^T = H P in place: L z = HP, then L^T K^T = z
    _substitute(L, Kt, False)
    _substitute(L, Kt, True)
    x_new = x.copy()
    for k in range(m):
        c = y[k]
        for i in range(n):
            x_new[i] += Kt[k, i] * c
    IKHt = -mm(Ht, Kt)  # (I - K H)^T
    for i in range(n):
        IKHt[i, i] += 1.0
    A = mm(P, IKHt)  # ((I - K H) P)^T
    KR = Kt.copy()
    for k in range(m):
        for j in range(n):
            KR[k, j] *= r[k]
    P_new = mm(IKHt.T.copy(), A) + mm(KR.T.copy(), Kt)
    for i in range(n):
        for j in range(i + 1, n):
            s = 0.5 * (P_new[i, j] + P_new[j, i])
            P_new[i, j] = s
            P_new[j, i] = s
    return x_new, P_new, True


@_jit
def run_filter(times, readings, r, truth, x0, P0, He, Hb, q, ideal, read):
    """The filter over a recording: estimates and sigmas per sample, the
    index of the first non-finite sample (``-1``: none) and the last
    covariance.

    ``ideal`` linearises about ``truth``; ``read=False`` skips the updates
    (a filter that reads nothing).  ``q``: ``(q_a, q_alpha, q_bias, floor)``.
    """
    T, n = times.shape[0], x0.shape[0]
    x, P = x0.copy(), P0.copy()
    est, sig = np.empty((T, n)), np.empty((T, n))
    dt_prev = -1.0
    Q = np.zeros((n, n))
    for k in range(T):
        if k:
            dt = times[k] - times[k - 1]
            if abs(dt - dt_prev) > 1e-9 * dt:  # sample clocks jitter by rounding
                Q, dt_prev = process_noise(n, dt, q[0], q[1], q[2], q[3]), dt
            if ideal:
                ref, F = ideal_transition(truth[k - 1], truth[k], dt)
                x = ref + _mv(F, x - truth[k - 1])
            else:
                x, F = motion_step(x, dt, False)
            P = _propagate(F, P, Q)
        if read:
            if ideal:
                hx, H = h_and_jacobian(truth[k], He, Hb)
                y = readings[k] - hx - _mv(H, x - truth[k])
            else:
                hx, H = h_and_jacobian(x, He, Hb)
                y = readings[k] - hx
            x, P, ok = joseph_update(x, P, y, r, H)
            if not ok:
                est[k:], sig[k:] = np.nan, np.inf
                return est, sig, k, P
        total = 0.0
        for i in range(n):
            total += x[i] + P[i, i]
        if not math.isfinite(total):  # a NaN or inf anywhere in x or diag(P)
            est[k:], sig[k:] = np.nan, np.inf
            return est, sig, k, P
        for i in range(n):
            est[k, i] = x[i]
            sig[k, i] = math.sqrt(max(P[i, i], 0.0))
    return est, sig, -1, P


@_jit
def _mv(A, v):
    out = np.zeros(A.shape[0])
    for i in range(A.shape[0]):
        s = 0.0
        for j in range(A.shape[1]):
            s += A[i, j] * v[j]
        out[i] = s
    return out
