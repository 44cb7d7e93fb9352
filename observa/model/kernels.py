"""The motion model, the measurement function and the filter loop, compiled.

A 21-state EKF step is some twenty products and one solve of matrices of
about 20 x 20; in numpy each costs a microsecond of call overhead or more
(``inv`` of 22 x 22: 15-20 us), so a Python loop spends its time calling,
not computing.  These functions are compiled with numba (``cache=True``: the
first run of an installation compiles them, later runs load them) and are
the only implementation: :mod:`observa.model.physical` and :mod:`observa.filter.ekf` call
them from Python, and the filter loop calls them compiled.

Written for a short first compile as much as for speed.  Every compiled
caller has LLVM optimise its callees' code again, inside itself, and numba's
small arrays (``np.array([...])``, ``np.eye``, array arithmetic) each bring
allocation and reference-counting code, and a ufunc loop, to optimise.  So
the 3 x 3 rotation algebra is scalar: a matrix is a tuple of its nine
entries, row by row (``_mul``, ``_rot`` ...), which LLVM keeps in
registers; each step is one ``_..._into`` function writing into arrays its
caller owns (the filter loop allocates its work arrays once); the functions
called from Python (:func:`motion_step`, :func:`h_and_jacobian`,
:func:`run_filter` ...) only allocate and call them; and a boolean that
would be a compile-time constant in a caller (numba compiles one version per
literal) is passed as numbers instead.  The first ``verify`` compiles in a
third of the time it took with small arrays and generic products, and the
loop runs as fast.  :func:`ready` compiles a command's kernels up front and
says so on stderr when the cache does not have them.

Small dense products are plain loops; numba's ``@`` would need SciPy's BLAS,
a dependency this does not justify.  Products with ``F`` or ``H`` on the
left skip its zeros.  numpy's error model: a division by zero
(``1/cos(pitch)`` at the chart's singularity, where only the angles'
sigmas need it: the filter carries the attitude as an error state on SO(3))
gives inf or NaN, which the loop reports as divergence, not an exception;
it also compiles faster.  The
state layout is fixed: the 18 kinematic states
(:data:`observa.model.physical.KINEMATIC`), then the biases.
"""

from __future__ import annotations

import contextlib
import math
import sys

import numpy as np
from numba import njit

from observa.model import _features

_OPTIONS = dict(cache=True, fastmath={"reassoc", "contract"}, error_model="numpy")
_jit = njit(**_OPTIONS)  # called from Python
#: Called from compiled code only: no wrappers for Python or C to build and optimise.
_inner = njit(**_OPTIONS, no_cpython_wrapper=True, no_cfunc_wrapper=True)

features_into = _inner(_features.features_into)


# -- 3 x 3 algebra on tuples of nine entries, row by row ---------------------------


@_inner
def _mul(a, b):
    """``a @ b``."""
    return (
        a[0] * b[0] + a[1] * b[3] + a[2] * b[6], a[0] * b[1] + a[1] * b[4] + a[2] * b[7],
        a[0] * b[2] + a[1] * b[5] + a[2] * b[8],
        a[3] * b[0] + a[4] * b[3] + a[5] * b[6], a[3] * b[1] + a[4] * b[4] + a[5] * b[7],
        a[3] * b[2] + a[4] * b[5] + a[5] * b[8],
        a[6] * b[0] + a[7] * b[3] + a[8] * b[6], a[6] * b[1] + a[7] * b[4] + a[8] * b[7],
        a[6] * b[2] + a[7] * b[5] + a[8] * b[8],
    )  # fmt: skip


@_inner
def _tr(a):
    """``a.T``."""
    return (a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8])


@_inner
def _skew(v0, v1, v2):
    return (0.0, -v2, v1, v2, 0.0, -v0, -v1, v0, 0.0)


@_inner
def _rot(roll, pitch, yaw):
    """``Rz(yaw) Ry(pitch) Rx(roll)`` (:func:`observa.model.kinematics.rotation_zyx_rad`)."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return (
        cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
        sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
        -sp, cp * sr, cp * cr,
    )  # fmt: skip


@_inner
def _euler_to_body(roll, pitch):
    """``E`` with ``w_body = E @ (roll', pitch', yaw')`` for Z-Y-X angles."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    return (1.0, 0.0, -sp, 0.0, cr, sr * cp, 0.0, -sr, cr * cp)


@_inner
def _body_to_euler(roll, pitch):
    """``E^-1`` in closed form (singular at pitch = +-90 degrees)."""
    cr, sr, cp, tp = math.cos(roll), math.sin(roll), math.cos(pitch), math.tan(pitch)
    return (1.0, sr * tp, cr * tp, 0.0, cr, -sr, 0.0, sr / cp, cr / cp)


@_inner
def _so3_exp(p0, p1, p2):
    """``(Exp(phi), J_r(phi))``: the rotation of the vector ``phi`` and its
    right Jacobian, with series near zero."""
    theta = math.sqrt(p0**2 + p1**2 + p2**2)
    if theta < 1e-5:
        a, b, c = 1.0 - theta**2 / 6, 0.5 - theta**2 / 24, 1 / 6 - theta**2 / 120
    else:
        a = math.sin(theta) / theta
        b = (1 - math.cos(theta)) / theta**2
        c = (theta - math.sin(theta)) / theta**3
    K = _skew(p0, p1, p2)
    K2 = _mul(K, K)
    return (
        (1.0 + a * K[0] + b * K2[0], a * K[1] + b * K2[1], a * K[2] + b * K2[2],
         a * K[3] + b * K2[3], 1.0 + a * K[4] + b * K2[4], a * K[5] + b * K2[5],
         a * K[6] + b * K2[6], a * K[7] + b * K2[7], 1.0 + a * K[8] + b * K2[8]),
        (1.0 - b * K[0] + c * K2[0], -b * K[1] + c * K2[1], -b * K[2] + c * K2[2],
         -b * K[3] + c * K2[3], 1.0 - b * K[4] + c * K2[4], -b * K[5] + c * K2[5],
         -b * K[6] + c * K2[6], -b * K[7] + c * K2[7], 1.0 - b * K[8] + c * K2[8]),
    )  # fmt: skip


@_inner
def _zyx(R):
    """Z-Y-X angles (radians) of a rotation."""
    return math.atan2(R[7], R[8]), -math.asin(min(1.0, max(-1.0, R[6]))), math.atan2(R[3], R[0])


# -- the steps, into arrays the caller owns ----------------------------------------


@_inner
def _chain_into(x, dt, half, h2, new, F):
    """What both motion steps share: every state carried over, ``F`` the
    identity, then the linear chains ``p' = v``, ``v' = a`` and ``w' = alpha``;
    returns ``Exp(phi), J_r(phi)`` of the turn ``phi = dt (w + half alpha)``
    (``half``, ``h2``: as in :func:`_motion_into`)."""
    n = x.shape[0]
    for i in range(n):
        new[i] = x[i]
        for j in range(n):
            F[i, j] = 0.0
        F[i, i] = 1.0
    for i in range(3):
        new[i] = x[i] + dt * x[3 + i] + h2 * x[6 + i]
        new[3 + i] = x[3 + i] + dt * x[6 + i]
        new[12 + i] = x[12 + i] + dt * x[15 + i]
        F[i, i + 3] = dt
        F[i, i + 6] = h2
        F[i + 3, i + 6] = dt
        F[i + 12, i + 15] = dt
    return _so3_exp(dt * (x[12] + half * x[15]), dt * (x[13] + half * x[16]), dt * (x[14] + half * x[17]))


@_inner
def _motion_into(x, dt, half, h2, new, F):
    """The motion step of ``x`` into ``new`` and its Jacobian into ``F``:
    ``half = h2 = 0`` for forward Euler, ``half = dt / 2``, ``h2 = dt^2 / 2``
    for the midpoint step (numbers, not a flag: see the module's notes)."""
    Exp, Jr = _chain_into(x, dt, half, h2, new, F)
    new[9], new[10], new[11] = _zyx(_mul(_rot(x[9], x[10], x[11]), Exp))
    # Body-frame perturbations: d(theta') = Exp^T E d(rpy) + Jr d(phi);
    # back to angles through E(rpy')^-1.
    E_inv_next = _body_to_euler(new[9], new[10])
    A = _mul(_mul(E_inv_next, _tr(Exp)), _euler_to_body(x[9], x[10]))
    B = _mul(E_inv_next, Jr)
    F[9, 9], F[9, 10], F[9, 11] = A[0], A[1], A[2]
    F[10, 9], F[10, 10], F[10, 11] = A[3], A[4], A[5]
    F[11, 9], F[11, 10], F[11, 11] = A[6], A[7], A[8]
    F[9, 12], F[9, 13], F[9, 14] = B[0] * dt, B[1] * dt, B[2] * dt
    F[10, 12], F[10, 13], F[10, 14] = B[3] * dt, B[4] * dt, B[5] * dt
    F[11, 12], F[11, 13], F[11, 14] = B[6] * dt, B[7] * dt, B[8] * dt
    F[9, 15], F[9, 16], F[9, 17] = B[0] * h2, B[1] * h2, B[2] * h2
    F[10, 15], F[10, 16], F[10, 17] = B[3] * h2, B[4] * h2, B[5] * h2
    F[11, 15], F[11, 16], F[11, 17] = B[6] * h2, B[7] * h2, B[8] * h2


@_inner
def _ideal_into(before, after, dt, ref, F):
    """``f(before)`` into ``ref`` and the ideal filter's ``F`` into ``F``: see
    :func:`observa.filter.ekf.ideal_transition`."""
    _motion_into(before, dt, 0.5 * dt, 0.5 * dt * dt, ref, F)
    RE = _mul(_rot(before[9], before[10], before[11]), _euler_to_body(before[9], before[10]))
    for i in range(0, 9, 3):  # p, v, a
        C = _mul(_skew(after[i] - ref[i], after[i + 1] - ref[i + 1], after[i + 2] - ref[i + 2]), RE)
        F[i, 9], F[i, 10], F[i, 11] = F[i, 9] - C[0], F[i, 10] - C[1], F[i, 11] - C[2]
        F[i + 1, 9], F[i + 1, 10], F[i + 1, 11] = F[i + 1, 9] - C[3], F[i + 1, 10] - C[4], F[i + 1, 11] - C[5]
        F[i + 2, 9], F[i + 2, 10], F[i + 2, 11] = F[i + 2, 9] - C[6], F[i + 2, 10] - C[7], F[i + 2, 11] - C[8]
    # the attitude's own residual, R_after = R_ref D, likewise held in the body frame
    D = _mul(_tr(_rot(ref[9], ref[10], ref[11])), _rot(after[9], after[10], after[11]))
    M = _mul(_mul(_body_to_euler(after[9], after[10]), _tr(D)), _euler_to_body(ref[9], ref[10]))
    for j in range(F.shape[1]):
        f0, f1, f2 = F[9, j], F[10, j], F[11, j]
        F[9, j] = M[0] * f0 + M[1] * f1 + M[2] * f2
        F[10, j] = M[3] * f0 + M[4] * f1 + M[5] * f2
        F[11, j] = M[6] * f0 + M[7] * f1 + M[8] * f2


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


# -- the error state: a nominal rotation R and a body-frame attitude error --------
#
# The filter's covariance carries the attitude as a 3-vector dtheta with
# R_true = Exp(dtheta) R (a left perturbation: world axes), not as Z-Y-X
# angles, so a motion through pitch +-90 degrees passes; x[9:12] still
# reports the angles of R.  Rows and columns 9-11 of F, H and P are dtheta's.
# World axes, not body axes: a turn of the world (about gravity, about the
# field, or with a, v and p) is then the same dtheta at every estimate, so a
# standard EKF's Jacobians at its own estimates keep the symmetry, as the
# chart's yaw did; with R Exp(dtheta) the direction moves with each update
# and the EKF drew heading from depth sensors (yaw sigma 0.33 deg, cruise).


@_inner
def _so3_log(R):
    """``Log(R)``: the rotation vector of ``R`` (an error: small angles, or
    anything short of a half turn)."""
    c = 0.5 * (R[0] + R[4] + R[8] - 1.0)
    c = min(1.0, max(-1.0, c))
    theta = math.acos(c)
    s = math.sin(theta)
    k = 0.5 + theta**2 / 12 if theta < 1e-5 else 0.5 * theta / s
    return k * (R[7] - R[5]), k * (R[2] - R[6]), k * (R[3] - R[1])


@_inner
def _load(R9):
    return (R9[0], R9[1], R9[2], R9[3], R9[4], R9[5], R9[6], R9[7], R9[8])


@_inner
def _store(R, R9):
    for i in range(9):
        R9[i] = R[i]


@_inner
def _error_motion_into(x, R0, dt, half, h2, new, F):
    """The motion step of the error-state filter: ``x`` into ``new``, its
    nominal rotation ``R0`` (a tuple) to the one returned, ``R' = R0 Exp(phi)``
    with ``phi = dt (w + half alpha)``, and ``F`` with the attitude block in
    ``dtheta``: ``Exp(dtheta) R0 Exp(phi + dphi) = Exp(dtheta + R' J_r(phi) dphi) R'``."""
    Exp, Jr = _chain_into(x, dt, half, h2, new, F)
    R = _mul(R0, Exp)
    new[9], new[10], new[11] = _zyx(R)
    B = _mul(R, Jr)
    for i in range(3):
        for j in range(3):
            F[9 + i, 12 + j] = B[3 * i + j] * dt
            F[9 + i, 15 + j] = B[3 * i + j] * h2
    return R


@_inner
def _error_ideal_into(before, after, dt, ref, F):
    """:func:`_ideal_into` in the error state: ``f(before)`` into ``ref``, ``F``
    with the attitude in ``dtheta``; returns ``R_ref``, the predicted rotation.
    The step's noise held in the body frame: ``after = ref + R c`` gives
    ``d(R c) = [dtheta]x R c = -[r]x dtheta``; the attitude's residual
    ``R_after = R_ref D`` with ``D`` held leaves ``dtheta`` as it is."""
    Rb = _rot(before[9], before[10], before[11])
    Rref = _error_motion_into(before, Rb, dt, 0.5 * dt, 0.5 * dt * dt, ref, F)
    for i in range(0, 9, 3):  # p, v, a
        C = _skew(after[i] - ref[i], after[i + 1] - ref[i + 1], after[i + 2] - ref[i + 2])
        for r in range(3):
            for c in range(3):
                F[i + r, 9 + c] -= C[3 * r + c]
    return Rref


@_inner
def _combine_into(x, He, Hb, phi, dphi, h, H):
    """``h = He phi + Hb b`` and ``H = [He dphi, Hb]``."""
    m, nf, nb = He.shape[0], He.shape[1], Hb.shape[1]
    for i in range(m):
        for j in range(18):
            H[i, j] = 0.0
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


@_inner
def _error_measure_into(x, R, He, Hb, phi, dphi, h, H):
    """:func:`h_and_jacobian` into ``h`` and ``H`` at the nominal rotation ``R`` (a tuple), with
    the attitude columns in ``dtheta``: the features that hold the attitude
    are ``R^T a``, the entries of ``R`` and ``R^T v``, and with ``Exp(dtheta) R``
    ``d(R^T a) = R^T [a]x dtheta``, ``dR = [dtheta]x R``, ``d(R^T v) = R^T [v]x dtheta``."""
    features_into(x, phi, dphi)
    Rt = _tr(R)
    for i in range(3):
        ab = Rt[3 * i] * x[6] + Rt[3 * i + 1] * x[7] + Rt[3 * i + 2] * x[8]
        ub = Rt[3 * i] * x[3] + Rt[3 * i + 1] * x[4] + Rt[3 * i + 2] * x[5]
        phi[i], phi[24 + i] = ab, ub
        for j in range(3):
            dphi[i, 6 + j] = Rt[3 * i + j]
            dphi[24 + i, 3 + j] = Rt[3 * i + j]
    for k in range(9):
        phi[12 + k] = R[k]
    Sa = _mul(Rt, _skew(x[6], x[7], x[8]))
    Su = _mul(Rt, _skew(x[3], x[4], x[5]))
    for i in range(3):
        for j in range(3):
            dphi[i, 9 + j] = Sa[3 * i + j]
            dphi[24 + i, 9 + j] = Su[3 * i + j]
    for l in range(3):
        RS = _mul(_skew(1.0 if l == 0 else 0.0, 1.0 if l == 1 else 0.0, 1.0 if l == 2 else 0.0), R)
        for k in range(9):
            dphi[12 + k, 9 + l] = RS[k]
    _combine_into(x, He, Hb, phi, dphi, h, H)


@_inner
def _reset(d0, d1, d2):
    """The reset's Jacobian: after ``R <- Exp(d) R`` the error left is
    ``dtheta' = Log(Exp(dtheta) Exp(-d)) = J_l(d) (dtheta - d)`` to first
    order, ``J_l = J_r^T``."""
    return _tr(_so3_exp(d0, d1, d2)[1])


@_inner
def _turn_attitude(P, A):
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


# -- called from Python ------------------------------------------------------------


@_jit
def features(x, phi, jac):
    """The generated feature map into ``phi`` and its Jacobian into ``jac`` (zeroed)."""
    features_into(x, phi, jac)


@_jit
def motion_step(x, dt, euler):
    """The discrete motion model and its exact Jacobian: see
    :func:`observa.model.physical.motion_step`."""
    n = x.shape[0]
    new, F = np.empty(n), np.empty((n, n))
    half = 0.0 if euler else 0.5 * dt  # one call: each call site is one more inlined copy to optimise
    _motion_into(x, dt, half, half * dt, new, F)
    return new, F


@_jit
def ideal_transition(before, after, dt):
    """``(f(before), F)`` for the filter linearised about the true trajectory,
    with the step's process noise held in the body frame: see
    :func:`observa.filter.ekf.ideal_transition`."""
    n = before.shape[0]
    ref, F = np.empty(n), np.empty((n, n))
    _ideal_into(before, after, dt, ref, F)
    return ref, F


@_jit
def h_and_jacobian(x, He, Hb):
    """``h = He phi(x) + Hb b`` and ``dh/dx = [He dphi/dx, Hb]``."""
    m = He.shape[0]
    h, H = np.empty(m), np.empty((m, 18 + Hb.shape[1]))
    # dphi zeroed once: the feature map writes the same entries every time.  The
    # two called here, not through a wrapper: LLVM optimises each level again.
    phi, dphi = np.empty(He.shape[1]), np.zeros((He.shape[1], 18))
    features_into(x, phi, dphi)
    _combine_into(x, He, Hb, phi, dphi, h, H)
    return h, H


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
def error_motion_step(x, R9, dt):
    """``(f(x), R', F)``: the error-state filter's midpoint motion step from
    ``x`` and its nominal rotation (nine entries, row by row), ``F`` in ``dtheta``."""
    n = x.shape[0]
    new, F, out = np.empty(n), np.empty((n, n)), np.empty(9)
    _store(_error_motion_into(x, _load(R9), dt, 0.5 * dt, 0.5 * dt * dt, new, F), out)
    return new, out, F


@_jit
def error_ideal_transition(before, after, dt):
    """``(f(before), F, R_ref)``: :func:`ideal_transition` in the error
    state (``F`` in ``dtheta``; ``R_ref`` the predicted rotation)."""
    n = before.shape[0]
    ref, F, Rref = np.empty(n), np.empty((n, n)), np.empty(9)
    _store(_error_ideal_into(before, after, dt, ref, F), Rref)
    return ref, F, Rref


@_jit
def error_h_and_jacobian(x, R9, He, Hb):
    """:func:`h_and_jacobian` at the nominal rotation ``R9``, the attitude columns in ``dtheta``."""
    m = He.shape[0]
    h, H = np.empty(m), np.empty((m, 18 + Hb.shape[1]))
    _error_measure_into(x, _load(R9), He, Hb, np.empty(He.shape[1]), np.zeros((He.shape[1], 18)), h, H)
    return h, H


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
    R = _rot(x0[9], x0[10], x0[11])
    at = truth[0] if ideal else x0  # P0 in the angles at the point the filter is linearised at
    _turn_attitude(P, _mul(_rot(at[9], at[10], at[11]), _euler_to_body(at[9], at[10])))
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
                Rt = _rot(truth[k - 1, 9], truth[k - 1, 10], truth[k - 1, 11])
                dx[9], dx[10], dx[11] = _so3_log(_mul(R, _tr(Rt)))
                Rref = _error_ideal_into(truth[k - 1], truth[k], dt, ref, F)
                for i in range(n):  # x = f(truth) + F (x - truth)
                    s = 0.0
                    for j in range(n):
                        s += F[i, j] * dx[j]
                    x_next[i] = ref[i] + s
                R = _mul(_so3_exp(x_next[9] - ref[9], x_next[10] - ref[10], x_next[11] - ref[11])[0], Rref)
                x_next[9], x_next[10], x_next[11] = _zyx(R)
            else:
                R = _error_motion_into(x, R, dt, 0.5 * dt, 0.5 * dt * dt, x_next, F)
            x, x_next = x_next, x
            _propagate_into(F, P, Q, FP, P_next)
            P, P_next = P_next, P
        if read:
            if ideal:  # linearised at the truth: the estimate's error about it
                for i in range(n):
                    lin[i] = truth[k, i]
                    dx[i] = x[i] - lin[i]
                Rl = _rot(truth[k, 9], truth[k, 10], truth[k, 11])
                dx[9], dx[10], dx[11] = _so3_log(_mul(R, _tr(Rl)))
            else:
                for i in range(n):
                    lin[i] = x[i]
                    dx[i] = 0.0
                Rl = R
            _error_measure_into(lin, Rl, He, Hb, phi, dphi, hx, H)
            for i in range(m):
                y[i] = readings[k, i] - hx[i]
            if not _sequential_into(dx, P, y, zero, r, H, Pq):
                bad = k
                break
            for i in range(n):  # fold the error into the estimate, and reset it
                x[i] = lin[i] + dx[i]
            R = _mul(_so3_exp(dx[9], dx[10], dx[11])[0], Rl)
            x[9], x[10], x[11] = _zyx(R)
            if not ideal:  # (about the truth the error's coordinates do not move)
                _turn_attitude(P, _reset(dx[9], dx[10], dx[11]))
        total = 0.0
        for i in range(n):
            total += x[i] + P[i, i]
        if not math.isfinite(total):  # a NaN or inf anywhere in x or diag(P)
            bad = k
            break
        at = truth[k] if ideal else x
        G = _mul(_body_to_euler(at[9], at[10]), _tr(_rot(at[9], at[10], at[11])))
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
        _turn_attitude(P, _mul(_body_to_euler(at[9], at[10]), _tr(_rot(at[9], at[10], at[11]))))
    return est, sig, bad, P


# -- compiling up front --------------------------------------------------------------

#: What each group compiles (the compiled functions' argument types as the
#: Python callers pass them: C-contiguous float64 arrays), and about how many
#: seconds each takes to compile on an idle 2-core machine, in the order
#: ready() compiles them (a function's callees compile with the first caller).
_A1, _A2 = "float64[::1]", "float64[:, ::1]"
_GROUPS = {
    "model": (("h_and_jacobian", (_A1, _A2, _A2), 1.4), ("motion_step", (_A1, "float64", "boolean"), 0.9)),
    "filter": (("run_filter", (_A1, _A2, _A1, _A2, _A1, _A2, _A2, _A2, _A1, _A1, "boolean", "boolean"), 3.2),),
    "stepped": (("process_noise", ("int64", "float64", "float64", "float64", _A1, "float64"), 0.3),
                ("ideal_transition", (_A1, _A1, "float64"), 0.5), ("joseph_update", (_A1, _A2, _A1, _A1, _A2), 1.3),
                ("error_motion_step", (_A1, _A1, "float64"), 0.4), ("error_ideal_transition", (_A1, _A1, "float64"), 0.3),
                ("error_h_and_jacobian", (_A1, _A1, _A2, _A2), 0.6)),
}  # fmt: skip
#: Groups a command names, and what the notice calls them.
NEEDS = {"model": (("model",), "the physical model"), "filter": (("model", "filter"), "the filter"),
         "stepped": (("model", "stepped"), "the filter")}  # fmt: skip
_ready: set = set()


def ready(need: str) -> None:
    """Compile (or load from the cache) the kernels ``need`` names
    (:data:`NEEDS`), and when any of them is not in numba's cache, say on
    stderr that this installation compiles them once, before it does.  Cheap
    after the first call; the functions called with other argument types
    would still compile on first use, silently."""
    if need in _ready:
        return
    groups, what = NEEDS[need]
    todo = [(globals()[name], tuple(_numba_type(t) for t in types), seconds)
            for group in groups if group not in _ready for name, types, seconds in _GROUPS[group]]  # fmt: skip
    if all(hasattr(d, "overloads") for d, _, _ in todo):  # not under NUMBA_DISABLE_JIT
        with compile_lock():
            cold = [seconds for d, sig, seconds in todo if sig not in d.overloads and not _cached(d, sig)]
            if cold:
                print(f"observa: compiling {what} once for this installation (about {max(1, round(sum(cold)))} s)...",
                      file=sys.stderr, flush=True)  # fmt: skip
            for d, sig, _ in todo:
                d.compile(sig)
    _ready.update(groups)
    _ready.add(need)


@contextlib.contextmanager
def compile_lock():
    """Hold an exclusive lock on numba's cache directory for these kernels
    (:func:`ready` holds it while it looks in the cache and compiles).

    Two processes that start on a cold cache at once (parallel test workers,
    two commands after an install) would otherwise both compile, and numba
    gives a new entry the first free data file number without a lock, so
    two different signatures of one function saved at once can leave the
    index naming the other's code.  With the lock the second waits, then
    loads what the first compiled.  No lock where there is no ``fcntl`` or
    the directory is not writable: numba's own behaviour then."""
    try:
        import fcntl
        from pathlib import Path

        path = Path(h_and_jacobian._cache._cache_path)
        path.mkdir(parents=True, exist_ok=True)
        handle = open(path / "kernels.compile.lock", "a")  # noqa: SIM115 - closed below
    except (ImportError, AttributeError, OSError):  # no fcntl, NUMBA_DISABLE_JIT or numba's API moved, read-only
        yield
        return
    try:
        fcntl.flock(handle, fcntl.LOCK_EX)
        yield
    finally:
        handle.close()  # releases the lock


def _numba_type(name: str):
    from numba import types

    if name.startswith("float64["):
        return types.float64[::1] if name == _A1 else types.float64[:, ::1]
    return getattr(types, name)


def _cached(dispatcher, sig) -> bool:
    """Whether numba's cache holds ``dispatcher`` compiled for ``sig`` (its
    index file lists the signature for this source and machine).  True when
    it cannot tell: then nothing is said."""
    try:
        cache = dispatcher._cache
        return cache._index_key(sig, dispatcher.targetctx.codegen()) in cache._cache_file._load_index()
    except Exception:  # noqa: BLE001 - numba's private cache API changed, or no cache
        return True


def _forget_an_old_feature_map() -> None:
    """Drop this module's cached compilations when the feature map changed.

    numba keys a cached function by the source of its own file, and the
    kernels here inline :func:`features_into` from the generated
    ``_features.py``: after ``tools/generate.py`` (or a checkout) changes
    that file, they would go on loading the old map from the cache, silently
    (a new feature group moved ``p_z``, and the local view lost it).  A note
    of the map's hash beside the cache tells; when it differs, this module's
    cache indexes are removed and the kernels compile afresh, once.
    """
    import hashlib
    from pathlib import Path

    try:
        cache_dir = Path(h_and_jacobian._cache._cache_path)
    except AttributeError:  # NUMBA_DISABLE_JIT, or numba's private cache API changed
        return
    digest = hashlib.sha256(Path(_features.__file__).read_bytes()).hexdigest()
    note = cache_dir / "kernels.feature-map.sha256"
    try:
        if note.exists() and note.read_text() == digest:
            return
        for index in cache_dir.glob("kernels.*.nbi"):
            index.unlink(missing_ok=True)
        note.write_text(digest)
    except OSError:  # a read-only cache: numba then keeps its own elsewhere
        return


_forget_an_old_feature_map()
