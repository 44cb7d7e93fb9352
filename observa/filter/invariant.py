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
compiled kernels), the same square-root update, prior and process noise.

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

from observa.filter.ekf import PROCESS, FilterRun, principal_chart, wrap_errors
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
    Z-Y-X chart, errors against the truth in its principal chart).  The
    square-root filter of :mod:`observa.filter.loop` (its prediction and
    update of ``P = S S^T``), stepped from Python."""
    from observa.filter import loop
    from observa.filter.ekf import augmented
    from observa.filter.stochastic import bias_intensities
    from observa.model import kernels

    loop.ready("invariant")
    times = np.asarray(times, float)
    readings = np.asarray(readings, float)
    r, truth_all, x, P0, gm = augmented(model, noise, truth, np.asarray(x0, float), np.asarray(P0, float))
    q = np.array([float(process["a"]), float(process["alpha"]), float(process["floor"])])
    q_bias = np.ascontiguousarray(bias_intensities(model))
    T, n, nm = len(times), len(x), len(model.states)
    rows = gm[:, 0].astype(int)
    est, sig = np.full((T, n), np.nan), np.full((T, n), np.inf)
    S, ok = loop.upper_root(np.ascontiguousarray(P0))  # P = S S^T
    bad = -1 if ok else 0
    x = np.array(x, float)
    R = rotation_zyx_rad(*x[9:12])
    S = loop.turn_root(S, _rot9(_to_error(x)))
    for k in range(T if ok else 0):
        if k:
            dt = times[k] - times[k - 1]
            x, R9, F = kernels.error_motion_step(x, _rot9(R), dt)
            R = R9.reshape(3, 3)
            decay = np.exp(-dt / gm[:, 1])
            F[nm:, nm:] = np.diag(decay)
            x[nm:] = decay * x[nm:]
            S = loop.predict_root(S, np.ascontiguousarray(F), dt, q, q_bias, gm, _rot9(R))
        if np.isfinite(readings[k]).any():
            hx, Hm = model.h_and_jacobian(x[:nm])
            H = np.zeros((len(hx), n))
            H[:, :nm] = Hm
            H[:, 9:12] = Hm[:, 9:12] @ np.linalg.inv(_to_error(x))
            H[rows, nm + np.arange(len(gm))] = 1.0
            y = readings[k] - hx
            y[rows] -= x[nm:]
            y = np.where(model.readable(x[:nm]), model.angle_difference(y, hx), np.nan)  # as the standard EKF
            y = np.where(np.isfinite(H).all(axis=1), y, np.nan)  # a reading with no Jacobian is none
            d, S, ok = loop.update_root(np.zeros(n), S, y, r, np.ascontiguousarray(np.nan_to_num(H)))
            if not ok:
                bad = k
                break
            before = x.copy()
            x = x + d
            R = _exp(d[9:12]) @ R
            x[9:12] = zyx_angles(R)
            # no reset Jacobian on the attitude (the standard EKF turns P by J_l(d)): it would turn the
            # world's symmetric axis e with it, J_l(d) e != e, and information would leak onto it
            S = reanchor(before, x, n) @ S  # the vectors' errors kept invariant: P <- M P M^T
        G = np.linalg.inv(_to_error(x))
        s_ = np.sqrt(np.sum(S**2, axis=1))
        s_[9:12] = np.sqrt(np.sum((G @ S[9:12]) ** 2, axis=1))
        if not np.isfinite(x.sum() + s_.sum()):
            bad = k
            break
        est[k], sig[k] = x, s_
    diverged = None
    P = S @ S.T
    if bad >= 0:
        est[bad:], sig[bad:] = np.nan, np.inf
        diverged = float(times[bad])
        P = np.full_like(P, np.inf)
    else:
        P = _turn(P, np.linalg.inv(_to_error(x)))
    truth_model = np.asarray(truth_all, float)[:, :nm]
    errors = wrap_errors(model.states, est[:, :nm] - principal_chart(truth_model))
    return FilterRun(times, est[:, :nm], sig[:, :nm], errors, diverged, P[:nm, :nm])


def _rot9(M) -> np.ndarray:
    return np.ascontiguousarray(M, float).ravel()
