"""An extended Kalman filter on the physical states.

``ekf_predict`` and ``ekf_update`` are the numpy reference: pure functions
of arrays, readable, and run beside the compiled loop in a test.  A run
(:func:`run_filter`) is that loop compiled (:mod:`observa.model.kernels`): the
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

from observa.model.kinematics import rotation_zyx_array, rotation_zyx_rad, zyx_angles
from observa.model.physical import ANGLES, KINEMATIC, PhysicalModel, euler_to_body
from observa.model.symbols import bias_owner

#: Random-walk intensities (per second) of the driven states, and a small
#: model-error floor on the integrated ones.
PROCESS = {"a": 4.0, "alpha": 4.0, "bias": 1e-8, "floor": 1e-8}


def process_noise(states: tuple, dt: float, process: dict = PROCESS, bias=None) -> np.ndarray:
    """``Q`` for one step of a white-jerk model (compiled:
    :func:`observa.model.kernels.process_noise`).

    Acceleration is a random walk of intensity ``q_a`` driving ``v`` and ``p``;
    angular acceleration one of ``q_alpha`` driving ``w``; the biases random
    walks of ``q_bias``.  Integrating the white noise over the step gives the
    cross terms (``dt^3/3``, ``dt^2/2`` ...) that a diagonal ``q dt`` would
    drop, and with them the velocity error that a changing acceleration
    leaves within one step.
    """
    from observa.model import kernels

    if tuple(states[:18]) != KINEMATIC or not all(s.startswith("b_") for s in states[18:]):
        raise ValueError("states must be the kinematic states, then biases")
    q_a, q_alpha, floor = _intensities(process)
    q_bias = np.full(len(states) - 18, float(process["bias"])) if bias is None else np.asarray(bias, float)
    return kernels.process_noise(len(states), float(dt), q_a, q_alpha, q_bias, floor)


def _intensities(process: dict) -> tuple:
    return float(process["a"]), float(process["alpha"]), float(process["floor"])


def bias_intensities(model: PhysicalModel, process: dict = PROCESS) -> np.ndarray:
    """Each bias state's random-walk intensity: the process floor plus its
    sensor's ``bias_random_walk`` squared (per second)."""
    sensors = {s.name: s for s in model.layout.sensors}
    out = []
    for b in model.biases:
        sensor = bias_owner(b, sensors)
        walk = sensor.option("bias_random_walk", 0.0) if sensor is not None else 0.0
        out.append(float(process["bias"]) + walk**2)
    return np.array(out, dtype=float)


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


def ekf_predict(x: np.ndarray, P: np.ndarray, dt: float, Q: np.ndarray, model: PhysicalModel):
    """``(x, P)`` one step ahead, ``P`` in the state's angles.

    The compiled filter carries the attitude error as ``dtheta`` (``R_true =
    Exp(dtheta) R``, world axes); here the same filter is written through the
    Z-Y-X chart instead: ``P`` turned into ``dtheta`` by ``R E(rpy)``
    (``dtheta = R E d(rpy)``), stepped with the chart's Jacobian turned likewise, ``Q`` added
    in ``dtheta`` (its floor on the attitude is the error state's), turned
    back at the new angles.  (``F P F^T + Q`` is symmetric up to rounding;
    the update symmetrises.)"""
    x_new, F = model.step(x, dt)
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
    dx, Pd, y = _update(np.zeros_like(x), _turn(P, E), z - hx, Rn, Hd)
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
    for the filter linearised about the true trajectory.

    The true trajectory is not a solution of the noise-free model: its
    acceleration changes, and ``after - f(before)`` in ``p``, ``v`` and ``a``
    is that step's process noise.  Linearising with the noise held fixed in
    the world frame treats it as a known input, and a known input makes a
    rotated trajectory distinguishable: a filter would "learn" tilt from
    accelerometers alone, although with isotropic noise the rotated input
    sequence is exactly as likely (the exact symmetry the dynamic view
    keeps).  So the step's noise is held fixed in the body frame instead,
    ``after = f(before) + R(attitude) c`` with ``c`` constant (the same
    stochastic model, as the noise is isotropic), and ``F`` gains its
    derivative through the attitude, ``-[r]x R E``.  Then the linearised
    model keeps every symmetry of the nonlinear one: the consistency
    condition of observability-constrained filters (Huang, Mourikis and
    Roumeliotis, 2010), met here without knowing the unobservable directions.

    ``F`` here is in the Z-Y-X angles; the filter loop uses the same step
    with the attitude in ``dtheta`` (:func:`observa.model.kernels.error_ideal_transition`:
    ``-[r]x`` for ``-[r]x R E``, and the attitude's residual leaves
    ``dtheta`` as it is), the two the same linearisation in two coordinates.
    """
    from observa.model import kernels

    return kernels.ideal_transition(np.asarray(before, float), np.asarray(after, float), float(dt))


@dataclass(frozen=True)
class FilterRun:
    times: np.ndarray
    estimates: np.ndarray  # (T, n)
    sigmas: np.ndarray  # (T, n)
    errors: np.ndarray  # (T, n), angles wrapped
    diverged_at: float | None = None  # time the estimate stopped being finite
    covariance: np.ndarray | None = None  # the last one


def wrap_errors(states: tuple, errors: np.ndarray) -> np.ndarray:
    out = errors.copy()
    for j, s in enumerate(states):
        if s in ANGLES:
            out[..., j] = (out[..., j] + np.pi) % (2 * np.pi) - np.pi
    return out


def run_filter(model: PhysicalModel, times, readings, noise, truth, x0, P0, process: dict = PROCESS,
               ideal: bool = False) -> FilterRun:  # fmt: skip
    """Filter a recording from ``(x0, P0)``; returns estimates, sigmas, errors.

    The loop is compiled (:func:`observa.model.kernels.run_filter`): the same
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
    """
    est, sig, bad, P = _run(model, times, readings, noise, truth, x0, P0, process, ideal, read=True)
    diverged = float(times[bad]) if bad >= 0 else None
    if diverged is not None:
        P = np.full_like(P, np.inf)
    return FilterRun(np.asarray(times), est, sig, wrap_errors(model.states, est - principal_chart(truth)), diverged, P)


def principal_chart(truth: np.ndarray) -> np.ndarray:
    """``truth`` with its angles those of its rotations in the principal Z-Y-X
    chart (pitch within +-90 degrees), the chart the filter reports in: a
    simulated pitch past 90 degrees is the same attitude as pitch 180 minus
    it with roll and yaw turned half a turn."""
    truth = np.array(truth, float)
    if len(truth):
        truth[:, 9:12] = zyx_angles(rotation_zyx_array(truth[:, 9], truth[:, 10], truth[:, 11]))
    return truth


def _run(model, times, readings, noise, truth, x0, P0, process, ideal, read):
    from observa.model import kernels

    n, T = len(model.states), len(times)
    shapes = (np.shape(readings), np.shape(truth), np.shape(x0), np.shape(P0), np.shape(noise))
    if shapes != ((T, len(model.measurements)), (T, n), (n,), (n, n), (len(model.measurements),)):
        raise ValueError(f"run shapes {shapes} do not fit {T} samples of {n} states")  # compiled: no bounds checks
    arrays = [np.ascontiguousarray(a, float) for a in (times, readings, np.asarray(noise, float) ** 2, truth, x0, P0)]
    if not model.compiled:  # a kind that gives h(x) itself: the same loop, stepped from Python
        return _run_stepped(model, *arrays, np.array(_intensities(process)), bias_intensities(model, process),
                            ideal, read)  # fmt: skip
    ready(model)
    He, Hb = model.linear_rows
    return kernels.run_filter(*arrays, He, Hb, np.array(_intensities(process)), bias_intensities(model, process),
                              ideal, read)  # fmt: skip


def ready(model: PhysicalModel) -> None:
    """Compile, or load from numba's cache, what a filter run of ``model``
    needs (the motion model and the measurement function too), saying so on
    stderr when the cache lacks it (:func:`observa.model.kernels.ready`).
    A run calls it; a command that calls it before anything else compiled
    gets one such line instead of one for the physical model, then one for
    the filter."""
    from observa.model import kernels

    kernels.ready("filter" if model.compiled else "stepped")


def _run_stepped(model, times, readings, r, truth, x0, P0, q, q_bias, ideal, read):
    """:func:`observa.model.kernels.run_filter` with the measurement function
    called from Python (a non-linear kind's ``measure``), compiled steps
    inside: the same error-state filter, its ``H`` in ``dtheta`` through the
    chart (``dh/d(rpy) (R E)^-1``, so such a layout is not filtered through
    pitch +-90 degrees)."""
    from observa.model import kernels

    ready(model)
    T, n = len(times), len(x0)
    x, P = x0.copy(), _turn(P0, _to_error(truth[0] if ideal else x0))
    R = rotation_zyx_rad(*x0[9:12])
    est, sig = np.empty((T, n)), np.empty((T, n))
    Q, dt_prev = np.zeros((n, n)), -1.0

    def log(M):
        c = np.clip((np.trace(M) - 1) / 2, -1.0, 1.0)
        theta = np.arccos(c)
        k = 0.5 + theta**2 / 12 if theta < 1e-5 else 0.5 * theta / np.sin(theta)
        return k * np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])

    def error(at, R_at):
        d = x - at
        d[9:12] = log(R @ R_at.T)
        return d

    for k in range(T):
        if k:
            dt = times[k] - times[k - 1]
            if abs(dt - dt_prev) > 1e-9 * dt:
                Q, dt_prev = kernels.process_noise(n, dt, q[0], q[1], q_bias, q[2]), dt
            if ideal:
                d = error(truth[k - 1], rotation_zyx_rad(*truth[k - 1, 9:12]))
                ref, F, Rref = kernels.error_ideal_transition(truth[k - 1], truth[k], dt)
                x = ref + F @ d
                R = _exp(x[9:12] - ref[9:12]) @ Rref.reshape(3, 3)
            else:
                x, R9, F = kernels.error_motion_step(x, np.ascontiguousarray(R.ravel()), dt)
                R = R9.reshape(3, 3)
            x[9:12] = zyx_angles(R)
            P = F @ P @ F.T + Q
        if read:
            at = truth[k] if ideal else x
            R_at = rotation_zyx_rad(*at[9:12]) if ideal else R
            hx, H = model.h_and_jacobian(at)
            H = H.copy()
            H[:, 9:12] = H[:, 9:12] @ np.linalg.inv(_to_error(at))
            d = error(at, R_at) if ideal else np.zeros(n)
            y = readings[k] - hx - H @ d
            got = np.isfinite(y) & np.isfinite(H).all(axis=1)  # a missing reading (NaN) is no reading
            ok = True
            if got.all():
                d, P, ok = kernels.joseph_update(d, P, y, r, np.ascontiguousarray(H))
            elif got.any():
                d, P, ok = kernels.joseph_update(d, P, y[got], r[got], np.ascontiguousarray(H[got]))
            if not ok:
                est[k:], sig[k:] = np.nan, np.inf
                return est, sig, k, P
            x = at + d
            R = _exp(d[9:12]) @ R_at
            if not ideal:  # the reset's Jacobian J_l(d) = J_r(d)^T
                P = _turn(P, _left_jacobian(d[9:12]))
            x[9:12] = zyx_angles(R)
        if not np.isfinite(x.sum() + np.trace(P)):
            est[k:], sig[k:] = np.nan, np.inf
            return est, sig, k, P
        G = np.linalg.inv(_to_error(truth[k] if ideal else x))
        est[k], sig[k] = x, np.sqrt(np.maximum(np.diag(P), 0.0))
        sig[k, 9:12] = np.sqrt(np.maximum(np.diag(G @ P[9:12, 9:12] @ G.T), 0.0))
    return est, sig, -1, _turn(P, np.linalg.inv(_to_error(truth[-1] if ideal else x)))


def prior_only_covariance(model: PhysicalModel, times, truth, P0, process: dict = PROCESS) -> np.ndarray:
    """Final covariance of a filter that reads nothing: the prior and the
    process noise alone (the reference a state must beat to have learnt
    anything)."""
    truth = np.asarray(truth, float)
    readings = np.zeros((len(times), len(model.measurements)))
    *_, P = _run(model, times, readings, np.ones(len(model.measurements)), truth, truth[0], P0, process,
                 ideal=True, read=False)  # fmt: skip
    return P
