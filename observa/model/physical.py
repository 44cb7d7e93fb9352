"""Physical states: the measurement function, its Jacobian, and the motion model.

The states an estimator carries (SPEC section 3, ``local`` view):
``p`` (world), ``v`` (world), ``a`` (world), ``roll pitch yaw`` (Z-Y-X),
``w`` and ``alpha`` (body), and the layout's biases.  Attitude lives on
SO(3) through its Euler chart; R's nine entries are never free here.

Every reading is the emission row (derived and checked in
:mod:`observa.sensors`, full physics) times the *feature map* ``phi(x)``:
body acceleration ``R^T a``, ``alpha``, the rate products ``w_i w_j``, the
entries of ``R(roll, pitch, yaw)``, ``w``, body velocity ``u = R^T v``, the
world position ``p`` and the biases.  So
``h(x) = H_e phi(x)`` and ``dh/dx = H_e dphi/dx``; ``phi`` and its Jacobian
are derived with sympy by ``tools/generate.py``, which writes them out as
:mod:`observa.model._features` (compiled with numba; no sympy at run time).

The motion model (SPEC section 3, ``dynamic`` view): ``p' = v``, ``v' = a``,
``(roll, pitch, yaw)' = E(roll, pitch)^-1 w``, ``w' = alpha``; ``a``,
``alpha`` and the biases are random walks.  Acceleration stays in the world
frame: a body-frame random walk would make tilt look observable whenever
the body rotates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from observa.model.emission import EmissionModel, build_emission
from observa.model.kinematics import euler_to_body  # noqa: F401  (where the filter has read it from)
from observa.layout import Layout
from observa.model.symbols import GROUPS
from observa.sensors import REGISTRY, measurement_order
from observa.vocabulary import KINEMATIC  # p v a in the world, Z-Y-X angles, w alpha in the body

ANGLES = ("roll", "pitch", "yaw")
#: Emission features that phi computes, in order (the full model's groups).
FEATURES = (GROUPS["a"] + GROUPS["alpha"] + GROUPS["products"] + GROUPS["R"] + GROUPS["w"] + GROUPS["u"]
            + GROUPS["p_xy"] + GROUPS["p_z"])  # fmt: skip


def phi_and_jacobian(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The emission features of the 18 kinematic states and their Jacobian
    (the generated, compiled :mod:`observa.model._features`), through the
    measurement kernel every command loads already, with identity rows."""
    from observa.model import kernels

    kernels.ready("measure")
    n = len(FEATURES)
    return kernels.h_and_jacobian(np.ascontiguousarray(x[:18], float), np.eye(n), np.zeros((n, 0)))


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
        """The emission model's bias states, then the offsets of the kinds that
        give ``h(x)`` themselves (a ``relative`` orientation or pose: one
        constant per reading, added to it), in measurement order."""
        from observa.model.symbols import bias_state

        emitted = tuple(s for s in self.emission.states if s.startswith("b_"))
        return emitted + tuple(bias_state(s.name, a) for s in self.nonlinear if s.bias for a in s.axes)

    @cached_property
    def offsets(self) -> dict:
        """``{sensor name: slice of the states}``: where each non-linear
        kind's offsets (a ``relative`` orientation or pose) sit; its readings
        are its ``h(x)`` plus them."""
        out, start = {}, 18 + len(self.biases) - sum(len(s.axes) for s in self.nonlinear if s.bias)
        for s in self.nonlinear:
            if s.bias:
                out[s.name] = slice(start, start + len(s.axes))
                start += len(s.axes)
        return out

    @property
    def states(self) -> tuple:
        return KINEMATIC + self.biases

    @cached_property
    def nonlinear(self) -> tuple:
        """Sensors whose kind gives ``h(x)`` itself (no emission block); their
        rows follow the emission rows."""
        return tuple(s for s in measurement_order(self.layout) if not REGISTRY[s.type].linear)

    @property
    def measurements(self) -> tuple:
        extra = tuple(f"{s.name}.{a}" if a else s.name for s in self.nonlinear for a in s.axes)
        return self.emission.measurements + extra

    @property
    def noise(self) -> np.ndarray:
        """Standard deviation of each reading, in :attr:`measurements` order."""
        extra = [sd for s in self.nonlinear for sd in REGISTRY[s.type].noise_of(s)]
        return np.concatenate([self.emission.noise, np.array(extra, dtype=float)])

    @cached_property
    def angle_rows(self) -> np.ndarray:
        """Whether each reading is an angle (its kind's ``angles``), in
        :attr:`measurements` order: the rows whose innovations a filter
        wraps (:func:`wrapped`).  Only a kind that gives ``h(x)`` itself
        reads an angle (no polynomial does), so the compiled loop, which
        runs layouts without one, has none to wrap."""
        extra = [a in REGISTRY[s.type].angles for s in self.nonlinear for a in s.axes]
        return np.concatenate([np.zeros(len(self.emission.measurements), bool), np.array(extra, bool)])

    @cached_property
    def attitude_rows(self) -> tuple:
        """``(roll, pitch, yaw)`` row indices of each sensor that reads all three
        of its kind's angles (Z-Y-X): an attitude with two names past pitch
        90 degrees (:meth:`angle_difference`)."""
        out, start = [], len(self.emission.measurements)
        for s in self.nonlinear:
            names = REGISTRY[s.type].angles
            if len(names) == 3 and all(a in s.axes for a in names):
                out.append(tuple(start + s.axes.index(a) for a in names))
            start += len(s.axes)
        return tuple(out)

    def angle_difference(self, difference: np.ndarray, predicted: np.ndarray) -> np.ndarray:
        """``difference`` (readings minus ``predicted``, rows last) as angles
        where the rows are angles: wrapped into [-pi, pi) (:func:`wrapped`),
        and where a sensor reads a whole attitude as Z-Y-X angles, the
        reading's other name for it, ``(roll + pi, pi - pitch, yaw + pi)``,
        where that is nearer the prediction: across pitch 90 degrees the
        reported angles jump (roll and yaw by a half turn, pitch turns
        back) while the attitude moves a little.

        >>> from observa.layout import layout_from_dict
        >>> m = PhysicalModel.of(layout_from_dict({"sensors": [{"type": "orientation"}]}, "a.toml"))
        >>> read, predicted = np.radians([[181.0, 89.0, 2.0]]), np.radians([[0.0, 89.5, -179.0]])
        >>> np.degrees(m.angle_difference(read - predicted, predicted)).round(6).tolist()
        [[1.0, 1.5, 1.0]]
        """
        out = wrapped(difference, self.angle_rows)
        for r, p, y in self.attitude_rows:
            other = wrapped(np.stack([difference[..., r] + np.pi, np.pi - 2 * predicted[..., p] - difference[..., p],
                                      difference[..., y] + np.pi], axis=-1), True)  # fmt: skip
            near = np.abs(other).sum(axis=-1) < np.abs(out[..., [r, p, y]]).sum(axis=-1)
            out[..., [r, p, y]] = np.where(near[..., None], other, out[..., [r, p, y]])
        return out

    def readable(self, x: np.ndarray) -> np.ndarray:
        """Which readings exist at the physical state ``x`` (its kinds' ``valid``,
        for the rows of a kind whose formula reads beyond its sensor: a ray
        past the floor, a landmark out of view), in :attr:`measurements` order."""
        parts = [np.ones(len(self.emission.measurements), bool)]
        for s in self.nonlinear:
            kind = REGISTRY[s.type]
            rows = kind.columns(s)
            parts.append(np.ones(len(rows), bool) if kind.valid is None
                         else np.asarray(kind.valid(s, self.layout, np.asarray(x, float)[:18]), bool)[rows])  # fmt: skip
        return np.concatenate(parts)

    @property
    def compiled(self) -> bool:
        """Every reading goes through the compiled feature map (no non-linear kind)."""
        return not self.nonlinear

    @cached_property
    def linear_rows(self):
        """Emission matrix split into its feature columns and its bias columns."""
        H = self.emission.numeric()
        index = {s: j for j, s in enumerate(self.emission.states)}
        feature_cols = [k for k, name in enumerate(FEATURES) if name in index]
        He = np.zeros((H.shape[0], len(FEATURES)))
        for k in feature_cols:
            He[:, k] = H[:, index[FEATURES[k]]]
        # an offset of a non-linear kind's reading is no column of the emission rows
        Hb = (np.stack([H[:, index[b]] if b in index else np.zeros(H.shape[0]) for b in self.biases], axis=1)
              if self.biases else np.zeros((H.shape[0], 0)))  # fmt: skip
        return np.ascontiguousarray(He), np.ascontiguousarray(Hb)  # the compiled kernels' argument types

    def h(self, x: np.ndarray) -> np.ndarray:
        """Noise-free readings at the physical state ``x``."""
        return self.h_and_jacobian(x)[0]

    def h_and_jacobian(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`h` and :meth:`jacobian` in one evaluation (compiled)."""
        from observa.model import kernels

        x = np.ascontiguousarray(x, float)
        if x.shape != (len(self.states),):  # the compiled code does not check bounds
            raise ValueError(f"state of shape {x.shape}: this layout has {len(self.states)} states")
        kernels.ready("measure")
        h, H = kernels.h_and_jacobian(x, *self.linear_rows)
        if not self.nonlinear:
            return h, H
        parts, jacobians = [h], [H]
        for s in self.nonlinear:
            z, J = reading_and_jacobian(s, self.layout, x[:18])
            rows = REGISTRY[s.type].columns(s)
            full = np.zeros((len(rows), len(self.states)))
            full[:, :18] = np.asarray(J, float)[rows]
            z = np.asarray(z, float)[rows]
            if s.name in self.offsets:  # reading + its constant offset
                z = z + x[self.offsets[s.name]]
                full[:, self.offsets[s.name]] = np.eye(len(rows))
            parts.append(z)
            jacobians.append(full)
        return np.concatenate(parts), np.vstack(jacobians)

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        """``dh/dx`` at ``x`` (rows: measurements, columns: :attr:`states`)."""
        return self.h_and_jacobian(x)[1]

    def step(self, x: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """One step of the motion model and its exact Jacobian ``F``.

        See :func:`motion_step`; the biases stay constant.
        """
        return motion_step(x, dt)


def wrapped(difference: np.ndarray, angle_rows) -> np.ndarray:
    """``difference`` (readings minus predictions, an estimate minus the
    truth) with the angles taken into [-pi, pi): yaw read as 179 degrees and
    predicted as -179 is 2 degrees off, not 358.  ``angle_rows``: which of
    the last axis are angles (a mask, or True for all).

    >>> wrapped(np.array([0.5, 2 * np.pi - 0.1]), np.array([True, True])).round(3).tolist()
    [0.5, -0.1]
    """
    return np.where(angle_rows, (difference + np.pi) % (2 * np.pi) - np.pi, difference)


#: The kinematic states a reading of each :attr:`~observa.sensors.kind.SensorKind.motion`
#: reads (where its point is, which way it looks: position and attitude); the
#: complex steps skip the others (the conformance suite's finite differences
#: hold every kind to its declaration).
_READ_BY = {m: tuple(KINEMATIC.index(s) for s in ("p_x", "p_y", "p_z", "roll", "pitch", "yaw")) for m in ("point", "pose")}


def reading_and_jacobian(sensor, layout: Layout, x: np.ndarray, step: float = 1e-30):
    """A non-linear kind's reading ``h`` and ``dh/dx`` over the 18 kinematic
    states: the kind's own Jacobian, or else complex steps,
    ``dh/dx_j = Im h(x + i t e_j) / t``, which have no subtraction and so
    no cancellation: exact to rounding for any ``h`` written with analytic
    numpy functions."""
    kind = REGISTRY[sensor.type]
    x = np.asarray(x[:18], float)
    h = np.asarray(kind.reading(sensor, layout, x), float)
    if kind.jacobian is not None:
        return h, np.asarray(kind.jacobian(sensor, layout, x), float)
    J = np.zeros((len(h), 18))
    for j in _READ_BY.get(kind.motion, range(18)):  # a column it does not read is exactly zero
        xc = x.astype(complex)
        xc[j] += 1j * step
        J[:, j] = np.imag(kind.reading(sensor, layout, xc)) / step
    return h, J


def motion_step(x: np.ndarray, dt: float, scheme: str = "midpoint") -> tuple[np.ndarray, np.ndarray]:
    """The discrete motion model and its Jacobian (compiled:
    :func:`observa.model.kernels.motion_step`).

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
    from observa.model import kernels

    if scheme not in ("midpoint", "euler"):
        raise ValueError(f"scheme {scheme!r}: midpoint or euler")
    x = np.ascontiguousarray(x, float)
    if x.ndim != 1 or len(x) < 18:  # the compiled code does not check bounds
        raise ValueError(f"state of shape {x.shape}: the 18 kinematic states, then biases")
    kernels.ready("motion")
    return kernels.motion_step(x, float(dt), scheme == "euler")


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
    if model.layout.envelope:
        x = within_envelope(x, model.layout.envelope)
    for name, value in (overrides or {}).items():
        x[model.states.index(name)] = np.radians(value) if name in ANGLES else value
    return x


def within_envelope(x: np.ndarray, envelope) -> np.ndarray:
    """The operating point ``x`` moved into the ``[motion]`` envelope: level on
    z = 0 (``planar``); moving along its own x axis at its speed, with the
    acceleration that keeps it so while it turns (``nonholonomic``)."""
    from observa.model.envelope import PLANAR_STATES
    from observa.model.kinematics import rotation_zyx_rad

    x = x.copy()
    if envelope.planar:
        for name in PLANAR_STATES:
            x[KINEMATIC.index(name)] = 0.0
    if envelope.nonholonomic:
        R = rotation_zyx_rad(*x[9:12])
        speed, forward = float(np.linalg.norm(x[3:6])), float(x[6])
        x[3:6] = R @ np.array([speed, 0.0, 0.0])
        x[6:9] = R @ (np.array([forward, 0.0, 0.0]) + np.cross(x[12:15], [speed, 0.0, 0.0]))
    return x
