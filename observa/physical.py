"""Physical states: the measurement function, its Jacobian, and the motion model.

The states an estimator carries (SPEC section 3, ``local`` view):
``p`` (world), ``v`` (world), ``a`` (world), ``roll pitch yaw`` (Z-Y-X),
``w`` and ``alpha`` (body), and the layout's biases.  Attitude lives on
SO(3) through its Euler chart; R's nine entries are never free here.

Every reading is the emission row (derived and checked in
:mod:`observa.sensors`, full physics) times the *feature map* ``phi(x)``:
body acceleration ``R^T a``, ``alpha``, the rate products ``w_i w_j``, the
entries of ``R(roll, pitch, yaw)``, ``w``, ``p_z`` and the biases.  So
``h(x) = H_e phi(x)`` and ``dh/dx = H_e dphi/dx``; ``phi`` and its Jacobian
are derived once with sympy and compiled with ``lambdify``.

The motion model (SPEC section 3, ``dynamic`` view): ``p' = v``, ``v' = a``,
``(roll, pitch, yaw)' = E(roll, pitch)^-1 w``, ``w' = alpha``; ``a``,
``alpha`` and the biases are random walks.  Acceleration stays in the world
frame: a body-frame random walk would make tilt look observable whenever
the body rotates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from observa.emission import EmissionModel, build_emission
from observa.kinematics import rotation_zyx_rad
from observa.layout import Layout
from observa.symbols import GROUPS

KINEMATIC = (
    "p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "a_x", "a_y", "a_z",
    "roll", "pitch", "yaw", "w_x", "w_y", "w_z", "alpha_x", "alpha_y", "alpha_z",
)  # fmt: skip
ANGLES = ("roll", "pitch", "yaw")
#: Emission features that phi computes, in order (the full model's groups).
FEATURES = GROUPS["a"] + GROUPS["alpha"] + GROUPS["products"] + GROUPS["R"] + GROUPS["w"] + GROUPS["p_z"]


@lru_cache(maxsize=None)
def _compiled():
    """``phi`` and ``dphi/dx`` as numpy functions of the 18 kinematic
    states, derived once per process (generated code from our own
    expressions, never from layout text)."""
    import sympy as sp

    x = sp.symbols(" ".join(KINEMATIC), real=True)
    s = dict(zip(KINEMATIC, x))
    cr, sr = sp.cos(s["roll"]), sp.sin(s["roll"])
    cp, spi = sp.cos(s["pitch"]), sp.sin(s["pitch"])
    cy, sy = sp.cos(s["yaw"]), sp.sin(s["yaw"])
    Rz = sp.Matrix([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    Ry = sp.Matrix([[cp, 0, spi], [0, 1, 0], [-spi, 0, cp]])
    Rx = sp.Matrix([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    R = Rz * Ry * Rx
    a_world = sp.Matrix([s["a_x"], s["a_y"], s["a_z"]])
    w = sp.Matrix([s["w_x"], s["w_y"], s["w_z"]])
    alpha = sp.Matrix([s["alpha_x"], s["alpha_y"], s["alpha_z"]])
    a_body = R.T * a_world
    products = [w[0] ** 2, w[1] ** 2, w[2] ** 2, w[0] * w[1], w[0] * w[2], w[1] * w[2]]
    phi = sp.Matrix([*a_body, *alpha, *products, *R, *w, s["p_z"]])
    args = [x]
    jac = phi.jacobian(x)
    return (
        sp.lambdify(args, phi, modules="numpy", cse=True),
        sp.lambdify(args, jac, modules="numpy", cse=True),
        # both at once, sharing their common subexpressions (the filter's hot path)
        sp.lambdify(args, [phi, jac], modules="numpy", cse=True),
    )


def phi(x: np.ndarray) -> np.ndarray:
    """The emission features of the 18 kinematic states."""
    return np.asarray(_compiled()[0](x[:18]), float).ravel()


def phi_jacobian(x: np.ndarray) -> np.ndarray:
    return np.asarray(_compiled()[1](x[:18]), float)


@dataclass(frozen=True)
class PhysicalModel:
    """A layout's measurement function and motion model on physical states."""

    layout: Layout
    emission: EmissionModel  # full physics

    @classmethod
    def of(cls, layout: Layout) -> "PhysicalModel":
        return cls(layout, build_emission(layout, "full"))

    @cached_property
    def biases(self) -> tuple:
        return tuple(s for s in self.emission.states if s.startswith("b_"))

    @property
    def states(self) -> tuple:
        return KINEMATIC + self.biases

    @property
    def measurements(self) -> tuple:
        return self.emission.measurements

    @cached_property
    def _split(self):
        """Emission matrix split into its feature columns and its bias columns."""
        H = self.emission.numeric()
        index = {s: j for j, s in enumerate(self.emission.states)}
        feature_cols = [k for k, name in enumerate(FEATURES) if name in index]
        He = np.zeros((H.shape[0], len(FEATURES)))
        for k in feature_cols:
            He[:, k] = H[:, index[FEATURES[k]]]
        Hb = np.stack([H[:, index[b]] for b in self.biases], axis=1) if self.biases else np.zeros((H.shape[0], 0))
        return He, Hb

    def h(self, x: np.ndarray) -> np.ndarray:
        """Noise-free readings at the physical state ``x``."""
        He, Hb = self._split
        return He @ phi(x) + Hb @ x[18:]

    def h_and_jacobian(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`h` and :meth:`jacobian` in one evaluation."""
        He, Hb = self._split
        f, df = _compiled()[2](x[:18])
        b = x[18:]
        return He @ np.asarray(f, float).ravel() + Hb @ b, np.hstack([He @ np.asarray(df, float), Hb])

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        """``dh/dx`` at ``x`` (rows: measurements, columns: :attr:`states`)."""
        He, Hb = self._split
        return np.hstack([He @ phi_jacobian(x), Hb])

    def step(self, x: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """One step of the motion model and its exact Jacobian ``F``.

        See :func:`motion_step`; the biases stay constant.
        """
        return motion_step(x, dt)


def euler_to_body(roll: float, pitch: float) -> np.ndarray:
    """``E`` with ``w_body = E @ (roll', pitch', yaw')`` for Z-Y-X angles."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    return np.array([[1.0, 0.0, -sp], [0.0, cr, sr * cp], [0.0, -sr, cr * cp]])


def body_to_euler(roll: float, pitch: float) -> np.ndarray:
    """``E^-1`` in closed form (singular at pitch = +-90 degrees)."""
    cr, sr, cp, tp = math.cos(roll), math.sin(roll), math.cos(pitch), math.tan(pitch)
    return np.array([[1.0, sr * tp, cr * tp], [0.0, cr, -sr], [0.0, sr / cp, cr / cp]])


def skew(v) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def so3_exp(phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(Exp(phi), J_r(phi))``: the rotation of the vector ``phi`` and its
    right Jacobian, with series near zero."""
    theta = np.float64(np.linalg.norm(phi))  # numpy floats overflow to inf, not an exception
    K = skew(phi)
    if theta < 1e-5:
        a, b, c = 1.0 - theta**2 / 6, 0.5 - theta**2 / 24, 1 / 6 - theta**2 / 120
    else:
        a = np.sin(theta) / theta
        b = (1 - np.cos(theta)) / theta**2
        c = (theta - np.sin(theta)) / theta**3
    R = np.eye(3) + a * K + b * K @ K
    Jr = np.eye(3) - b * K + c * K @ K
    return R, Jr


def zyx_angles(R: np.ndarray) -> np.ndarray:
    """Z-Y-X angles (radians) of a rotation matrix."""
    return np.array(
        [math.atan2(R[2, 1], R[2, 2]), -math.asin(min(1.0, max(-1.0, R[2, 0]))), math.atan2(R[1, 0], R[0, 0])]
    )


def motion_step(x: np.ndarray, dt: float, scheme: str = "midpoint") -> tuple[np.ndarray, np.ndarray]:
    """The discrete motion model and its Jacobian.

    ``scheme="euler"`` (for the observability analysis) steps every state
    with the previous one's value only (``p += v dt``, ``v += a dt``,
    ``R <- R Exp(w dt)``), so that a change of ``a`` or ``alpha`` reaches
    the readings three steps later, as its third derivative does in
    continuous time.

    ``p`` and ``v`` take the exact constant-acceleration step; the rates
    ``w += alpha dt``; the attitude ``R <- R Exp(w_mid dt)`` with
    ``w_mid = w + alpha dt / 2``, returned to Z-Y-X angles.  Because the
    update multiplies ``R`` on the right only, turning the whole trajectory
    by a constant world rotation is an exact symmetry of the discrete model,
    as it is of the physics: no discretisation error can make it look
    observable.  ``F`` is exact (SO(3) right Jacobians), not a finite
    difference.
    """
    n = len(x)
    new = np.array(x, dtype=float)
    p, v, a = x[0:3], x[3:6], x[6:9]
    rpy, w, alpha = x[9:12], x[12:15], x[15:18]
    euler = scheme == "euler"
    new[0:3] = p + dt * v + (0.0 if euler else 0.5 * dt**2) * a
    new[3:6] = v + dt * a
    new[12:15] = w + dt * alpha
    phi_vec = dt * (w if euler else w + 0.5 * dt * alpha)
    Exp, Jr = so3_exp(phi_vec)
    R_next = rotation_zyx_rad(rpy[0], rpy[1], rpy[2]) @ Exp
    new[9:12] = zyx_angles(R_next)
    F = np.eye(n)
    diag = np.arange(3)
    F[diag, diag + 3] = dt
    F[diag, diag + 6] = 0.0 if euler else 0.5 * dt**2
    F[diag + 3, diag + 6] = dt
    F[diag + 12, diag + 15] = dt
    # Body-frame perturbations: d(theta') = Exp^T E d(rpy) + Jr d(phi);
    # back to angles through E(rpy')^-1.
    E_inv_next = body_to_euler(new[9], new[10])
    F[9:12, 9:12] = E_inv_next @ Exp.T @ euler_to_body(rpy[0], rpy[1])
    F[9:12, 12:15] = E_inv_next @ Jr * dt
    F[9:12, 15:18] = 0.0 if euler else E_inv_next @ Jr * (0.5 * dt**2)
    return new, F


def random_state(model: PhysicalModel, seed: int = 0, overrides: dict | None = None) -> np.ndarray:
    """A generic operating point (seeded), with ``overrides`` (angles in degrees)."""
    rng = np.random.default_rng(seed)
    x = np.concatenate(
        [
            rng.uniform(-1, 1, 3),  # p
            rng.uniform(-0.5, 0.5, 3),  # v
            rng.uniform(-0.5, 0.5, 3),  # a
            np.radians(rng.uniform(-40, 40, 3)),  # roll pitch yaw
            rng.uniform(-0.6, 0.6, 3),  # w
            rng.uniform(-0.3, 0.3, 3),  # alpha
            rng.uniform(-0.05, 0.05, len(model.biases)),
        ]
    )
    for name, value in (overrides or {}).items():
        x[model.states.index(name)] = np.radians(value) if name in ANGLES else value
    return x
