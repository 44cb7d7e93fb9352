"""An extended Kalman filter on the physical states, as pure functions.

``ekf_predict`` and ``ekf_update`` take arrays and return arrays; a run is a
loop over them.  The measurement function and its Jacobian are the derived
ones of :mod:`observa.physical` (generated once, evaluated fast); the
motion model is its exact SO(3) step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from observa.kinematics import rotation_zyx_rad
from observa.physical import ANGLES, PhysicalModel, body_to_euler, euler_to_body, skew

#: Random-walk intensities (per second) of the driven states, and a small
#: model-error floor on the integrated ones.
PROCESS = {"a": 4.0, "alpha": 4.0, "bias": 1e-8, "floor": 1e-8}


def process_noise(states: tuple, dt: float, process: dict = PROCESS) -> np.ndarray:
    """``Q`` for one step of a white-jerk model.

    Acceleration is a random walk of intensity ``q_a`` driving ``v`` and ``p``;
    angular acceleration one of ``q_alpha`` driving ``w``.  Integrating the
    white noise over the step gives the cross terms (``dt^3/3``, ``dt^2/2``
    ...) that a diagonal ``q dt`` would drop, and with them the velocity
    error that a changing acceleration leaves within one step.
    """
    n = len(states)
    Q = np.diag(np.full(n, process["floor"] * dt))
    index = {s: j for j, s in enumerate(states)}
    chain3 = np.array([[dt**5 / 20, dt**4 / 8, dt**3 / 6], [dt**4 / 8, dt**3 / 3, dt**2 / 2],
                       [dt**3 / 6, dt**2 / 2, dt]])  # fmt: skip
    chain2 = np.array([[dt**3 / 3, dt**2 / 2], [dt**2 / 2, dt]])
    for axis in "xyz":
        idx = [index[f"p_{axis}"], index[f"v_{axis}"], index[f"a_{axis}"]]
        Q[np.ix_(idx, idx)] += process["a"] * chain3
        idx = [index[f"w_{axis}"], index[f"alpha_{axis}"]]
        Q[np.ix_(idx, idx)] += process["alpha"] * chain2
    for s in states:
        if s.startswith("b_"):
            Q[index[s], index[s]] += process["bias"] * dt
    return Q


def ekf_predict(x: np.ndarray, P: np.ndarray, dt: float, Q: np.ndarray, model: PhysicalModel):
    """``(x, P)`` one step ahead.  (``F P F^T + Q`` is symmetric up to
    rounding; the update symmetrises.)"""
    x_new, F = model.step(x, dt)
    return x_new, F @ P @ F.T + Q


def ekf_update(x: np.ndarray, P: np.ndarray, z: np.ndarray, Rn: np.ndarray, model: PhysicalModel):
    """``(x, P, innovation)`` after the readings ``z`` with noise covariance ``Rn``."""
    hx, H = model.h_and_jacobian(x)
    return _update(x, P, z - hx, Rn, H)


def _linear_update(x, P, z, Rn, H):
    """The Kalman update of a linear reading ``z = H x + noise``."""
    return _update(x, P, z - H @ x, Rn, H)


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


def ideal_transition(model: PhysicalModel, before: np.ndarray, after: np.ndarray, dt: float):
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
    """
    ref, F = model.step(before, dt)
    R = rotation_zyx_rad(before[9], before[10], before[11])
    RE = R @ euler_to_body(before[9], before[10])
    for i in (0, 3, 6):  # p, v, a
        F[i : i + 3, 9:12] -= skew(after[i : i + 3] - ref[i : i + 3]) @ RE
    # the attitude's own residual, R_after = R_ref D, likewise held in the body frame
    D = rotation_zyx_rad(ref[9], ref[10], ref[11]).T @ rotation_zyx_rad(after[9], after[10], after[11])
    F[9:12] = body_to_euler(after[9], after[10]) @ D.T @ euler_to_body(ref[9], ref[10]) @ F[9:12]
    return ref, F


@dataclass(frozen=True)
class FilterRun:
    times: np.ndarray
    estimates: np.ndarray  # (T, n)
    sigmas: np.ndarray  # (T, n)
    errors: np.ndarray  # (T, n), angles wrapped
    diverged_at: float | None = None  # time the estimate stopped being finite


def wrap_errors(states: tuple, errors: np.ndarray) -> np.ndarray:
    out = errors.copy()
    for j, s in enumerate(states):
        if s in ANGLES:
            out[..., j] = (out[..., j] + np.pi) % (2 * np.pi) - np.pi
    return out


def run_filter(model: PhysicalModel, times, readings, noise, truth, x0, P0, process: dict = PROCESS,
               ideal: bool = False) -> FilterRun:  # fmt: skip
    """Filter a recording from ``(x0, P0)``; returns estimates, sigmas, errors.

    ``ideal`` runs the filter linearised about the true trajectory (the
    "ideal" filter of consistency studies): the error evolves by the
    Jacobians at the true state, and the readings enter through
    ``z - h(truth) - H (x - truth)``.  A standard EKF, linearised at its own
    estimates, gains information it does not have along unobservable
    directions (Jacobians at different estimates do not share the true null
    space), and a wide prior can throw it off the linear regime; neither
    should blur a check of what is observable.
    """
    x, P = np.array(x0, float), np.array(P0, float)
    Rn = np.diag(np.asarray(noise, float) ** 2)
    T, n = len(times), len(x)
    est, sig = np.empty((T, n)), np.empty((T, n))
    dt_prev, Q = None, None
    diverged = None
    with np.errstate(all="ignore"):
        for k in range(T):
            if k:
                dt = times[k] - times[k - 1]
                if dt_prev is None or abs(dt - dt_prev) > 1e-9 * dt:  # sample clocks jitter by rounding
                    Q, dt_prev = process_noise(model.states, dt, process), dt
                if ideal:
                    ref, F = ideal_transition(model, truth[k - 1], truth[k], dt)
                    x = ref + F @ (x - truth[k - 1])
                    P = F @ P @ F.T + Q
                    P = 0.5 * (P + P.T)
                else:
                    x, P = ekf_predict(x, P, dt, Q, model)
            try:
                if ideal:
                    hx, H = model.h_and_jacobian(truth[k])
                    x, P, _ = _linear_update(x, P, readings[k] - hx + H @ truth[k], Rn, H)
                else:
                    x, P, _ = ekf_update(x, P, readings[k], Rn, model)
            except np.linalg.LinAlgError:
                x = np.full_like(x, np.nan)
            if not math.isfinite(x.sum() + P.trace()):  # a NaN or inf anywhere in x or diag(P)
                diverged = float(times[k])
                est[k:], sig[k:] = np.nan, np.inf
                break
            est[k], sig[k] = x, np.sqrt(np.maximum(P.diagonal(), 0.0))
    return FilterRun(np.asarray(times), est, sig, wrap_errors(model.states, est - truth), diverged)


def prior_only_sigmas(model: PhysicalModel, times, truth, P0, process: dict = PROCESS) -> np.ndarray:
    """Final sigmas of a filter that reads nothing: the prior and the process
    noise alone (the reference a state must beat to have learnt anything)."""
    P = np.array(P0, float)
    for k in range(1, len(times)):
        dt = times[k] - times[k - 1]
        F = ideal_transition(model, truth[k - 1], truth[k], dt)[1]
        P = F @ P @ F.T + process_noise(model.states, dt, process)
    return np.sqrt(np.clip(np.diag(P), 0.0, None))
