"""A consistent filter beside the standard EKF: errors that a turn of the
whole world leaves constant (the invariant EKF's choice of coordinates).

The standard EKF (:mod:`observa.filter.ekf`) carries the attitude error in
world axes, ``R_true = Exp(dtheta) R``, and the world-frame vectors ``p``,
``v``, ``a`` additively.  A turn of the whole world by ``Exp(e eps)`` (about
gravity for depth sensors and accelerometers, about the field for a
magnetometer) moves the true state along the direction

    N(x) = (e x p, e x v, e x a, e, 0, ...)        (p, v, a, dtheta, body states)

which the readings cannot see, and which *depends on the estimate*.  The
EKF's update moves its estimate from ``x-`` to ``x+`` but keeps ``P`` as if
``N`` had not moved: the covariance then claims information along
``N(x+) - N(x-)``, and the filter grows confident about what nothing
observes (its *false confidence*: gyroscope + magnetometer on attitude,
depth sensors' roll where the pitch is large).

The invariant error (Barrau and Bonnabel's right-invariant EKF on the
attitude, with the vectors' errors taken in the turned frame) is
``xi_p = p - Exp(dtheta) p-hat`` (and so for ``v`` and ``a``), ``dtheta`` as
before: ``delta = T(x) xi`` with ``T = I`` but ``-[p]x``, ``-[v]x``,
``-[a]x`` in the rows of ``p``, ``v``, ``a`` and the columns of ``dtheta``.
In ``xi`` the world's turn is the constant ``(0, 0, 0, e, 0, ...)``: the
motion step keeps it (it commutes with the turn, so ``F N(x) = N(f(x))``),
the readings do not see it (``H(x) N(x) = 0`` at every ``x``), and the
update, which only moves the estimate, no longer creates information along
it.  In the standard filter's coordinates this is one more step after each
update: ``P <- M P M^T`` with ``M = T(x+) T(x-)^-1``, the identity but
``-[p+ - p-]x`` (and so for ``v``, ``a``) on the same blocks.  And, as the
invariant EKF does, the update's covariance is kept as the invariant
error's, without the standard EKF's reset Jacobian ``J_l(d)`` on the
attitude: that turn would carry the symmetric axis ``e`` to ``J_l(d) e``,
and the large first corrections from a 20° prior would leak information
onto it.  Nothing else changes: the same motion step and readings (the
compiled kernels), the same Joseph update, prior and process noise.

What it buys, measured by ``observa verify --runs`` (docs/filter.md): on
gyroscope + magnetometer and on robosub the standard EKF's ANEES of the
attitude (and robosub's ``b_gyro_z``) lies far above its χ² bounds and the
invariant EKF's within them.  What it does not: where the inconsistency is
the first update's linearisation rather than a symmetry (depth sensors
without a gyroscope, from a 20° prior), dropping ``J_l`` loses the share of
the unobservable yaw's uncertainty that a large roll correction moves into
roll and pitch, and the invariant EKF is the more overconfident of the two.

The loop is stepped from Python around the compiled kernels (the compiled
loop stays the standard EKF's, :mod:`observa.filter.loop`), and takes the
readings' Jacobian through the Z-Y-X chart, so it is not filtered through
pitch +-90 degrees (``--motion flip``).
"""

from __future__ import annotations

import numpy as np

from observa.filter.ekf import PROCESS, FilterRun, bias_intensities, principal_chart, wrap_errors
from observa.model.kinematics import rotation_zyx_rad, zyx_angles
from observa.model.physical import PhysicalModel, euler_to_body

#: What the standard EKF is called beside it, and this one.
NAME = "invariant EKF"


def _skew(v) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _exp(phi) -> np.ndarray:
    theta = float(np.linalg.norm(phi))
    K = _skew(phi)
    if theta < 1e-8:
        return np.eye(3) + K + K @ K / 2
    return np.eye(3) + np.sin(theta) / theta * K + (1 - np.cos(theta)) / theta**2 * K @ K


def _to_error(x) -> np.ndarray:
    """``d(dtheta)/d(rpy) = R E`` at the angles of ``x``."""
    return rotation_zyx_rad(*x[9:12]) @ euler_to_body(x[9], x[10])


def _turn(P, A) -> np.ndarray:
    T = np.eye(len(P))
    T[9:12, 9:12] = A
    return T @ P @ T.T


def reanchor(before: np.ndarray, after: np.ndarray, n: int) -> np.ndarray:
    """``M = T(after) T(before)^-1``: a covariance in the standard error
    coordinates about ``before`` to one about ``after`` that keeps the
    invariant error's covariance (the identity but ``-[after_b - before_b]x``
    in the rows of ``p``, ``v``, ``a`` and the columns of ``dtheta``).

    A turn of the world about ``e`` is ``N(x) = (e x p, e x v, e x a, e)``;
    ``M`` carries ``N(before)`` onto ``N(after)``:

    >>> before, after = np.zeros(18), np.arange(18.0)
    >>> e = np.array([0.0, 0.0, 1.0])
    >>> N = lambda x: np.concatenate([np.cross(e, x[0:3]), np.cross(e, x[3:6]), np.cross(e, x[6:9]), e, np.zeros(6)])
    >>> bool(np.allclose(reanchor(before, after, 18) @ N(before), N(after)))
    True
    """
    M = np.eye(n)
    for block in (slice(0, 3), slice(3, 6), slice(6, 9)):
        M[block, 9:12] = -_skew(after[block] - before[block])
    return M


def run_invariant(model: PhysicalModel, times, readings, noise, truth, x0, P0, process: dict = PROCESS) -> FilterRun:
    """Filter a recording from ``(x0, P0)`` (``P0`` in the angles, as
    :func:`observa.filter.ekf.run_filter` takes it) with the invariant
    error; the run reported as the standard EKF's is (angles, sigmas in the
    Z-Y-X chart, errors against the truth in its principal chart)."""
    from observa.filter import loop
    from observa.filter.ekf import ready

    ready(model)
    times = np.asarray(times, float)
    readings = np.asarray(readings, float)
    r = np.asarray(noise, float) ** 2
    T, n = len(times), len(x0)
    q = (float(process["a"]), float(process["alpha"]), float(process["floor"]))
    q_bias = bias_intensities(model, process)
    x = np.array(x0, float)
    R = rotation_zyx_rad(*x[9:12])
    P = _turn(np.asarray(P0, float), _to_error(x))
    est, sig = np.empty((T, n)), np.empty((T, n))
    Q, dt_prev = np.zeros((n, n)), -1.0
    zero = np.zeros(n)
    bad = -1
    for k in range(T):
        if k:
            dt = times[k] - times[k - 1]
            if abs(dt - dt_prev) > 1e-9 * dt:
                Q, dt_prev = loop.process_noise(n, dt, q[0], q[1], q_bias, q[2]), dt
            from observa.model import kernels

            x, R9, F = kernels.error_motion_step(x, np.ascontiguousarray(R.ravel()), dt)
            R = R9.reshape(3, 3)
            x[9:12] = zyx_angles(R)
            P = F @ P @ F.T + Q
            P = 0.5 * (P + P.T)
        hx, H = model.h_and_jacobian(x)
        H = np.array(H, float)
        H[:, 9:12] = H[:, 9:12] @ np.linalg.inv(_to_error(x))
        y = readings[k] - hx
        got = np.isfinite(y) & np.isfinite(H).all(axis=1)  # a missing reading (NaN) is no reading
        ok = True
        d = zero
        if got.any():
            d, P, ok = loop.joseph_update(zero.copy(), P, np.ascontiguousarray(y[got]), np.ascontiguousarray(r[got]),
                                          np.ascontiguousarray(H[got]))  # fmt: skip
        if not ok or not np.isfinite(x.sum() + d.sum() + np.trace(P)):
            bad = k
            break
        before = x.copy()
        x = x + d
        R = _exp(d[9:12]) @ R
        x[9:12] = zyx_angles(R)
        # no reset Jacobian on the attitude (the standard EKF turns P by J_l(d)): it would turn the
        # world's symmetric axis e with it, J_l(d) e != e, and information would leak onto it
        M = reanchor(before, x, n)  # the vectors' errors kept invariant
        P = M @ P @ M.T
        G = np.linalg.inv(_to_error(x))
        est[k], sig[k] = x, np.sqrt(np.maximum(np.diag(P), 0.0))
        sig[k, 9:12] = np.sqrt(np.maximum(np.diag(G @ P[9:12, 9:12] @ G.T), 0.0))
    diverged = None
    if bad >= 0:
        est[bad:], sig[bad:] = np.nan, np.inf
        diverged = float(times[bad])
        P = np.full_like(P, np.inf)
    else:
        P = _turn(P, np.linalg.inv(_to_error(x)))
    return FilterRun(times, est, sig, wrap_errors(model.states, est - principal_chart(truth)), diverged, P)
