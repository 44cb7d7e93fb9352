"""An extended Kalman filter on the physical states.

``ekf_predict`` and ``ekf_update`` are the numpy reference: pure functions
of arrays, readable, and run beside the compiled loop in a test.  A run
(:func:`run_filter`) is that loop compiled (:mod:`observa.model.kernels`): the
same motion step and measurement function, the readings taken one at a
time (a scalar update each: the batch Joseph update of the reference, to
rounding, at a cost linear in the readings), which in numpy would spend its
time in call overhead.  The measurement function and
its Jacobian are the derived ones of :mod:`observa.model.physical`; the motion
model is its exact SO(3) step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from observa.model.physical import ANGLES, KINEMATIC, PhysicalModel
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


def ekf_predict(x: np.ndarray, P: np.ndarray, dt: float, Q: np.ndarray, model: PhysicalModel):
    """``(x, P)`` one step ahead.  (``F P F^T + Q`` is symmetric up to
    rounding; the update symmetrises.)"""
    x_new, F = model.step(x, dt)
    return x_new, F @ P @ F.T + Q


def ekf_update(x: np.ndarray, P: np.ndarray, z: np.ndarray, Rn: np.ndarray, model: PhysicalModel):
    """``(x, P, innovation)`` after the readings ``z`` with noise covariance ``Rn``."""
    hx, H = model.h_and_jacobian(x)
    return _update(x, P, z - hx, Rn, H)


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
    return FilterRun(np.asarray(times), est, sig, wrap_errors(model.states, est - truth), diverged, P)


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
    called from Python (a non-linear kind's ``measure``), compiled steps inside."""
    from observa.model import kernels

    ready(model)
    T, n = len(times), len(x0)
    x, P = x0.copy(), P0.copy()
    est, sig = np.empty((T, n)), np.empty((T, n))
    Q, dt_prev = np.zeros((n, n)), -1.0
    for k in range(T):
        if k:
            dt = times[k] - times[k - 1]
            if abs(dt - dt_prev) > 1e-9 * dt:
                Q, dt_prev = kernels.process_noise(n, dt, q[0], q[1], q_bias, q[2]), dt
            if ideal:
                ref, F = kernels.ideal_transition(truth[k - 1], truth[k], dt)
                x = ref + F @ (x - truth[k - 1])
            else:
                x, F = kernels.motion_step(x, dt, False)
            P = F @ P @ F.T + Q
        if read:
            at = truth[k] if ideal else x
            hx, H = model.h_and_jacobian(at)
            y = readings[k] - hx - (H @ (x - truth[k]) if ideal else 0.0)
            x, P, ok = kernels.joseph_update(x, P, y, r, np.ascontiguousarray(H))
            if not ok:
                est[k:], sig[k:] = np.nan, np.inf
                return est, sig, k, P
        if not np.isfinite(x.sum() + np.trace(P)):
            est[k:], sig[k:] = np.nan, np.inf
            return est, sig, k, P
        est[k], sig[k] = x, np.sqrt(np.maximum(np.diag(P), 0.0))
    return est, sig, -1, P


def prior_only_covariance(model: PhysicalModel, times, truth, P0, process: dict = PROCESS) -> np.ndarray:
    """Final covariance of a filter that reads nothing: the prior and the
    process noise alone (the reference a state must beat to have learnt
    anything)."""
    truth = np.asarray(truth, float)
    readings = np.zeros((len(times), len(model.measurements)))
    *_, P = _run(model, times, readings, np.ones(len(model.measurements)), truth, truth[0], P0, process,
                 ideal=True, read=False)  # fmt: skip
    return P
