"""The filter's loop, compiled: a whole run over a recording in one call.

The motion step and the measurement function are the physical model's
compiled kernels (:mod:`observa.model.kernels`), inlined here; what is the
filter's own lives here: the process noise of one step, the covariance's
propagation and update, and the loop over the samples (:func:`run_filter`),
which :mod:`observa.filter.ekf` calls.  Compiled with the same options and
for the same reasons (see the kernels' notes); :func:`ready` compiles a
command's kernels up front, saying so on stderr when numba's cache lacks
them.

**A square root of the covariance.**  The loop carries an upper
triangular ``U`` with ``P = U U^T``, never ``P``: its entries span the
square root of ``P``'s range, so a state learnt to 1e-5 beside one that
drifts to 1e4 (depth sensors' position, an accelerometer alone under
tumble) keeps its digits, where ``P`` needed 1e-10 against 1e8 and
rounding made it indefinite (the covariance filter then stopped,
"diverged", on layouts whose unobservable states merely grow).  In the
state order (``p v a``, ``dtheta w alpha``, biases, correlated errors)
the motion step's ``F`` is upper triangular, and so is the square root
``L_Q`` of one step's process noise as written here: so ``[F U, L_Q]``
is a pair of triangles, made one by a Householder reflection per row from
the right (about a sixth of the work of a general triangularisation).
Each reading is Carlson's scalar update, which keeps ``U`` triangular:
exact conditioning on one more reading, so ``P`` stays positive
semidefinite by construction, with a zero noise too.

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

from observa.model import kernels
from observa.model.compiling import A1, A2, compile_ahead, forget_stale
from observa.model.compiling import inner as _inner
from observa.model.compiling import jit as _jit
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


# -- the process noise of one step, as an upper triangular square root --------------


@_inner
def _chain_root(dt, q, floor):
    """The upper triangular ``U`` with ``U U^T`` one step of a white-jerk
    chain (a value, its rate, its acceleration): ``q`` times its Gramian
    plus ``floor dt`` on each; ``(u00, u01, u02, u11, u12, u22)``."""
    k00 = q * dt**5 / 20 + floor * dt
    k01, k02 = q * dt**4 / 8, q * dt**3 / 6
    k11 = q * dt**3 / 3 + floor * dt
    k12 = q * dt**2 / 2
    k22 = q * dt + floor * dt
    u22 = math.sqrt(k22)
    u02, u12 = k02 / u22, k12 / u22
    u11 = math.sqrt(k11 - u12 * u12)
    u01 = (k01 - u02 * u12) / u11
    u00 = math.sqrt(k00 - u01 * u01 - u02 * u02)
    return u00, u01, u02, u11, u12, u22


@_inner
def _noise_root_into(W, n, dt, lt, lr, q_bias, gm, Rn):
    """``L_Q`` (upper triangular, ``Q = L_Q L_Q^T``) into ``W[:, n:2n]``: for
    each axis the translation chain (``p, v, a``: white jerk in the world,
    ``lt`` its chain root), the attitude chain (``dtheta`` in world axes,
    ``w`` and ``alpha`` in the body: white angular jerk in the body, ``lr``;
    with ``T = diag(Rn, I, I)``, ``Rn`` the rotation after the step, the
    root is ``T (lr (x) I) diag(Rn^T, I, I)``, whose ``dtheta`` diagonal
    block is ``lr[0] I``), each bias's random walk (``q_bias`` per second)
    and each Gauss-Markov error's drive ``var (1 - phi^2)``."""
    for i in range(n):
        for j in range(n, 2 * n):
            W[i, j] = 0.0
    for a in range(3):
        p, v, c = a, 3 + a, 6 + a
        W[p, n + p], W[p, n + v], W[p, n + c] = lt[0], lt[1], lt[2]
        W[v, n + v], W[v, n + c] = lt[3], lt[4]
        W[c, n + c] = lt[5]
        t, w, al = 9 + a, 12 + a, 15 + a
        W[t, n + t] = lr[0]
        for b in range(3):
            W[9 + b, n + w] = lr[1] * Rn[3 * b + a]
            W[9 + b, n + al] = lr[2] * Rn[3 * b + a]
        W[w, n + w], W[w, n + al] = lr[3], lr[4]
        W[al, n + al] = lr[5]
    nb = q_bias.shape[0]
    for b in range(nb):
        W[18 + b, n + 18 + b] = math.sqrt(q_bias[b] * dt)
    for g in range(gm.shape[0]):
        phi = math.exp(-dt / gm[g, 1])
        k = 18 + nb + g
        W[k, n + k] = math.sqrt(gm[g, 2] * (1.0 - phi * phi))


@_inner
def _decay_into(F, gm, n_model, dt):
    """Each Gauss-Markov error decays by ``exp(-dt / tau)`` over the step."""
    for g in range(gm.shape[0]):
        k = n_model + g
        F[k, k] = math.exp(-dt / gm[g, 1])


# -- the square root's prediction and update ----------------------------------------


@_inner
def _predict_into(U, F, W):
    """``U <- an upper triangular root of F U U^T F^T + L_Q L_Q^T``, ``L_Q``
    already in ``W[:, n:]``.  ``W[:, :n] = F U`` (a product of upper
    triangles); then, from the last row up, one Householder reflection from
    the right folds row ``k``'s entries of the second triangle (columns
    ``k..n-1`` of ``L_Q``, filled in above by the rows below) into its
    diagonal, leaving the rows below as they were."""
    n = U.shape[0]
    for i in range(n):
        for j in range(n):
            W[i, j] = 0.0
        for k in range(n):  # F is upper triangular: the product is
            a = F[i, k]
            if a != 0.0:
                for j in range(k, n):
                    W[i, j] += a * U[k, j]
    for k in range(n - 1, -1, -1):
        tail = 0.0
        for j in range(n + k, 2 * n):
            tail += W[k, j] * W[k, j]
        if tail == 0.0:
            continue
        pivot = W[k, k]
        norm = math.sqrt(pivot * pivot + tail)
        alpha = -norm if pivot >= 0.0 else norm
        v0 = pivot - alpha
        beta = 1.0 / (norm * (norm + abs(pivot)))  # 2 / |v|^2
        for i in range(k):
            d = W[i, k] * v0
            for j in range(n + k, 2 * n):
                d += W[i, j] * W[k, j]
            d *= beta
            if d != 0.0:
                W[i, k] -= d * v0
                for j in range(n + k, 2 * n):
                    W[i, j] -= d * W[k, j]
        W[k, k] = alpha
        for j in range(n + k, 2 * n):
            W[k, j] = 0.0
    for i in range(n):
        for j in range(n):
            U[i, j] = W[i, j]


@_inner
def _update_into(dx, U, y, r, H, f, K):
    """The readings one at a time, in place (Carlson's triangular update):
    reading ``i`` enters with innovation ``y_i - H_i dx``; with ``f = U^T
    h`` and ``s_j = r + f_0^2 + ... + f_j^2``, column ``j`` of ``U`` becomes
    ``sqrt(s_{j-1}/s_j) U_j - f_j / sqrt(s_{j-1} s_j) K``, ``K`` the sum of
    ``f_k U_k`` before it, and the gain is ``K / s``.  With a diagonal noise
    covariance this is the batch update of a linearised model to rounding.
    A reading that is not a number (missing, or not taken at this time) is
    skipped, as is one that carries nothing (no noise and no uncertainty
    along it).  Returns False when an innovation variance is not a finite
    number.  ``f``, ``K`` (n): work space."""
    n, m = U.shape[0], H.shape[0]
    for i in range(m):
        e = y[i]
        if not math.isfinite(e):
            continue
        for j in range(n):
            f[j] = 0.0
            K[j] = 0.0
        for k in range(n):
            h = H[i, k]
            if h != 0.0:
                e -= h * dx[k]
                for j in range(k, n):
                    f[j] += h * U[k, j]
        s = r[i]
        for j in range(n):
            s += f[j] * f[j]
        if not math.isfinite(s):
            return False
        if s <= 0.0:
            continue
        s = r[i]
        for j in range(n):
            fj = f[j]
            if fj == 0.0:
                continue
            s_new = s + fj * fj
            if s > 0.0:
                a, b = math.sqrt(s / s_new), fj / math.sqrt(s * s_new)
            else:  # an exact reading: the first direction it sees is known from here on
                a, b = 0.0, 0.0
            for i_ in range(j + 1):
                u = U[i_, j]
                U[i_, j] = a * u - b * K[i_]
                K[i_] += fj * u
            s = s_new
        c = e / s
        for a_ in range(n):
            dx[a_] += K[a_] * c
    return True


@_inner
def _turn_rows(U, A):
    """``U <- T U`` (so ``P <- T P T^T``), ``T`` the identity but ``A`` on the
    attitude block, then columns 9-11 turned among themselves (Givens
    rotations from the right, which leave ``U U^T`` as it is) so that ``U``
    is upper triangular again."""
    n = U.shape[1]
    for j in range(9, n):
        f0, f1, f2 = U[9, j], U[10, j], U[11, j]
        U[9, j] = A[0] * f0 + A[1] * f1 + A[2] * f2
        U[10, j] = A[3] * f0 + A[4] * f1 + A[5] * f2
        U[11, j] = A[6] * f0 + A[7] * f1 + A[8] * f2
    for row, c0, c1 in ((11, 9, 11), (11, 10, 11), (10, 9, 10)):  # zero U[row, c0] into U[row, c1]
        a, b = U[row, c1], U[row, c0]
        h = math.hypot(a, b)
        if b == 0.0 or h == 0.0:
            continue
        c, s = a / h, b / h
        for i in range(row):
            u1, u0 = U[i, c1], U[i, c0]
            U[i, c1] = c * u1 + s * u0
            U[i, c0] = c * u0 - s * u1
        U[row, c1], U[row, c0] = h, 0.0


@_inner
def _upper_cholesky_into(P, U):
    """The upper triangular ``U`` with ``U U^T = P``; False when ``P`` is not positive definite."""
    n = P.shape[0]
    for i in range(n):
        for j in range(n):
            U[i, j] = 0.0
    for j in range(n - 1, -1, -1):
        d = P[j, j]
        for k in range(j + 1, n):
            d -= U[j, k] * U[j, k]
        if not d > 0.0:
            return False
        d = math.sqrt(d)
        U[j, j] = d
        for i in range(j):
            s = P[i, j]
            for k in range(j + 1, n):
                s -= U[i, k] * U[j, k]
            U[i, j] = s / d
    return True


@_inner
def _sigmas_into(U, G, out):
    """Each state's σ (the norm of its row of ``U``) into ``out``; the angles'
    from the rows of ``G U`` on the attitude block.  False when one is not finite."""
    n = U.shape[0]
    for i in range(n):
        s = 0.0
        for j in range(i, n):
            s += U[i, j] * U[i, j]
        out[i] = math.sqrt(s)
    for a in range(3):
        s = 0.0
        for j in range(9, n):
            t = G[3 * a] * U[9, j] + G[3 * a + 1] * U[10, j] + G[3 * a + 2] * U[11, j]
            s += t * t
        out[9 + a] = math.sqrt(s)
    total = 0.0
    for i in range(n):
        total += out[i]
    return math.isfinite(total)


# -- called from Python --------------------------------------------------------------


@_jit
def process_noise(n, dt, q_a, q_alpha, q_bias, floor, gm, R9):
    """``Q`` of one step (see :func:`_noise_root_into`; ``R9`` the rotation
    after the step, nine entries row by row): ``L_Q L_Q^T``."""
    W = np.zeros((n, 2 * n))
    lt, lr = _chain_root(dt, q_a, floor), _chain_root(dt, q_alpha, floor)
    _noise_root_into(W, n, dt, lt, lr, q_bias, gm, kernels.load(R9))
    Q = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            s = 0.0
            for k in range(n, 2 * n):
                s += W[i, k] * W[j, k]
            Q[i, j] = s
    return Q


@_jit
def predict_root(U, F, dt, q, q_bias, gm, R9):
    """``U`` after one prediction with ``F`` (upper triangular) and the
    process noise of :func:`process_noise` (a new array)."""
    n = U.shape[0]
    W = np.zeros((n, 2 * n))
    _noise_root_into(W, n, dt, _chain_root(dt, q[0], q[2]), _chain_root(dt, q[1], q[2]), q_bias, gm,
                     kernels.load(R9))  # fmt: skip
    out = U.copy()
    _predict_into(out, F, W)
    return out


@_jit
def update_root(dx, U, y, r, H):
    """``(dx, U, ok)`` after the readings (:func:`_update_into`), new arrays."""
    n = U.shape[0]
    d, out = dx.copy(), U.copy()
    ok = _update_into(d, out, y, r, H, np.empty(n), np.empty(n))
    return d, out, ok


@_jit
def turn_root(U, A9):
    """``U`` with ``P`` turned by ``A9`` on the attitude block (:func:`_turn_rows`), a new array."""
    out = U.copy()
    _turn_rows(out, kernels.load(A9))
    return out


@_jit
def upper_root(P):
    """``(U, ok)``: the upper triangular root of ``P`` (:func:`_upper_cholesky_into`)."""
    U = np.empty_like(P)
    return U, _upper_cholesky_into(P, U)


@_jit
def run_filter(times, readings, r, truth, x0, P0, He, Hb, q, q_bias, gm, ideal, read):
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
    linearises about ``truth``; ``read=False`` skips the updates (a filter
    that reads nothing).  ``q``: ``(q_a, q_alpha, floor)``; ``q_bias``:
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
    if not _upper_cholesky_into(P0, U):
        return est, sig, 0, 1, P0.copy()
    x = x0.copy()
    R = rotation(x0[9], x0[10], x0[11])
    at = truth[0] if ideal else x0  # P0 in the angles at the point the filter is linearised at
    _turn_rows(U, mul(rotation(at[9], at[10], at[11]), euler_to_body(at[9], at[10])))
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
                lt, lr, dt_prev = _chain_root(dt, q[0], q[2]), _chain_root(dt, q[1], q[2]), dt
            if ideal:  # e' = F e - w, F at the truth, w the step's noise as realised
                Rref = error_ideal_into(truth[k - 1], truth[k], dt, ref, F)
                Rk = rotation(truth[k, 9], truth[k, 10], truth[k, 11])
                for g in range(gm.shape[0]):
                    ref[n_model + g] = math.exp(-dt / gm[g, 1]) * truth[k - 1, n_model + g]
                for i in range(n):
                    w[i] = truth[k, i] - ref[i]
                w[9], w[10], w[11] = so3_log(mul(Rk, transpose(Rref)))
            else:
                Rk = error_motion_into(x, R, dt, 0.5 * dt, 0.5 * dt * dt, x_next, F)
                R = Rk
            _decay_into(F, gm, n_model, dt)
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
            _noise_root_into(W, n, dt, lt, lr, q_bias, gm, Rk)
            _predict_into(U, F, W)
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
                    ok = _update_into(e, U, y, r, H, f, K)
                else:
                    for i in range(n):
                        dx[i] = 0.0
                    ok = _update_into(dx, U, y, r, H, f, K)
                    for i in range(n):  # fold the error into the estimate, and reset it
                        x[i] += dx[i]
                    R = mul(so3_exp(dx[9], dx[10], dx[11])[0], R)
                    x[9], x[10], x[11] = zyx(R)
                    _turn_rows(U, reset_jacobian(dx[9], dx[10], dx[11]))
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
        if not _sigmas_into(U, G, out):
            bad, reason = k, 4
            break
        for i in range(n):
            est[k, i] = x[i]
            sig[k, i] = out[i]
    P = np.empty((n, n))
    if bad < 0:
        at = truth[T - 1] if ideal else x
        _turn_rows(U, mul(body_to_euler(at[9], at[10]), transpose(rotation(at[9], at[10], at[11]))))
    for i in range(n):
        for j in range(i, n):
            s = 0.0
            for k in range(j, n):
                s += U[i, k] * U[j, k]
            P[i, j] = s
            P[j, i] = s
    return est, sig, bad, reason, P


# -- compiling up front --------------------------------------------------------------

#: What each command needs compiled (the argument types as the Python callers
#: pass them), and about how many seconds each takes to compile on an idle
#: 2-core machine; the physical model's kernels come first, in the same notice.
_GROUPS = {
    "filter": ((run_filter, (A1, A2, A1, A2, A1, A2, A2, A2, A1, A1, A2, "boolean", "boolean"), 3.2),),
    "stepped": ((predict_root, (A2, A2, "float64", A1, A1, A2, A1), 0.6), (update_root, (A1, A2, A1, A1, A2), 0.5),
                (turn_root, (A2, A1), 0.2), (upper_root, (A2,), 0.2)) + kernels.STEPS,
}  # fmt: skip
_ready: set = set()


def ready(need: str) -> None:
    """Compile (or load from the cache) the physical model's kernels and what
    ``need`` adds (``"filter"``: the compiled loop; ``"stepped"``: the steps
    a loop stepped from Python calls), with one notice on stderr when the
    cache lacks any (:func:`observa.model.compiling.compile_ahead`)."""
    if need not in _ready:
        compile_ahead(kernels.MODEL + _GROUPS[need], "the filter", lock_at=kernels.h_and_jacobian)
        _ready.add(need)


forget_stale(run_filter, "loop", (__file__, *kernels.source_files()))
