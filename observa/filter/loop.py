"""The filter's loop, compiled: a whole run over a recording in one call.

The motion step and the measurement function are the physical model's
compiled kernels (:mod:`observa.model.kernels`), and the covariance's
square root its own (:mod:`observa.filter.root`: the process noise of one
step, the prediction and the update), inlined here in the loop over the
samples (:func:`run_filter`), which :mod:`observa.filter.ekf` calls.  Compiled with the same options and
for the same reasons (see the kernels' notes); :func:`ready` compiles a
command's kernels up front, saying so on stderr when numba's cache lacks
them.

The filter linearised about the truth (``ideal``) carries its error
``e = x - truth`` as a vector, the attitude's as ``dtheta``, and steps it
linearly, ``e' = F e - w`` (``w`` the step's process noise as the truth
realised it): an error that is not observable may grow past a half turn
without wrapping (through ``Log`` it did, and stopped a run at ``Log``'s
singularity).
"""

from __future__ import annotations

import math

import numpy as np

from observa.filter import root
from observa.model import kernels
from observa.model.compiling import A1, A2, compile_ahead, forget_stale
from observa.model.compiling import inner as _inner
from observa.model.compiling import jit as _jit
from observa.filter.root import (  # noqa: F401 - the wrappers, for the loops stepped from Python
    chain_root,
    decay_into,
    noise_root_into,
    predict_into,
    predict_root,
    process_noise,
    sigmas_into,
    turn_root,
    turn_rows,
    update_into,
    update_root,
    upper_cholesky_into,
    upper_root,
)
from observa.model.kernels import (
    body_to_euler,
    error_ideal_into,
    error_measure_into,
    error_motion_into,
    euler_to_body,
    mul,
    reset_jacobian,
    rotation,
    so3_exp,
    so3_log,
    transpose,
    zyx,
)


@_jit
def run_filter(times, readings, r, truth, x0, P0, He, Hb, q, q_bias, gm, frame, ideal, read):
    """The filter over a recording: estimates and sigmas per sample, the
    index of the first sample it could not take (``-1``: none), why
    (a code of :data:`observa.filter.ekf.REASONS`; 0: none) and the last covariance.

    An error-state filter on SO(3): it keeps a nominal rotation ``R`` and
    carries the attitude in its covariance as ``dtheta``, ``R_true =
    Exp(dtheta) R``; after each update the estimated ``dtheta`` is folded
    into ``R`` and reset.  So it passes pitch +-90 degrees.  The estimates
    report ``R``'s Z-Y-X angles; ``P0``, the sigmas and the last covariance
    are in the angles (turned by ``d(rpy)/d(dtheta) = E^-1 R^T`` at the estimate,
    or, for the ideal filter, at the truth it is linearised about; singular
    at +-90 degrees, where the state the angles report is not).

    The states: the 18 kinematic ones, the biases (``Hb``'s columns), then
    one first-order Gauss-Markov error per row of ``gm`` (``[reading row,
    tau, variance]``: it adds to that reading, decays by ``exp(-dt/tau)``
    and is driven to keep its variance).  ``truth`` holds all of them.
    A reading that is NaN is not taken at that sample.  ``ideal``
    linearises about ``truth``; with ``frame`` the step's process noise, as
    the truth realised it, is held in a frame of its own, the last three
    states (:func:`observa.filter.ekf.ideal_transition`): ``F``'s
    ``-[r]x`` goes to their columns instead of the attitude's.
    ``read=False`` skips the updates (a filter that reads nothing).  ``q``: ``(q_a, q_alpha, floor)``; ``q_bias``:
    each bias's random-walk intensity.  Every work array is allocated here,
    once.
    """
    T, n, m = times.shape[0], x0.shape[0], He.shape[0]
    n_model = 18 + Hb.shape[1]
    est, sig = np.full((T, n), np.nan), np.full((T, n), np.inf)
    U, F, W = np.empty((n, n)), np.empty((n, n)), np.zeros((n, 2 * n))
    ref, x_next, e, w = np.empty(n), np.empty(n), np.zeros(n), np.empty(n)
    phi, dphi, hx, H = np.empty(He.shape[1]), np.zeros((He.shape[1], 18)), np.empty(m), np.zeros((m, n))
    y, dx, f, K, out = np.empty(m), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    for g in range(gm.shape[0]):  # a Gauss-Markov error adds to its reading
        H[int(gm[g, 0]), n_model + g] = 1.0
    if not upper_cholesky_into(P0, U):
        return est, sig, 0, 1, P0.copy()
    x = x0.copy()
    R = rotation(x0[9], x0[10], x0[11])
    at = truth[0] if ideal else x0  # P0 in the angles at the point the filter is linearised at
    turn_rows(U, mul(rotation(at[9], at[10], at[11]), euler_to_body(at[9], at[10])))
    if ideal:  # the error about the truth, carried as a vector
        for i in range(n):
            e[i] = x0[i] - truth[0, i]
        e[9], e[10], e[11] = so3_log(mul(R, transpose(rotation(truth[0, 9], truth[0, 10], truth[0, 11]))))
    dt_prev, lt, lr = -1.0, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    bad, reason = -1, 0
    for k in range(T):
        if k:
            dt = times[k] - times[k - 1]
            if abs(dt - dt_prev) > 1e-9 * dt:  # sample clocks jitter by rounding
                lt, lr, dt_prev = chain_root(dt, q[0], q[2]), chain_root(dt, q[1], q[2]), dt
            if ideal:  # e' = F e - w, F at the truth, w the step's noise as realised
                Rref = error_ideal_into(truth[k - 1], truth[k], dt, ref, F)
                if frame:  # the noise's realisation held in its own frame (the last three states), not the body's
                    for i in range(9):
                        for c in range(3):
                            F[i, n - 3 + c] = F[i, 9 + c]
                            F[i, 9 + c] = 0.0
                Rk = rotation(truth[k, 9], truth[k, 10], truth[k, 11])
                for g in range(gm.shape[0]):
                    ref[n_model + g] = math.exp(-dt / gm[g, 1]) * truth[k - 1, n_model + g]
                for i in range(n):
                    w[i] = truth[k, i] - ref[i]
                w[9], w[10], w[11] = so3_log(mul(Rk, transpose(Rref)))
            else:
                Rk = error_motion_into(x, R, dt, 0.5 * dt, 0.5 * dt * dt, x_next, F)
                R = Rk
            decay_into(F, gm, n_model, dt)
            if ideal:
                for i in range(n):
                    s = -w[i]
                    for j in range(n):
                        a = F[i, j]
                        if a != 0.0:
                            s += a * e[j]
                    x_next[i] = s
                e, x_next = x_next, e
            else:
                for g in range(gm.shape[0]):
                    x_next[n_model + g] = F[n_model + g, n_model + g] * x[n_model + g]
                x, x_next = x_next, x
            noise_root_into(W, n, dt, lt, lr, q_bias, gm, Rk)
            predict_into(U, F, W)
        if read:
            any_reading = False
            for i in range(m):
                if math.isfinite(readings[k, i]):
                    any_reading = True
                    break
            if any_reading:
                lin = truth[k] if ideal else x
                Rl = rotation(lin[9], lin[10], lin[11]) if ideal else R
                error_measure_into(lin, Rl, He, Hb, phi, dphi, hx, H)
                for i in range(m):
                    y[i] = readings[k, i] - hx[i]
                for g in range(gm.shape[0]):
                    y[int(gm[g, 0])] -= lin[n_model + g]
                if ideal:
                    ok = update_into(e, U, y, r, H, f, K)
                else:
                    for i in range(n):
                        dx[i] = 0.0
                    ok = update_into(dx, U, y, r, H, f, K)
                    for i in range(n):  # fold the error into the estimate, and reset it
                        x[i] += dx[i]
                    R = mul(so3_exp(dx[9], dx[10], dx[11])[0], R)
                    x[9], x[10], x[11] = zyx(R)
                    turn_rows(U, reset_jacobian(dx[9], dx[10], dx[11]))
                if not ok:
                    bad, reason = k, 2
                    break
        if ideal:  # the estimate the error stands for
            for i in range(n):
                x[i] = truth[k, i] + e[i]
            R = mul(so3_exp(e[9], e[10], e[11])[0], rotation(truth[k, 9], truth[k, 10], truth[k, 11]))
            x[9], x[10], x[11] = zyx(R)
        total = 0.0
        for i in range(n):
            total += x[i]
        if not math.isfinite(total):
            bad, reason = k, 3
            break
        at = truth[k] if ideal else x
        G = mul(body_to_euler(at[9], at[10]), transpose(rotation(at[9], at[10], at[11])))
        if not sigmas_into(U, G, out):
            bad, reason = k, 4
            break
        for i in range(n):
            est[k, i] = x[i]
            sig[k, i] = out[i]
    P = np.empty((n, n))
    if bad < 0:
        at = truth[T - 1] if ideal else x
        turn_rows(U, mul(body_to_euler(at[9], at[10]), transpose(rotation(at[9], at[10], at[11]))))
    for i in range(n):
        for j in range(i, n):
            s = 0.0
            for k in range(j, n):
                s += U[i, k] * U[j, k]
            P[i, j] = s
            P[j, i] = s
    return est, sig, bad, reason, P


# -- compiling up front --------------------------------------------------------------

#: What each filter needs compiled (the argument types as the Python callers
#: pass them), and about how many seconds each takes to compile on this
#: 2-core machine after the entries before it (callees compile with their
#: first caller): the compiled loop, and the steps of a filter stepped from
#: Python (a kind that gives h(x) itself; the invariant EKF).
_ROOTS = ((predict_root, (A2, A2, "float64", A1, A1, A2, A1), 1.5), (update_root, (A1, A2, A1, A1, A2), 0.5),
          (turn_root, (A2, A1), 0.4), (upper_root, (A2,), 0.4),
          (kernels.error_motion_step, (A1, A1, "float64"), 0.8))  # fmt: skip
_GROUPS = {
    "filter": ((run_filter, (A1, A2, A1, A2, A1, A2, A2, A2, A1, A1, A2, "boolean", "boolean", "boolean"), 7.5),),
    "stepped": _ROOTS + ((kernels.error_ideal_transition, (A1, A1, "float64"), 0.5),),
    "invariant": _ROOTS,
}  # fmt: skip
#: The physical model's groups (:data:`observa.model.kernels.GROUPS`) a filter calls from Python too.
_ALSO = {"filter": (), "stepped": ("measure",), "invariant": ("measure",)}
_ready: set = set()


def ready(*needs: str) -> None:
    """Compile (or load from the cache) what the filters ``needs`` names
    (``"filter"``: the compiled loop; ``"stepped"``, ``"invariant"``: the
    steps those loops stepped from Python call) and the physical model's
    groups it names (``"measure"``, ``"motion"``: what else the command
    calls from Python), with one notice on stderr when the cache lacks any
    (:func:`observa.model.compiling.compile_ahead`)."""
    key = frozenset(needs)
    if key not in _ready:
        groups = dict.fromkeys(g for need in needs for g in (*_ALSO.get(need, ()), need))
        # the physical model's first: the figures are what each adds to those before it
        todo = dict.fromkeys(e for g in sorted(groups, key=lambda g: g in _GROUPS)
                             for e in _GROUPS.get(g) or kernels.GROUPS[g])  # fmt: skip
        compile_ahead(tuple(todo), "the filter", lock_at=kernels.h_and_jacobian)
        _ready.add(key)


forget_stale(run_filter, "loop", (__file__, root.__file__, *kernels.source_files()))
