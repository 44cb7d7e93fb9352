"""An extended Kalman filter on the physical states.

``ekf_predict`` and ``ekf_update`` are the numpy reference: pure functions
of arrays, readable, and run beside the compiled loop in a test.  A run
(:func:`run_filter`) is that loop compiled (:mod:`observa.filter.loop`): the
same motion step and measurement function, the readings taken one at a
time (a scalar update each: the batch Joseph update of the reference, to
rounding, at a cost linear in the readings), which in numpy would spend its
time in call overhead.  The measurement function and
its Jacobian are the derived ones of :mod:`observa.model.physical`; the motion
model is its exact SO(3) step.  The filter carries the attitude as an error
state (a nominal rotation ``R`` and ``dtheta`` with ``R_true =
Exp(dtheta) R`` in its covariance), so it passes pitch +-90 degrees; its
states, sigmas and covariances are reported in the Z-Y-X angles.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from observa.filter.stochastic import PROCESS, bias_intensities, correlated_errors, prior_sigma, process_model
from observa.model.kinematics import rotation_zyx_array, rotation_zyx_rad, zyx_angles
from observa.model.physical import ANGLES, KINEMATIC, PhysicalModel, euler_to_body, wrapped

#: The default intensity of a bias's random walk where only the states are known.
_BIAS = 2e-8
#: Why a run ended early (the compiled loop's reason codes), in words.
REASONS = {
    1: "the prior covariance is not positive definite",
    2: "a reading's innovation variance was not a finite number",
    3: "the estimate stopped being a finite number",
    4: "the covariance stopped being a finite number",
}


def process_noise(states: tuple, dt: float, process: dict = PROCESS, bias=None, rotation=None,
                  correlated=None) -> np.ndarray:  # fmt: skip
    """``Q`` for one step of a white-jerk model (compiled:
    :func:`observa.filter.loop.process_noise`), the attitude in ``dtheta``.

    For each axis, acceleration is a random walk of intensity ``q_a``
    driving ``v`` and ``p`` (white jerk, in the world), and angular
    acceleration one of ``q_alpha`` driving ``w`` and the attitude (white
    angular jerk, in the body: the ``dtheta`` rows, world axes, turned by
    ``rotation``, the rotation after the step; the identity if not given).
    Integrating the white noise over the step gives the cross terms
    (``dt^5/20``, ``dt^4/8`` ...) that a diagonal ``q dt`` would drop, and
    with them the velocity error that a changing acceleration leaves within
    one step.  ``process["floor"] dt`` on each kinematic state.  The biases
    are random walks of ``bias`` (each its own, per second; default
    ``2e-8``); ``correlated``: rows ``[reading, tau, variance]`` of the
    Gauss-Markov errors after them
    (:func:`observa.filter.stochastic.correlated_errors`).
    """
    from observa.filter import loop

    gm = np.zeros((0, 3)) if correlated is None else np.ascontiguousarray(correlated, float)
    nb = len(states) - 18 - len(gm)
    if tuple(states[:18]) != KINEMATIC or nb < 0:
        raise ValueError("states must be the kinematic states, then biases, then correlated errors")
    q_a, q_alpha, floor = _intensities(process)
    q_bias = np.full(nb, _BIAS) if bias is None else np.asarray(bias, float)
    R9 = np.eye(3).ravel() if rotation is None else np.ascontiguousarray(rotation, float).ravel()
    return loop.process_noise(len(states), float(dt), q_a, q_alpha, np.ascontiguousarray(q_bias), floor, gm, R9)


def _intensities(process: dict) -> tuple:
    return float(process["a"]), float(process["alpha"]), float(process["floor"])


def _turn(P: np.ndarray, A: np.ndarray) -> np.ndarray:
    """``T P T^T`` with ``T`` the identity but ``A`` on the attitude block (states 9-11)."""
    T = np.eye(len(P))
    T[9:12, 9:12] = A
    return T @ P @ T.T


def _to_error(x: np.ndarray) -> np.ndarray:
    """``d(dtheta)/d(rpy) = R E`` at the angles of ``x``."""
    return rotation_zyx_rad(*x[9:12]) @ euler_to_body(x[9], x[10])


def _left_jacobian(phi: np.ndarray) -> np.ndarray:
    """``J_l(phi)``: ``Exp(phi + e) = Exp(J_l(phi) e) Exp(phi)`` to first order."""
    theta = float(np.linalg.norm(phi))
    K = np.array([[0.0, -phi[2], phi[1]], [phi[2], 0.0, -phi[0]], [-phi[1], phi[0], 0.0]])
    if theta < 1e-8:
        return np.eye(3) + K / 2 + K @ K / 6
    return np.eye(3) + (1 - np.cos(theta)) / theta**2 * K + (theta - np.sin(theta)) / theta**3 * K @ K


def _exp(phi: np.ndarray) -> np.ndarray:
    """``Exp(phi)`` by Rodrigues' formula."""
    theta = float(np.linalg.norm(phi))
    K = np.array([[0.0, -phi[2], phi[1]], [phi[2], 0.0, -phi[0]], [-phi[1], phi[0], 0.0]])
    if theta < 1e-8:
        return np.eye(3) + K + K @ K / 2
    return np.eye(3) + np.sin(theta) / theta * K + (1 - np.cos(theta)) / theta**2 * K @ K


def ekf_predict(x: np.ndarray, P: np.ndarray, dt: float, Q, model: PhysicalModel):
    """``(x, P)`` one step ahead, ``P`` in the state's angles; ``Q`` in
    ``dtheta``, or ``None`` for the layout's (:func:`process_noise` at the
    rotation after the step).

    The compiled filter carries the attitude error as ``dtheta`` (``R_true =
    Exp(dtheta) R``, world axes); here the same filter is written through the
    Z-Y-X chart instead: ``P`` turned into ``dtheta`` by ``R E(rpy)``
    (``dtheta = R E d(rpy)``), stepped with the chart's Jacobian turned likewise, ``Q`` added
    in ``dtheta`` (its floor on the attitude is the error state's), turned
    back at the new angles.  (``F P F^T + Q`` is symmetric up to rounding;
    the update symmetrises.)"""
    x_new, F = model.step(x, dt)
    if Q is None:
        Q = process_noise(model.states, dt, process_model(model.layout), bias_intensities(model),
                          rotation_zyx_rad(*x_new[9:12]))  # fmt: skip
    E0, E1 = _to_error(x), _to_error(x_new)
    T0, T1 = np.eye(len(x)), np.eye(len(x))
    T0[9:12, 9:12], T1[9:12, 9:12] = E0, E1
    Fd = T1 @ F @ np.linalg.inv(T0)
    Pd = Fd @ (T0 @ P @ T0.T) @ Fd.T + Q
    return x_new, _turn(Pd, np.linalg.inv(E1))


def ekf_update(x: np.ndarray, P: np.ndarray, z: np.ndarray, Rn: np.ndarray, model: PhysicalModel):
    """``(x, P, innovation)`` after the readings ``z`` with noise covariance ``Rn``.

    The error-state update written through the chart: ``H`` with respect to
    ``dtheta`` is the chart's ``dh/d(rpy)`` times ``(R E)^-1`` (the compiled
    filter takes it from ``R`` directly); the estimated ``dtheta`` turns
    ``R`` on the left, ``P`` is turned by the reset's Jacobian
    (:func:`_left_jacobian`, written out here, not through ``J_r``) and
    returns to the new angles."""
    hx, H = model.h_and_jacobian(x)
    E = _to_error(x)
    Hd = H.copy()
    Hd[:, 9:12] = H[:, 9:12] @ np.linalg.inv(E)
    y = model.angle_difference(z - hx, hx)
    keep = model.readable(x)  # no reading the estimate says the sensor does not give
    dx, Pd, _ = _update(np.zeros_like(x), _turn(P, E), y[keep], Rn[np.ix_(keep, keep)], Hd[keep])
    y = np.where(keep, y, np.nan)
    new = x + dx
    new[9:12] = zyx_angles(_exp(dx[9:12]) @ rotation_zyx_rad(*x[9:12]))
    Pd = _turn(Pd, _left_jacobian(dx[9:12]))  # the reset: dtheta' = Log(Exp(dtheta) Exp(-dx))
    P = _turn(Pd, np.linalg.inv(_to_error(new)))
    return new, 0.5 * (P + P.T), y


_EYE: dict = {}


def _update(x, P, y, Rn, H):
    PHt = P @ H.T
    S = H @ PHt + Rn
    K = PHt @ np.linalg.inv(S)
    x = x + K @ y
    # P = (I-KH)P(I-KH)' + KRK' is more numerically stable and works for
    # non-optimal K (Joseph form).
    n = len(x)
    eye = _EYE.get(n)
    if eye is None:
        eye = _EYE[n] = np.eye(n)
    IKH = eye - K @ H
    P = IKH @ P @ IKH.T + K @ Rn @ K.T
    return x, 0.5 * (P + P.T), y


def ideal_transition(before: np.ndarray, after: np.ndarray, dt: float):
    """``(f(before), F)``: the motion step from a true state and its Jacobian
    for the filter linearised about the true trajectory, in the filter's own
    coordinates (the attitude as ``dtheta``, world axes) and with three more
    states after ``before``'s: the frame the step's noise is held in.

    The true trajectory is not a solution of the noise-free model: its
    acceleration changes, and ``after - f(before)`` in ``p``, ``v`` and ``a``
    is that step's process noise ``r``.  Linearised with ``r`` held fixed in
    the world, the noise is a known input, and a known input makes a turned
    trajectory distinguishable: a filter "learnt" tilt from accelerometers
    alone, although with isotropic noise the turned increments are exactly as
    likely.  Held in the body frame (``after = f(before) + R c``), a turn of
    the whole trajectory was free, but a turn of the attitude alone moved
    ``a`` by ``-[r]x dtheta``: with the attitude unobservable (a GNSS alone)
    its growing error leaked into ``p``, up to 12 times the one-axis Kalman
    recursion between fixes.  So ``r`` is held in a frame ``psi`` of its
    own, ``after = f(before) + Exp(psi) r``, ``psi`` constant, its prior the
    attitude's: ``F`` gains ``-[r]x`` in ``psi``'s columns.  A turn of
    everything (``dtheta = psi = e``, ``p v a`` turned) and a turn of the
    attitude alone (``psi = 0``) both map onto themselves, and ``H`` sees
    neither where the readings do not: the symmetries of the nonlinear
    model, kept without knowing them (the consistency condition of
    observability-constrained filters, Huang, Mourikis and Roumeliotis,
    2010).  What it costs: ``psi``'s own uncertainty turns the realised
    increments too, so a GNSS alone along ``excite`` is up to 8 % above the
    one-axis recursion until its fixes have pinned ``psi`` (0.8 % along
    ``cruise``, none at rest).
    """
    from observa.model import kernels

    before, after = np.ascontiguousarray(before, float), np.ascontiguousarray(after, float)
    ref, F, _ = kernels.error_ideal_transition(before, after, float(dt))
    n = len(before)
    out = np.eye(n + 3)
    out[:n, :n] = F
    out[:9, n:], out[:9, 9:12] = F[:9, 9:12], 0.0
    return ref, out


@dataclass(frozen=True)
class FilterRun:
    times: np.ndarray
    estimates: np.ndarray  # (T, n)
    sigmas: np.ndarray  # (T, n)
    errors: np.ndarray  # (T, n), angles wrapped
    diverged_at: float | None = None  # time of the first sample the run could not take
    covariance: np.ndarray | None = None  # the last one
    #: Why the run ended at ``diverged_at``, in words (a numerical reason, never a growing σ).
    reason: str | None = None


def wrap_errors(states: tuple, errors: np.ndarray) -> np.ndarray:
    return wrapped(errors, np.array([s in ANGLES for s in states]))


def run_filter(model: PhysicalModel, times, readings, noise, truth, x0, P0, process: dict = PROCESS,
               ideal: bool = False) -> FilterRun:  # fmt: skip
    """Filter a recording from ``(x0, P0)``; returns estimates, sigmas, errors.

    The loop is compiled (:func:`observa.filter.loop.run_filter`): the same
    motion step and measurement function as
    :func:`ekf_predict` and :func:`ekf_update`, which a test runs beside it.

    ``ideal`` runs the filter linearised about the true trajectory (the
    "ideal" filter of consistency studies): the error evolves by the
    Jacobians at the true state (:func:`ideal_transition`), and the readings
    enter through ``z - h(truth) - H (x - truth)``.  A standard EKF,
    linearised at its own estimates, gains information it does not have
    along unobservable directions (Jacobians at different estimates do not
    share the true null space), and a wide prior can throw it off the linear
    regime; neither should blur a check of what is observable.

    A reading that is NaN is not taken (missing, or not due at that
    sample).  A sensor with a ``correlation_time`` has its error carried
    as a first-order Gauss-Markov state per reading
    (:func:`observa.filter.stochastic.correlated_errors`): ``truth`` and
    ``x0`` may hold those errors after the model's states (else they are
    zero, and ``x0``'s start at zero with their stationary σ); the results
    cover the model's states.
    """
    est, sig, bad, why, P = _run(model, times, readings, noise, truth, x0, P0, process, ideal, read=True)
    diverged = float(times[bad]) if bad >= 0 else None
    if diverged is not None:
        P = np.full_like(P, np.inf)
    n = len(model.states)
    errors = wrap_errors(model.states, est[:, :n] - principal_chart(np.asarray(truth, float)[:, :n]))
    reason = REASONS.get(why) if diverged is not None else None
    return FilterRun(np.asarray(times), est[:, :n], sig[:, :n], errors, diverged, P[:n, :n], reason)


def principal_chart(truth: np.ndarray) -> np.ndarray:
    """``truth`` with its angles those of its rotations in the principal Z-Y-X
    chart (pitch within +-90 degrees), the chart the filter reports in: a
    simulated pitch past 90 degrees is the same attitude as pitch 180 minus
    it with roll and yaw turned half a turn."""
    truth = np.array(truth, float)
    if len(truth):
        truth[:, 9:12] = zyx_angles(rotation_zyx_array(truth[:, 9], truth[:, 10], truth[:, 11]))
    return truth


def augmented(model: PhysicalModel, noise, truth, x0, P0) -> tuple:
    """``(r, truth, x0, P0, gm)`` over the model's states and its correlated
    errors: their rows' white noise removed (``r``: variances), their errors
    added as states (zero, at their stationary σ, where not given)."""
    gm = correlated_errors(model)
    r = np.asarray(noise, float) ** 2
    n, g = len(model.states), len(gm)
    if not g:
        return r, truth, x0, P0, gm
    r = r.copy()
    r[gm[:, 0].astype(int)] = 0.0  # the error is the state's: no white part
    truth = np.asarray(truth, float)
    if truth.shape[1] == n:
        truth = np.hstack([truth, np.zeros((len(truth), g))])
    x0 = np.asarray(x0, float)
    if len(x0) == n:
        x0 = np.concatenate([x0, np.zeros(g)])
    P = np.zeros((n + g, n + g))
    P[:n, :n] = P0
    P[n:, n:] = np.diag(gm[:, 2])
    return r, truth, x0, P, gm


def _run(model, times, readings, noise, truth, x0, P0, process, ideal, read):
    from observa.filter import loop

    n, T, m = len(model.states), len(times), len(model.measurements)
    shapes = (np.shape(readings), np.shape(truth)[:1], np.shape(x0), np.shape(P0), np.shape(noise))
    if shapes != ((T, m), (T,), np.shape(x0), (n, n), (m,)) or len(x0) < n:
        raise ValueError(f"run shapes {shapes} do not fit {T} samples of {n} states")  # compiled: no bounds checks
    r, truth, x0, P0, gm = augmented(model, noise, truth, x0, P0)
    if ideal:  # the frame the step's noise is held in: three states after the rest
        k = len(P0)
        P = np.zeros((k + 3, k + 3))
        P[:k, :k] = P0
        P[k:, k:] = np.diag(np.diag(P0)[9:12])  # as well known as the attitude at the start
        P0, x0 = P, np.concatenate([x0, np.zeros(3)])
        truth = np.hstack([np.asarray(truth, float), np.zeros((len(truth), 3))])
    if np.shape(truth) != (T, len(P0)) or np.shape(x0) != (len(P0),):
        raise ValueError(f"truth {np.shape(truth)} and x0 {np.shape(x0)} do not fit {len(P0)} states")
    arrays = [np.ascontiguousarray(a, float) for a in (times, readings, r, truth, x0, P0)]
    q, q_bias = np.array(_intensities(process)), np.ascontiguousarray(bias_intensities(model))
    if not model.compiled:  # a kind that gives h(x) itself: the same loop, stepped from Python
        return _run_stepped(model, *arrays, q, q_bias, gm, ideal, read)
    ready(model)
    He, Hb = model.linear_rows
    return loop.run_filter(*arrays, He, Hb, q, q_bias, gm, ideal, ideal, read)


def ready(model: PhysicalModel, *also: str) -> None:
    """Compile, or load from numba's cache, what a filter run of ``model``
    needs, and the physical model's kernels ``also`` names (``"measure"``,
    ``"motion"``: what the command calls from Python besides), saying so on
    stderr when the cache lacks any (:func:`observa.filter.loop.ready`).
    A run calls it; a command that calls it with all it needs before
    anything else compiled gets one such line instead of one for the
    physical model, then one for the filter."""
    from observa.filter import loop

    loop.ready("filter" if model.compiled else "stepped", *also)


def _run_stepped(model, times, readings, r, truth, x0, P0, q, q_bias, gm, ideal, read):
    """:func:`observa.filter.loop.run_filter` with the measurement function
    called from Python (a non-linear kind's ``measure``), compiled steps
    inside: the same square-root error-state filter, its ``H`` in
    ``dtheta`` through the chart (``dh/d(rpy) (R E)^-1``, so such a layout
    is not filtered through pitch +-90 degrees)."""
    from observa.filter import loop
    from observa.model import kernels

    ready(model)

    def rot9(M):
        return np.ascontiguousarray(M, float).ravel()

    T, n, nm = len(times), len(x0), len(model.states)
    est, sig = np.full((T, n), np.nan), np.full((T, n), np.inf)
    rows = gm[:, 0].astype(int)
    S, ok = loop.upper_root(P0)  # P = S S^T, S upper triangular
    if not ok:
        return est, sig, 0, 1, P0
    S = loop.turn_root(S, rot9(_to_error(truth[0] if ideal else x0)))
    R = rotation_zyx_rad(*x0[9:12])
    x = x0.copy()
    e = x0 - truth[0]
    e[9:12] = _log(R @ rotation_zyx_rad(*truth[0, 9:12]).T)

    g = slice(nm, nm + len(gm))  # the correlated errors; the noise frame's three states after them (ideal)
    for k in range(T):
        if k:
            dt = times[k] - times[k - 1]
            decay = np.exp(-dt / gm[:, 1])
            if ideal:
                ref, F, Rref = kernels.error_ideal_transition(truth[k - 1], truth[k], dt)
                F[:9, n - 3:], F[:9, 9:12] = F[:9, 9:12], 0.0  # the noise held in its own frame
                Rk = rotation_zyx_rad(*truth[k, 9:12])
                ref[g] = decay * truth[k - 1, g]
                w = truth[k] - ref
                w[9:12] = _log(Rk @ Rref.reshape(3, 3).T)
                F[g, g] = np.diag(decay)
                e = F @ e - w
            else:
                x, R9, F = kernels.error_motion_step(x, rot9(R), dt)
                Rk = R = R9.reshape(3, 3)
                F[g, g] = np.diag(decay)
                x[g] = decay * x[g]
            S = loop.predict_root(S, np.ascontiguousarray(F), dt, q, q_bias, gm, rot9(Rk))
        if read and np.isfinite(readings[k]).any():
            at = truth[k] if ideal else x
            hx, Hm = model.h_and_jacobian(at[:nm])
            H = np.zeros((len(hx), n))
            H[:, :nm] = Hm
            H[:, 9:12] = Hm[:, 9:12] @ np.linalg.inv(_to_error(at))
            H[rows, nm + np.arange(len(gm))] = 1.0
            y = readings[k] - hx
            y[rows] -= at[g]
            y = model.angle_difference(y, hx)
            y = np.where(np.isfinite(H).all(axis=1), y, np.nan)  # a reading with no Jacobian is none
            if not ideal:  # nor one its own estimate says the sensor does not give (h there is a formula's)
                y = np.where(model.readable(at[:nm]), y, np.nan)
            H = np.ascontiguousarray(np.nan_to_num(H))
            if ideal:
                e, S, ok = loop.update_root(e, S, y, r, H)
            else:
                d, S, ok = loop.update_root(np.zeros(n), S, y, r, H)
                x = x + d
                R = _exp(d[9:12]) @ R
                S = loop.turn_root(S, rot9(_left_jacobian(d[9:12])))  # the reset
                x[9:12] = zyx_angles(R)
            if not ok:
                return est, sig, k, 2, P0
        if ideal:
            x = truth[k] + e
            R = _exp(e[9:12]) @ rotation_zyx_rad(*truth[k, 9:12])
            x[9:12] = zyx_angles(R)
        if not np.isfinite(x.sum()):
            return est, sig, k, 3, P0
        G = np.linalg.inv(_to_error(truth[k] if ideal else x))
        s = np.sqrt(np.sum(S**2, axis=1))
        s[9:12] = np.sqrt(np.sum((G @ S[9:12]) ** 2, axis=1))
        if not np.isfinite(s.sum()):
            return est, sig, k, 4, P0
        est[k], sig[k] = x, s
    S = loop.turn_root(S, rot9(np.linalg.inv(_to_error(truth[-1] if ideal else x))))
    return est, sig, -1, 0, S @ S.T


def _log(M: np.ndarray) -> np.ndarray:
    """``Log(M)``: the rotation vector of a rotation (short of a half turn)."""
    c = np.clip((np.trace(M) - 1) / 2, -1.0, 1.0)
    theta = np.arccos(c)
    k = 0.5 + theta**2 / 12 if theta < 1e-5 else 0.5 * theta / np.sin(theta)
    return k * np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])


def prior_only_covariance(model: PhysicalModel, times, truth, P0, process: dict = PROCESS) -> np.ndarray:
    """Final covariance of a filter that reads nothing: the prior and the
    process noise alone (the reference a state must beat to have learnt
    anything)."""
    truth = np.asarray(truth, float)
    readings = np.zeros((len(times), len(model.measurements)))
    *_, P = _run(model, times, readings, np.ones(len(model.measurements)), truth, truth[0], P0, process,
                 ideal=True, read=False)  # fmt: skip
    return P[: len(model.states), : len(model.states)]
