"""The dynamic view's matrices from the continuous-time model: jets at t = 0.

A motion is its jet at the start: the state ``x0`` (position, velocity,
acceleration, attitude, rates, angular acceleration, biases) and the
Taylor coefficients of the two inputs, the world acceleration ``a(t)`` and
the body angular acceleration ``alpha(t)``, of orders 1 to ``K``.  The
motion model (``p' = v``, ``v' = a``, ``R' = R[w]×``, ``w' = alpha``,
biases constant) carries them to the state's Taylor coefficients, exactly
(truncated power series, :mod:`observa.analysis.series`), and every
reading's Taylor coefficients of orders 0 to ``K`` follow: the polynomial
kinds through the feature map (``Rᵀa``, ``w_i w_j``, ``R``, ``Rᵀv``,
``p``), the others through their own ``reading`` evaluated on series.
Their derivatives with respect to every unknown come from complex steps,
one column per unknown, in the same pass: no step in time, no finite
difference anywhere.

Two tests read the same matrix ``[J_x J_u]`` (start state, input jets):

- **any motion**: along a path whose inputs are constant (input jets zero),
  with the input jets unknown: a state direction is hidden when some change
  of the inputs hides it (null space of ``[J_x J_u]``).  Nothing the motion
  does is needed: constant ``a`` and ``alpha`` already reveal it.
- **smooth motion**: the same at a generic motion, the input jets random
  and not zero (still unknown): what a generic smooth motion reveals.

A state no generic motion reveals is ``never``; :mod:`observa.analysis.symmetries`
names the symmetry that hides it.

The rank is read at order :data:`ORDER`; the hidden subspace can only
shrink as the order grows (a hiding at a higher order is one at a lower
order), and the tests hold every bundled layout's rank equal at three
orders and at motions two decades slower and faster.
"""

from __future__ import annotations

import numpy as np

from observa.analysis.linalg import RTOL, equilibrate, orthonormal, right_svd, without_negligible
from observa.analysis.series import Series, coefficients, integral, product
from observa.model.physical import PhysicalModel

#: Taylor order of the readings' jets (and of the input jets).
ORDER = 10
#: The complex step: far below rounding, so the derivatives are exact to rounding.
STEP = 1e-30
#: Inputs of the motion model, in each order's block of the unknowns.
INPUTS = ("a_x", "a_y", "a_z", "alpha_x", "alpha_y", "alpha_z")


def input_names(order: int = ORDER) -> tuple:
    """Names of the input jets among the unknowns: ``a_x^(k)`` is ``k!`` times
    the ``t^k`` coefficient of ``a_x(t)``."""
    return tuple(f"{s}^({k})" for k in range(1, order + 1) for s in INPUTS)


def generic_inputs(seed: int = 0, order: int = ORDER) -> np.ndarray:
    """Seeded input jets ``(K, 6)`` of a generic smooth motion: the ``t^k``
    coefficients of ``a`` and ``alpha``, of the size a motion of about one
    radian a second gives (``~ 1/k!``)."""
    from math import factorial

    rng = np.random.default_rng([seed, 17])
    scale = np.array([1.0 / factorial(k) for k in range(1, order + 1)])[:, None]
    return rng.uniform(-0.5, 0.5, (order, 6)) * scale


def _skew(w: np.ndarray) -> np.ndarray:
    """``[w]×`` of a ``(..., 3, C)`` array, as ``(..., 3, 3, C)``."""
    z = np.zeros_like(w[..., 0, :])
    x, y, zz = w[..., 0, :], w[..., 1, :], w[..., 2, :]
    return np.stack([np.stack([z, -zz, y], -2), np.stack([zz, z, -x], -2), np.stack([-y, x, z], -2)], -3)


def _rotation(roll, pitch, yaw) -> np.ndarray:
    """``R = Rz Ry Rx`` of complex arrays ``(C,)``: ``(3, 3, C)``."""
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])  # fmt: skip


def motion_jets(model: PhysicalModel, x: np.ndarray, inputs: np.ndarray, order: int = ORDER) -> dict:
    """The state's Taylor coefficients, each ``(K+1, ..., C)`` with one column
    per unknown perturbed by a complex step: ``p v a w alpha`` ``(K+1, 3, C)``,
    ``R`` ``(K+1, 3, 3, C)``, ``biases`` ``(nb, C)`` (constant)."""
    n = len(model.states)
    theta = np.concatenate([np.asarray(x, float), np.asarray(inputs, float).ravel()])
    C = len(theta)
    base = theta.astype(complex)[:, None] + 1j * STEP * np.eye(C)  # unknown j over the columns
    K = order
    a = np.zeros((K + 1, 3, C), complex)
    alpha = np.zeros((K + 1, 3, C), complex)
    a[0], alpha[0] = base[6:9], base[15:18]
    for k in range(1, K + 1):
        block = n + 6 * (k - 1)
        a[k], alpha[k] = base[block : block + 3], base[block + 3 : block + 6]
    v = integral(a, base[3:6])
    p = integral(v, base[0:3])
    w = integral(alpha, base[12:15])
    W = _skew(w)
    R = np.zeros((K + 1, 3, 3, C), complex)
    R[0] = _rotation(base[9], base[10], base[11])
    for k in range(K):  # R' = R [w]x: (k+1) R_{k+1} = sum_i R_i W_{k-i}
        R[k + 1] = np.einsum("iabc,ibdc->adc", R[: k + 1], W[k::-1]) / (k + 1)
    return {"p": p, "v": v, "a": a, "R": R, "w": w, "alpha": alpha, "biases": base[18:n], "columns": C}


def _features(m: dict) -> np.ndarray:
    """The feature map's Taylor coefficients ``(K+1, 32, C)``, in
    :data:`observa.model.physical.FEATURES` order."""
    R, a, v, w = m["R"], m["a"], m["v"], m["w"]
    RtA = [sum(product(R[:, i, j], a[:, i]) for i in range(3)) for j in range(3)]  # (R^T a)_j
    RtV = [sum(product(R[:, i, j], v[:, i]) for i in range(3)) for j in range(3)]
    pairs = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
    products = [product(w[:, i], w[:, j]) for i, j in pairs]
    entries = [R[:, i, j] for i in range(3) for j in range(3)]
    parts = RtA + [m["alpha"][:, j] for j in range(3)] + products + entries + [w[:, j] for j in range(3)] + RtV
    parts += [m["p"][:, j] for j in range(3)]
    return np.stack(parts, axis=1)


def _state_series(m: dict) -> np.ndarray:
    """The 18 kinematic states as an object array of series (Z-Y-X angles
    from ``R``'s series, for the kinds that take angles)."""
    R = [[Series(m["R"][:, i, j]) for j in range(3)] for i in range(3)]
    roll = R[2][1].arctan2(R[2][2])
    pitch = (-R[2][0]).arctan2(np.sqrt(R[2][1] * R[2][1] + R[2][2] * R[2][2]))
    yaw = R[1][0].arctan2(R[0][0])
    vectors = [Series(m[k][:, j]) for k in ("p", "v", "a") for j in range(3)]
    rates = [Series(m[k][:, j]) for k in ("w", "alpha") for j in range(3)]
    x = np.empty(18, dtype=object)
    x[:] = vectors + [roll, pitch, yaw] + rates
    return x


def reading_jets(model: PhysicalModel, x: np.ndarray, inputs: np.ndarray, order: int = ORDER):
    """``(y, J)``: every reading's Taylor coefficients ``y`` ``(m, K+1)`` at
    the start ``x`` with input jets ``inputs`` ``(K, 6)``, and their
    derivatives ``J`` ``(m, K+1, C)`` with respect to the unknowns
    (``x``'s states, then :func:`input_names`)."""
    from observa.sensors import REGISTRY

    m = motion_jets(model, x, inputs, order)
    He, Hb = model.linear_rows
    parts = []
    if He.shape[0]:
        phi = _features(m)
        y = np.einsum("mf,kfc->mkc", He, phi)
        if Hb.shape[1]:
            y[:, 0] += Hb @ m["biases"]
        parts.append(y)
    if model.nonlinear:
        xs = _state_series(m)
        for s in model.nonlinear:
            z = np.asarray(REGISTRY[s.type].reading(s, model.layout, xs), dtype=object)
            c = coefficients(z[REGISTRY[s.type].columns(s)], order)
            if s.name in model.offsets:  # its constant offsets (a relative orientation's), states of their own
                span = model.offsets[s.name]
                c = np.broadcast_to(c, (c.shape[0], c.shape[1], m["columns"])).copy()
                c[:, 0] += m["biases"][span.start - 18 : span.stop - 18]
            parts.append(c)
    Y = np.concatenate(parts, axis=0) if parts else np.zeros((0, order + 1, m["columns"]), complex)
    return Y[:, :, 0].real, Y.imag / STEP


def frequency(x: np.ndarray, inputs: np.ndarray) -> float:
    """The motion's characteristic angular frequency (rad/s): the rates and
    the accelerations over a metre, and the input jets' growth, whichever is
    fastest (at least 1e-3).  The jets are read in the time unit ``1/ω``, so
    that their coefficients are of one size whatever the speed."""
    x = np.asarray(x, float)
    terms = [np.linalg.norm(x[12:15]), np.sqrt(np.linalg.norm(x[15:18])), np.linalg.norm(x[3:6]),
             np.sqrt(np.linalg.norm(x[6:9]))]  # fmt: skip
    for k, row in enumerate(np.asarray(inputs, float), start=1):
        terms += [np.linalg.norm(row[:3]) ** (1 / (k + 2)), np.linalg.norm(row[3:]) ** (1 / (k + 1))]
    return max(max(terms), 1e-3)


def jet_matrix(model: PhysicalModel, x: np.ndarray, inputs: np.ndarray | None = None, order: int = ORDER):
    """``(J_x, J_u)``: the readings' jets (rows: reading-major, order minor)
    over the start state and over the input jets (zero inputs: a path of
    constant ``a`` and ``alpha``), in the time unit ``1/ω``
    (:func:`frequency`): the row of order ``k`` times ``ω^-k``, an input
    jet of order ``j`` per ``ω^j`` (exact scalings: the rank is the same,
    but the rows stay of one size, so that none is taken for rounding)."""
    if inputs is None:
        inputs = np.zeros((order, 6))
    _, J = reading_jets(model, x, inputs, order)
    unit = 1.0 / frequency(x, inputs)
    J = J * (unit ** np.arange(order + 1))[None, :, None]
    n = len(model.states)
    J[:, :, n:] *= np.repeat(unit ** -np.arange(1.0, order + 1), 6)
    J = J.reshape(-1, J.shape[-1])
    return J[:, :n], J[:, n:]


#: A null vector of ``[J_x J_u]`` whose state part is below this (its hiding
#: needs inputs this many times larger than the state change) hides nothing.
STATE_PART = 1e-5


def hidden(O: np.ndarray, T: np.ndarray, rtol: float = RTOL) -> tuple[np.ndarray, np.ndarray]:
    """``(Q, scale)``: an orthonormal basis ``Q`` ``(n, d)`` of the state
    directions some change of the nuisance columns ``T`` hides from ``O``
    (``{d : O d = T u for some u}``), in the scaled coordinates
    ``x' = scale * x`` of the equilibrated ``[O T]``.

    Read from the null space of ``[O T]`` (rows and columns equilibrated,
    one SVD): its state parts span the hidden directions.  Projecting the
    inputs out of ``O`` instead and handing the remainder on leaves rows
    that are mostly cancellation, and equilibrating them blew rounding up
    into rank (four accelerometers "observed" yaw along a tumbling window).
    """
    n = O.shape[1]
    M, _ = without_negligible(np.hstack([O, T]), rtol)
    M, scale = equilibrate(M)
    _, sv, vt = right_svd(M)  # every right singular vector, no left ones
    rank = int(np.sum(sv > rtol * sv[0])) if sv.size and sv[0] > 0 else 0
    parts = vt[rank:, :n].T  # state parts of unit null vectors
    if parts.size == 0:
        return np.zeros((n, 0)), scale[:n]
    U, s2, _ = np.linalg.svd(parts, full_matrices=False)
    # state parts of rounding size belong to input changes that reach no reading (d = 0)
    return U[:, s2 > STATE_PART], scale[:n]


def projector(Q: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """The orthogonal projector onto the complement of the span of ``Q``
    (given in the coordinates ``scale * x``), in the caller's coordinates:
    a matrix whose null space is that span (singular values 0 or 1)."""
    n = len(scale)
    if Q.shape[1] == 0:
        return np.eye(n)
    B = orthonormal(Q / scale[:, None])
    return np.eye(n) - B @ B.T


def modulo_inputs(O: np.ndarray, T: np.ndarray, rtol: float = RTOL) -> np.ndarray:
    """A matrix whose null space is the hidden subspace of :func:`hidden`
    (:func:`projector`)."""
    return projector(*hidden(O, T, rtol))


def tier_matrices(model: PhysicalModel, x: np.ndarray, seed: int = 0, order: int = ORDER):
    """``(any motion, smooth motion)``: for each test a matrix whose null
    space is the hidden subspace of the start state (:func:`modulo_inputs`)."""
    out = []
    for inputs in (np.zeros((order, 6)), generic_inputs(seed, order)):
        Jx, Ju = jet_matrix(model, x, inputs, order)
        out.append(modulo_inputs(Jx, Ju))
    return tuple(out)
