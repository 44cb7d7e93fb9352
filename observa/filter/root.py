"""The covariance's square root, compiled: an upper triangular ``U`` with
``P = U U^T``, its prediction, its update, its turns.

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

The filter's loop (:mod:`observa.filter.loop`) inlines these; a filter
stepped from Python (a kind that gives ``h(x)`` itself, the invariant EKF)
calls the wrappers at the end.
"""

from __future__ import annotations

import math

import numpy as np

from observa.model import kernels
from observa.model.compiling import forget_stale
from observa.model.compiling import inner as _inner
from observa.model.compiling import jit as _jit


# -- the process noise of one step, as an upper triangular square root --------------


@_inner
def chain_root(dt, q, floor):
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
def noise_root_into(W, n, dt, lt, lr, q_bias, gm, Rn):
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
def decay_into(F, gm, n_model, dt):
    """Each Gauss-Markov error decays by ``exp(-dt / tau)`` over the step."""
    for g in range(gm.shape[0]):
        k = n_model + g
        F[k, k] = math.exp(-dt / gm[g, 1])


# -- the square root's prediction and update ----------------------------------------


@_inner
def predict_into(U, F, W):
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
def update_into(dx, U, y, r, H, f, K):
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
def turn_rows(U, A):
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
def upper_cholesky_into(P, U):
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
def sigmas_into(U, G, out):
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
    """``Q`` of one step (see :func:`noise_root_into`; ``R9`` the rotation
    after the step, nine entries row by row): ``L_Q L_Q^T``."""
    W = np.zeros((n, 2 * n))
    lt, lr = chain_root(dt, q_a, floor), chain_root(dt, q_alpha, floor)
    noise_root_into(W, n, dt, lt, lr, q_bias, gm, kernels.load(R9))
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
    noise_root_into(W, n, dt, chain_root(dt, q[0], q[2]), chain_root(dt, q[1], q[2]), q_bias, gm,
                     kernels.load(R9))  # fmt: skip
    out = U.copy()
    predict_into(out, F, W)
    return out


@_jit
def update_root(dx, U, y, r, H):
    """``(dx, U, ok)`` after the readings (:func:`update_into`), new arrays."""
    n = U.shape[0]
    d, out = dx.copy(), U.copy()
    ok = update_into(d, out, y, r, H, np.empty(n), np.empty(n))
    return d, out, ok


@_jit
def turn_root(U, A9):
    """``U`` with ``P`` turned by ``A9`` on the attitude block (:func:`turn_rows`), a new array."""
    out = U.copy()
    turn_rows(out, kernels.load(A9))
    return out


@_jit
def upper_root(P):
    """``(U, ok)``: the upper triangular root of ``P`` (:func:`upper_cholesky_into`)."""
    U = np.empty_like(P)
    return U, upper_cholesky_into(P, U)


forget_stale(update_root, "root", (__file__, *kernels.source_files()))
