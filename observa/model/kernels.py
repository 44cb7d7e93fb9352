"""The motion model and the measurement function, compiled.

A 21-state EKF step is some twenty products and one solve of matrices of
about 20 x 20; in numpy each costs a microsecond of call overhead or more
(``inv`` of 22 x 22: 15-20 us), so a Python loop spends its time calling,
not computing.  These functions are compiled with numba (``cache=True``: the
first run of an installation compiles them, later runs load them;
:mod:`observa.model.compiling`) and are the only implementation:
:mod:`observa.model.physical` and :mod:`observa.filter.ekf` call them from
Python, and the filter's loop (:mod:`observa.filter.loop`) calls them
compiled.

Written for a short first compile as much as for speed.  Every compiled
caller has LLVM optimise its callees' code again, inside itself, and numba's
small arrays (``np.array([...])``, ``np.eye``, array arithmetic) each bring
allocation and reference-counting code, and a ufunc loop, to optimise.  So
the 3 x 3 rotation algebra is scalar: a matrix is a tuple of its nine
entries, row by row (``mul``, ``rotation`` ...), which LLVM keeps in
registers; each step is one ``..._into`` function writing into arrays its
caller owns (the filter loop allocates its work arrays once); the functions
called from Python (:func:`motion_step`, :func:`h_and_jacobian` ...) only
allocate and call them; and a boolean that would be a compile-time constant
in a caller (numba compiles one version per literal) is passed as numbers
instead.  The first ``verify`` compiles in a third of the time it took with
small arrays and generic products, and the loop runs as fast.
:func:`ready` compiles the model's kernels up front and says so on stderr
when the cache does not have them.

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

import math

import numpy as np

from observa.model import _features
from observa.model.compiling import A1, A2, compile_ahead, forget_stale
from observa.model.compiling import inner as _inner
from observa.model.compiling import jit as _jit

features_into = _inner(_features.features_into)


# -- 3 x 3 algebra on tuples of nine entries, row by row ---------------------------


@_inner
def mul(a, b):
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
def transpose(a):
    """``a.T``."""
    return (a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8])


@_inner
def skew(v0, v1, v2):
    return (0.0, -v2, v1, v2, 0.0, -v0, -v1, v0, 0.0)


@_inner
def rotation(roll, pitch, yaw):
    """``Rz(yaw) Ry(pitch) Rx(roll)`` (:func:`observa.model.kinematics.rotation_zyx_rad`)."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return (
        cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
        sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
        -sp, cp * sr, cp * cr,
    )  # fmt: skip


@_inner
def euler_to_body(roll, pitch):
    """``E`` with ``w_body = E @ (roll', pitch', yaw')`` for Z-Y-X angles."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    return (1.0, 0.0, -sp, 0.0, cr, sr * cp, 0.0, -sr, cr * cp)


@_inner
def body_to_euler(roll, pitch):
    """``E^-1`` in closed form (singular at pitch = +-90 degrees)."""
    cr, sr, cp, tp = math.cos(roll), math.sin(roll), math.cos(pitch), math.tan(pitch)
    return (1.0, sr * tp, cr * tp, 0.0, cr, -sr, 0.0, sr / cp, cr / cp)


@_inner
def so3_exp(p0, p1, p2):
    """``(Exp(phi), J_r(phi))``: the rotation of the vector ``phi`` and its
    right Jacobian, with series near zero."""
    theta = math.sqrt(p0**2 + p1**2 + p2**2)
    if theta < 1e-5:
        a, b, c = 1.0 - theta**2 / 6, 0.5 - theta**2 / 24, 1 / 6 - theta**2 / 120
    else:
        a = math.sin(theta) / theta
        b = (1 - math.cos(theta)) / theta**2
        c = (theta - math.sin(theta)) / theta**3
    K = skew(p0, p1, p2)
    K2 = mul(K, K)
    return (
        (1.0 + a * K[0] + b * K2[0], a * K[1] + b * K2[1], a * K[2] + b * K2[2],
         a * K[3] + b * K2[3], 1.0 + a * K[4] + b * K2[4], a * K[5] + b * K2[5],
         a * K[6] + b * K2[6], a * K[7] + b * K2[7], 1.0 + a * K[8] + b * K2[8]),
        (1.0 - b * K[0] + c * K2[0], -b * K[1] + c * K2[1], -b * K[2] + c * K2[2],
         -b * K[3] + c * K2[3], 1.0 - b * K[4] + c * K2[4], -b * K[5] + c * K2[5],
         -b * K[6] + c * K2[6], -b * K[7] + c * K2[7], 1.0 - b * K[8] + c * K2[8]),
    )  # fmt: skip


@_inner
def zyx(R):
    """Z-Y-X angles (radians) of a rotation."""
    return math.atan2(R[7], R[8]), -math.asin(min(1.0, max(-1.0, R[6]))), math.atan2(R[3], R[0])


# -- the steps, into arrays the caller owns ----------------------------------------


@_inner
def chain_into(x, dt, half, h2, new, F):
    """What both motion steps share: every state carried over, ``F`` the
    identity, then the linear chains ``p' = v``, ``v' = a`` and ``w' = alpha``;
    returns ``Exp(phi), J_r(phi)`` of the turn ``phi = dt (w + half alpha)``
    (``half``, ``h2``: as in :func:`motion_into`)."""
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
    return so3_exp(dt * (x[12] + half * x[15]), dt * (x[13] + half * x[16]), dt * (x[14] + half * x[17]))


@_inner
def motion_into(x, dt, half, h2, new, F):
    """The motion step of ``x`` into ``new`` and its Jacobian into ``F``:
    ``half = h2 = 0`` for forward Euler, ``half = dt / 2``, ``h2 = dt^2 / 2``
    for the midpoint step (numbers, not a flag: see the module's notes)."""
    Exp, Jr = chain_into(x, dt, half, h2, new, F)
    new[9], new[10], new[11] = zyx(mul(rotation(x[9], x[10], x[11]), Exp))
    # Body-frame perturbations: d(theta') = Exp^T E d(rpy) + Jr d(phi);
    # back to angles through E(rpy')^-1.
    E_inv_next = body_to_euler(new[9], new[10])
    A = mul(mul(E_inv_next, transpose(Exp)), euler_to_body(x[9], x[10]))
    B = mul(E_inv_next, Jr)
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
def so3_log(R):
    """``Log(R)``: the rotation vector of ``R`` (an error: small angles, or
    anything short of a half turn)."""
    c = 0.5 * (R[0] + R[4] + R[8] - 1.0)
    c = min(1.0, max(-1.0, c))
    theta = math.acos(c)
    s = math.sin(theta)
    k = 0.5 + theta**2 / 12 if theta < 1e-5 else 0.5 * theta / s
    return k * (R[7] - R[5]), k * (R[2] - R[6]), k * (R[3] - R[1])


@_inner
def load(R9):
    return (R9[0], R9[1], R9[2], R9[3], R9[4], R9[5], R9[6], R9[7], R9[8])


@_inner
def store(R, R9):
    for i in range(9):
        R9[i] = R[i]


@_inner
def error_motion_into(x, R0, dt, half, h2, new, F):
    """The motion step of the error-state filter: ``x`` into ``new``, its
    nominal rotation ``R0`` (a tuple) to the one returned, ``R' = R0 Exp(phi)``
    with ``phi = dt (w + half alpha)``, and ``F`` with the attitude block in
    ``dtheta``: ``Exp(dtheta) R0 Exp(phi + dphi) = Exp(dtheta + R' J_r(phi) dphi) R'``."""
    Exp, Jr = chain_into(x, dt, half, h2, new, F)
    R = mul(R0, Exp)
    new[9], new[10], new[11] = zyx(R)
    B = mul(R, Jr)
    for i in range(3):
        for j in range(3):
            F[9 + i, 12 + j] = B[3 * i + j] * dt
            F[9 + i, 15 + j] = B[3 * i + j] * h2
    return R


@_inner
def error_ideal_into(before, after, dt, ref, F):
    """The ideal filter's step (:func:`observa.filter.ekf.ideal_transition`)
    in the error state: ``f(before)`` into ``ref``, ``F`` with the attitude
    in ``dtheta``; returns ``R_ref``, the predicted rotation.  The step's
    noise ``r`` held in the body frame: ``after = ref + R c`` gives ``d(R c)
    = [dtheta]x R c = -[r]x dtheta`` in ``F``'s attitude columns of ``p v a``
    (the filter moves them to a frame of their own); the attitude's residual
    ``R_after = R_ref D`` with ``D`` held leaves ``dtheta`` as it is."""
    Rb = rotation(before[9], before[10], before[11])
    Rref = error_motion_into(before, Rb, dt, 0.5 * dt, 0.5 * dt * dt, ref, F)
    for i in range(0, 9, 3):  # p, v, a
        C = skew(after[i] - ref[i], after[i + 1] - ref[i + 1], after[i + 2] - ref[i + 2])
        for r in range(3):
            for c in range(3):
                F[i + r, 9 + c] -= C[3 * r + c]
    return Rref


@_inner
def combine_into(x, He, Hb, phi, dphi, h, H):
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
def error_measure_into(x, R, He, Hb, phi, dphi, h, H):
    """:func:`h_and_jacobian` into ``h`` and ``H`` at the nominal rotation ``R`` (a tuple), with
    the attitude columns in ``dtheta``: the features that hold the attitude
    are ``R^T a``, the entries of ``R`` and ``R^T v``, and with ``Exp(dtheta) R``
    ``d(R^T a) = R^T [a]x dtheta``, ``dR = [dtheta]x R``, ``d(R^T v) = R^T [v]x dtheta``."""
    features_into(x, phi, dphi)
    Rt = transpose(R)
    for i in range(3):
        ab = Rt[3 * i] * x[6] + Rt[3 * i + 1] * x[7] + Rt[3 * i + 2] * x[8]
        ub = Rt[3 * i] * x[3] + Rt[3 * i + 1] * x[4] + Rt[3 * i + 2] * x[5]
        phi[i], phi[24 + i] = ab, ub
        for j in range(3):
            dphi[i, 6 + j] = Rt[3 * i + j]
            dphi[24 + i, 3 + j] = Rt[3 * i + j]
    for k in range(9):
        phi[12 + k] = R[k]
    Sa = mul(Rt, skew(x[6], x[7], x[8]))
    Su = mul(Rt, skew(x[3], x[4], x[5]))
    for i in range(3):
        for j in range(3):
            dphi[i, 9 + j] = Sa[3 * i + j]
            dphi[24 + i, 9 + j] = Su[3 * i + j]
    for l in range(3):
        RS = mul(skew(1.0 if l == 0 else 0.0, 1.0 if l == 1 else 0.0, 1.0 if l == 2 else 0.0), R)
        for k in range(9):
            dphi[12 + k, 9 + l] = RS[k]
    combine_into(x, He, Hb, phi, dphi, h, H)


@_inner
def reset_jacobian(d0, d1, d2):
    """The reset's Jacobian: after ``R <- Exp(d) R`` the error left is
    ``dtheta' = Log(Exp(dtheta) Exp(-d)) = J_l(d) (dtheta - d)`` to first
    order, ``J_l = J_r^T``."""
    return transpose(so3_exp(d0, d1, d2)[1])


# -- called from Python ------------------------------------------------------------


@_jit
def motion_step(x, dt, euler):
    """The discrete motion model and its exact Jacobian: see
    :func:`observa.model.physical.motion_step`."""
    n = x.shape[0]
    new, F = np.empty(n), np.empty((n, n))
    half = 0.0 if euler else 0.5 * dt  # one call: each call site is one more inlined copy to optimise
    motion_into(x, dt, half, half * dt, new, F)
    return new, F


@_jit
def h_and_jacobian(x, He, Hb):
    """``h = He phi(x) + Hb b`` and ``dh/dx = [He dphi/dx, Hb]``."""
    m = He.shape[0]
    h, H = np.empty(m), np.empty((m, 18 + Hb.shape[1]))
    # dphi zeroed once: the feature map writes the same entries every time.  The
    # two called here, not through a wrapper: LLVM optimises each level again.
    phi, dphi = np.empty(He.shape[1]), np.zeros((He.shape[1], 18))
    features_into(x, phi, dphi)
    combine_into(x, He, Hb, phi, dphi, h, H)
    return h, H


@_jit
def error_motion_step(x, R9, dt):
    """``(f(x), R', F)``: the error-state filter's midpoint motion step from
    ``x`` and its nominal rotation (nine entries, row by row), ``F`` in ``dtheta``."""
    n = x.shape[0]
    new, F, out = np.empty(n), np.empty((n, n)), np.empty(9)
    store(error_motion_into(x, load(R9), dt, 0.5 * dt, 0.5 * dt * dt, new, F), out)
    return new, out, F


@_jit
def error_ideal_transition(before, after, dt):
    """``(f(before), F, R_ref)``: the ideal filter's step in the error state
    with the noise held in the body frame (``F`` in ``dtheta``; ``R_ref``
    the predicted rotation; :func:`observa.filter.ekf.ideal_transition`
    moves the noise's columns to a frame of their own)."""
    n = before.shape[0]
    ref, F, Rref = np.empty(n), np.empty((n, n)), np.empty(9)
    store(error_ideal_into(before, after, dt, ref, F), Rref)
    return ref, F, Rref


@_jit
def error_h_and_jacobian(x, R9, He, Hb):
    """:func:`h_and_jacobian` at the nominal rotation ``R9``, the attitude columns in ``dtheta``."""
    m = He.shape[0]
    h, H = np.empty(m), np.empty((m, 18 + Hb.shape[1]))
    error_measure_into(x, load(R9), He, Hb, np.empty(He.shape[1]), np.zeros((He.shape[1], 18)), h, H)
    return h, H


# -- compiling up front --------------------------------------------------------------

#: What :func:`ready` compiles, by what a command calls from Python (the
#: argument types as the callers pass them), and about how many seconds each
#: takes to compile on this 2-core machine (a function's callees compile with
#: the first caller): the measurement function (the local and dynamic views,
#: the readings of a filter stepped from Python) and the motion model (the
#: window's track).  Each only where it is called: the views never step the
#: motion, the filter's compiled loop calls neither (its steps in
#: :mod:`observa.filter.loop`).
GROUPS = {
    "measure": ((h_and_jacobian, (A1, A2, A2), 2.0),),
    "motion": ((motion_step, (A1, "float64", "boolean"), 1.3),),
}
_ready: set = set()


def ready(need: str = "measure") -> None:
    """Compile (or load from the cache) the physical model's kernels ``need``
    names (a key of :data:`GROUPS`), saying on stderr when the cache lacks
    them (:func:`observa.model.compiling.compile_ahead`).  Cheap after the
    first call; the functions called with other argument types would still
    compile on first use, silently."""
    if need not in _ready:
        compile_ahead(GROUPS[need], "the physical model", lock_at=h_and_jacobian)
        _ready.add(need)


def source_files() -> tuple:
    """The files this module's compiled code is made of (its own, and the
    generated feature map it inlines)."""
    return (__file__, _features.__file__)


forget_stale(h_and_jacobian, "kernels", source_files())
