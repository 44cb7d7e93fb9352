"""An independent rigid-body simulator: motion as smooth functions of time,
every derivative taken by finite differences.

Nothing here calls a sensor model.  A sensor point's world position is
``r(t) + R(t) p``; its acceleration is the second difference of that, its
angular rate comes from ``R^T dR/dt``.  This is what the derived models are
checked against.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from observa.errors import ResourceError
from observa.model.kinematics import rotation_zyx, rotation_zyx_array, rotation_zyx_rad

# Central-difference weights of order 8 (error O(h^8)) for the first and
# second derivative on the points -4h ... 4h.
_D1 = np.array([1 / 280, -4 / 105, 1 / 5, -4 / 5, 0.0, 4 / 5, -1 / 5, 4 / 105, -1 / 280])
_D2 = np.array([-1 / 560, 8 / 315, -1 / 5, 8 / 5, -205 / 72, 8 / 5, -1 / 5, 8 / 315, -1 / 560])
_OFFSETS = np.arange(-4, 5)


PITCH_BOUND = np.radians(75.0)
#: The ``flip`` motion: pitch ``FLIP_ANGLE (1 - cos(2 pi t / FLIP_PERIOD)) / 2``
#: on top of gentle sway, so the body turns over through pitch 90 degrees and
#: back, once every period, and a run of a whole number of periods (10, 20,
#: 60 s) ends near level, away from the Z-Y-X chart's singularity.
FLIP_ANGLE = np.radians(110.0)
FLIP_PERIOD = 10.0


def _keep_pitch(amplitudes: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """Scale the pitch harmonics so that |pitch| can never pass 75 degrees
    (every motion but ``flip``): the attitude filtered through pitch 90 is
    the ``flip`` motion's to show, not a random one's."""
    amp = amplitudes.copy()
    room = PITCH_BOUND - abs(offsets[4])
    total = np.abs(amp[4]).sum()
    if total > room:
        amp[4] *= room / total
    return amp


def derivative(f, t: float, h: float = 1e-2, order: int = 1) -> np.ndarray:
    """``d^order f / dt^order`` at ``t`` by an 8th-order central difference.

    >>> bool(abs(derivative(np.sin, 0.3) - np.cos(0.3)) < 1e-12)
    True
    """
    weights = _D1 if order == 1 else _D2
    samples = np.array([f(t + k * h) for k in _OFFSETS])
    return np.tensordot(weights, samples, axes=1) / h**order


def vee(S: np.ndarray) -> np.ndarray:
    """The vector of a skew-symmetric matrix (its antisymmetric part)."""
    A = 0.5 * (S - S.T)
    return np.array([A[2, 1], A[0, 2], A[1, 0]])


@dataclass(frozen=True)
class Motion:
    """Position (m) and Z-Y-X angles (rad) as sums of sinusoids of time.

    Each of the six coordinates is ``sum_k A_k sin(f_k t + phi_k)`` plus an
    offset: smooth, bounded, and exciting every axis.
    """

    amplitudes: np.ndarray  # (6, K)
    frequencies: np.ndarray  # (6, K) rad/s
    phases: np.ndarray  # (6, K)
    offsets: np.ndarray  # (6,)
    drift: np.ndarray = None  # (6,) per second: a constant cruise speed

    @classmethod
    def named(cls, kind: str, seed: int = 0) -> "Motion":
        """``excite`` (translation and rotation about every axis), ``still``,
        ``cruise`` (steady forward speed, gentle sway), ``tumble`` (large
        rotations about every axis) or ``flip`` (the body turned over through
        pitch 90 degrees and back every :data:`FLIP_PERIOD` seconds, with
        excite's translation and gentler roll and yaw)."""
        base = cls.random(seed)
        if kind == "excite":
            return base
        if kind == "still":
            zero = np.zeros_like(base.amplitudes)
            return cls(zero, base.frequencies, base.phases, base.offsets)
        if kind == "cruise":
            amp = base.amplitudes * np.array([0.2, 0.2, 0.2, 0.08, 0.08, 0.15])[:, None]
            return cls(amp, base.frequencies, base.phases, base.offsets, np.array([0.8, 0, 0, 0, 0, 0.0]))
        if kind == "tumble":
            amp = base.amplitudes * np.array([1, 1, 1, 2.5, 1.2, 3.0])[:, None]
            return cls(_keep_pitch(amp, base.offsets), base.frequencies, base.phases, base.offsets)
        if kind == "flip":
            amp = np.hstack([base.amplitudes * np.array([1, 1, 1, 0.3, 0.15, 0.3])[:, None], np.zeros((6, 1))])
            freq = np.hstack([base.frequencies, np.full((6, 1), 2 * np.pi / FLIP_PERIOD)])
            phases = np.hstack([base.phases, np.zeros((6, 1))])
            offsets = base.offsets.copy()
            amp[4, -1], phases[4, -1], offsets[4] = FLIP_ANGLE / 2, -np.pi / 2, FLIP_ANGLE / 2
            offsets[4] -= np.sum(amp[4, :-1] * np.sin(phases[4, :-1]))  # level at t = 0
            return cls(amp, freq, phases, offsets)
        raise ValueError(f"unknown motion {kind!r}")

    def coordinates_many(self, t: np.ndarray) -> np.ndarray:
        """:meth:`coordinates` for an array of times: shape ``(len(t), 6)``."""
        t = np.asarray(t, float)
        waves = self.amplitudes[None] * np.sin(self.frequencies[None] * t[:, None, None] + self.phases[None])
        out = self.offsets + waves.sum(axis=2)
        if self.drift is not None:
            out = out + t[:, None] * self.drift
        return out

    @classmethod
    def random(cls, seed: int = 0, harmonics: int = 3, scale: float = 1.0) -> "Motion":
        rng = np.random.default_rng(seed)
        amp = rng.uniform(0.2, 1.0, (6, harmonics)) * scale
        amp[3:] *= 0.6
        offsets = rng.uniform(-1, 1, 6) * np.array([1, 1, 1, 0.3, 0.2, 0.3])
        return cls(
            amplitudes=_keep_pitch(amp, offsets),
            frequencies=rng.uniform(0.3, 2.0, (6, harmonics)),
            phases=rng.uniform(0, 2 * np.pi, (6, harmonics)),
            offsets=offsets,
        )

    def coordinates(self, t: float) -> np.ndarray:
        out = self.offsets + np.sum(self.amplitudes * np.sin(self.frequencies * t + self.phases), axis=1)
        return out if self.drift is None else out + t * self.drift

    def position(self, t: float) -> np.ndarray:
        return self.coordinates(t)[:3]

    def attitude(self, t: float) -> np.ndarray:
        return rotation_zyx_rad(*self.coordinates(t)[3:])

    def point(self, p, t: float) -> np.ndarray:
        """World position of the body point ``p``."""
        return self.position(t) + self.attitude(t) @ np.asarray(p, float)

    def body_rate(self, t: float, h: float = 1e-2) -> np.ndarray:
        """``w`` with ``[w]x = R^T dR/dt`` (body frame)."""
        return vee(self.attitude(t).T @ derivative(self.attitude, t, h))

    def body_angular_acceleration(self, t: float, h: float = 1e-2) -> np.ndarray:
        return derivative(lambda s: self.body_rate(s, h), t, h)

    def body_acceleration(self, t: float, h: float = 1e-2) -> np.ndarray:
        """Acceleration of the body origin, in body axes."""
        return self.attitude(t).T @ derivative(self.position, t, h, order=2)

    def point_acceleration(self, p, t: float, h: float = 1e-2) -> np.ndarray:
        """World acceleration of the body point ``p``."""
        return derivative(lambda s: self.point(p, s), t, h, order=2)


def gravity_world(frame: str, g: float) -> np.ndarray:
    """The gravity vector in the world frame of a body frame (ENU or NED)."""
    return np.array([0.0, 0.0, -g if frame == "FLU" else g])


# --------------------------------------------------------------------------
# A whole run: true states and sensor readings from the trajectory itself


@dataclass(frozen=True)
class Recording:
    """What the simulator produced: sample times, true physical states (the
    order of :data:`observa.model.physical.KINEMATIC` plus biases), readings
    (NaN where a reading is not taken at that time: the sensor's own rate
    and ``available`` windows, :mod:`observa.filter.schedule`)."""

    times: np.ndarray  # (T,)
    truth: np.ndarray  # (T, n)
    readings: np.ndarray  # (T, m)
    noise: np.ndarray  # (m,) standard deviations used
    biases: dict  # state name -> turn-on value (the track, drifting with bias_random_walk, is in truth)
    #: (T, k) the simulated Gauss-Markov error of each reading whose sensor
    #: gives a ``correlation_time``, in reading order.
    correlated: np.ndarray | None = None


@dataclass(frozen=True)
class Trajectory:
    """A simulated motion on a finite-difference grid, for the sensor kinds'
    ``simulate`` functions: every quantity comes from positions and
    attitudes sampled around each time and differenced."""

    positions: np.ndarray  # (9, T, 3): the origin at t + k h, k = -4..4
    attitudes: np.ndarray  # (9, T, 3, 3)
    rate: np.ndarray  # (T, 3) body rates
    gravity: np.ndarray  # (3,) world gravity
    h: float
    frame: str = "FLU"  # the layout's body frame: its world is ENU (z up) or NED (z down)

    @property
    def attitude(self) -> np.ndarray:
        return self.attitudes[4]

    def body_point(self, sensor) -> np.ndarray:
        return np.array(sensor.numeric_position(), float)

    def point_position(self, p) -> np.ndarray:
        """World position ``(T, 3)`` of the body point ``p``."""
        return self.positions[4] + np.einsum("tij,j->ti", self.attitude, p)

    def point_velocity(self, p) -> np.ndarray:
        """World velocity ``(T, 3)`` of the body point ``p``, by finite differences."""
        point = self.positions + np.einsum("ktij,j->kti", self.attitudes, p)
        return np.tensordot(_D1, point, axes=1) / self.h

    def point_acceleration(self, p) -> np.ndarray:
        """World acceleration ``(T, 3)`` of the body point ``p``, by finite differences."""
        point = self.positions + np.einsum("ktij,j->kti", self.attitudes, p)
        return np.tensordot(_D2, point, axes=1) / self.h**2

    def mount(self, sensor) -> np.ndarray:
        return rotation_zyx(*sensor.rotation)

    def to_sensor(self, sensor, world: np.ndarray) -> np.ndarray:
        """World vectors ``(T, 3)`` into the sensor frame: ``M^T R^T v``."""
        return np.einsum("tji,tj->ti", self.attitude, world) @ self.mount(sensor)


#: What one run holds in memory: measured, a run keeps about 110 floats per
#: sample plus 14 per state and sample (the recording, four filter runs and
#: their sigmas), so these two bounds keep it under about 4 GB.
MAX_SAMPLES = 1_000_000
MAX_STATE_SAMPLES = 30_000_000


def check_size(states: int, duration: float, rate: float, samples: float | None = None) -> None:
    """Refuse a run of ``duration × rate`` samples (or ``samples``, a grid
    with faster sensors' readings) of ``states`` states that would not fit
    in memory, before it allocates.

    >>> check_size(21, 1e6, 1e6)
    Traceback (most recent call last):
    ...
    observa.errors.ResourceError: 1e+12 samples; a run holds at most 1,000,000 samples in memory
    """
    samples = duration * rate if samples is None else samples
    if not samples <= MAX_SAMPLES:
        raise ResourceError(f"{samples:g} samples; a run holds at most {MAX_SAMPLES:,} samples in memory", about="run")
    if states * samples > MAX_STATE_SAMPLES:
        raise ResourceError(f"{samples:g} samples of {states} states; a run holds at most "
                            f"{MAX_STATE_SAMPLES:,} state-samples in memory ({MAX_STATE_SAMPLES // states:,} "
                            f"samples of {states} states)", about="run")  # fmt: skip


def check_noise(layout) -> None:
    """Refuse a filter run on a layout with a reading of ``noise = 0``: an
    exact reading, which a filter cannot weigh against its model (its
    innovation covariance loses rank with the prior; the views take it as
    an exact constraint instead).

    >>> from observa.layout import layout_from_dict
    >>> check_noise(layout_from_dict({"sensors": [{"type": "gyroscope", "noise": 0}]}, "g.toml"))
    Traceback (most recent call last):
    ...
    observa.errors.InputError: g.toml: gyroscope1: noise = 0 is an exact reading, which a filter cannot weigh against its model; give the sensor's σ (a small one, such as 1e-6, for a near-perfect sensor)
    """
    from observa.errors import InputError
    from observa.sensors import REGISTRY

    exact = [s.name for s in layout.sensors if min(REGISTRY[s.type].noise_of(s), default=1.0) <= 0.0]
    if exact:
        raise InputError(f"{layout.source}: {', '.join(exact)}: noise = 0 is an exact reading, which a filter cannot "
                         "weigh against its model; give the sensor's σ (a small one, such as 1e-6, for a "
                         "near-perfect sensor)", about="noise")  # fmt: skip


@dataclass(frozen=True)
class Path:
    """A motion given by a function: ``coordinates(t)`` maps an array of
    times to ``(len(t), 6)``, the origin's position (m) and the Z-Y-X angles
    (rad).  :func:`record` differentiates it as it does a :class:`Motion`'s
    sinusoids (``observa witness`` hands it the motion it built)."""

    coordinates: Callable

    def coordinates_many(self, t: np.ndarray) -> np.ndarray:
        return np.asarray(self.coordinates(np.asarray(t, float)), float).reshape(-1, 6)


def record(layout, motion: Motion, duration: float, rate: float, seed: int = 0, h: float = 1e-2,
           turn_on: dict | None = None, noisy: bool = True) -> Recording:  # fmt: skip
    """Simulate ``layout`` along ``motion`` (a :class:`Motion` or a
    :class:`Path`): every reading from its kind's ``simulate`` on the
    finite-difference :class:`Trajectory` (never from a model), plus the
    layout's noise (or the kind's default) and a constant bias per biased
    axis, taken at the sensor's own times
    (:func:`observa.filter.schedule.schedule`: ``rate`` is the steps', and
    that of a sensor without a rate).  A sensor with a ``correlation_time``
    has, instead of white noise, a first-order Gauss-Markov error of the
    same σ, stepped exactly between samples (its own random stream, so the
    other sensors' noise is what it would be without it).  ``turn_on``
    (``{state: value}``) sets the turn-on biases instead of drawing them (a
    state not given is 0); ``noisy=False`` leaves the readings noise-free.
    """
    from observa.filter.schedule import schedule
    from observa.sensors import REGISTRY, measurement_order

    from observa.filter.envelope import EnvelopedMotion
    from observa.model.envelope import ENVELOPE_SIGMA, constraints

    if layout.envelope:  # the body moves within [motion]
        motion = EnvelopedMotion.of(motion, layout.envelope)
    rng = np.random.default_rng(seed)
    plan = schedule(layout, duration, rate)
    times = plan.times
    pos, R, vel, acc, w, alpha = _kinematics(motion, times, h)
    traj = Trajectory(pos, R, w, gravity_world(layout.frame, layout.gravity), h, layout.frame)
    readings, noise, biases, correlated = [], [], {}, []
    held = constraints(layout.envelope)
    ordered = measurement_order(layout)
    linear = sum(REGISTRY[s.type].linear for s in ordered)
    for index, s in enumerate(ordered + (None,)):
        if index == linear and held:  # the envelope's rows follow the emission block's sensors, as in the model
            readings.append(_envelope(held, pos, vel, acc, R, w, alpha, rng))
            noise += [ENVELOPE_SIGMA] * len(held)
        if s is None:
            break
        kind = REGISTRY[s.type]
        if kind.simulate is None:
            raise NotImplementedError(f"sensor kind {s.type!r} has no simulate()")
        sd = np.array(kind.noise_of(s))  # per reading (a GNSS fix: horizontal and vertical)
        cols = kind.columns(s)
        body = kind.simulate(s, traj)[:, cols]
        if s.bias:
            spread = s.option("bias_sigma", kind.bias_spread)  # the turn-on bias, drawn once
            b = rng.normal(0.0, spread, len(cols))
            if turn_on is not None:
                b = np.array([turn_on.get(f"b_{s.name}_{a}" if a else f"b_{s.name}", 0.0) for a in s.axes])
            walk = s.option("bias_random_walk", 0.0)  # then its drift: a Wiener process, per √s
            drift = np.cumsum(rng.normal(0.0, walk * np.sqrt(np.diff(times, prepend=times[0]))[:, None],
                                         (len(times), len(cols))), axis=0) if walk else 0.0  # fmt: skip
            track = b + drift
            biases.update({f"b_{s.name}_{a}": np.broadcast_to(track, (len(times), len(cols)))[:, k]
                           for k, a in enumerate(s.axes)})  # fmt: skip
            body = body + track
        white = rng.normal(0.0, sd, body.shape) if noisy else 0.0
        tau = s.option("correlation_time")
        if tau is not None and noisy:
            error = gauss_markov(times, float(tau), sd, np.random.default_rng([seed, 2, index]))
            correlated.append(error)
            readings.append(body + error)
        else:
            if tau is not None:
                correlated.append(np.zeros(body.shape))
            readings.append(body + white)
        noise += list(sd)
    bias_track = np.stack(list(biases.values()), axis=1) if biases else np.zeros((len(times), 0))
    truth = np.hstack([pos[4], vel, acc, _angles(motion, times), w, alpha, bias_track])
    biases = {name: float(track[0]) for name, track in biases.items()}  # the turn-on values
    out = np.hstack(readings)
    if not plan.every_step:
        out[~plan.mask] = np.nan
    gm = np.hstack(correlated) if correlated else np.zeros((len(times), 0))
    return Recording(times, truth, out, np.array(noise), biases, gm)


def gauss_markov(times: np.ndarray, tau: float, sd: np.ndarray, rng) -> np.ndarray:
    """A first-order Gauss-Markov process of stationary σ ``sd`` (one column
    each) and time constant ``tau`` at ``times``, started in its stationary
    distribution: ``e' = phi e + sqrt(1 - phi^2) sd xi``, ``phi = exp(-dt/tau)``."""
    sd = np.asarray(sd, float)
    out = np.empty((len(times), len(sd)))
    out[0] = rng.normal(0.0, 1.0, len(sd)) * sd
    phi = np.exp(-np.diff(times) / tau)
    drive = rng.normal(0.0, 1.0, (len(times) - 1, len(sd))) * sd * np.sqrt(1.0 - phi**2)[:, None]
    for k in range(1, len(times)):
        out[k] = phi[k - 1] * out[k - 1] + drive[k - 1]
    return out


#: Samples per slice of the trajectory's finite differences (their work arrays stay below ~0.2 GB).
_CHUNK = 20_000


def _kinematics(motion: Motion, times: np.ndarray, h: float) -> tuple:
    """``(positions (9, T, 3), attitudes (9, T, 3, 3), v, a, w, alpha)`` by
    finite differences: the 9-point stencil around each time for ``p``,
    ``R``, ``v`` and ``a``; ``w`` from ``R^T dR/dt`` at each of those nine
    points (the same stencil on 17 points), ``alpha`` its difference."""
    T = len(times)
    pos, R = np.empty((9, T, 3)), np.empty((9, T, 3, 3))
    w, alpha = np.empty((T, 3)), np.empty((T, 3))
    wide = np.arange(-8, 9) * h
    for start in range(0, T, _CHUNK):
        t = times[start:start + _CHUNK]
        c = motion.coordinates_many((t[None, :] + wide[:, None]).ravel()).reshape(17, len(t), 6)
        Rw = rotation_zyx_array(c[..., 3], c[..., 4], c[..., 5])  # (17, t, 3, 3)
        inner = slice(start, start + len(t))
        pos[:, inner], R[:, inner] = c[4:13, :, :3], Rw[4:13]
        # w at each of the nine inner points: R^T dR/dt, dR/dt from the stencil around it
        w_grid = np.stack([_vee_many(np.einsum("tji,tjk->tik", Rw[k + 4], np.tensordot(_D1, Rw[k:k + 9], axes=1) / h))
                           for k in range(9)])  # fmt: skip
        w[inner] = w_grid[4]
        alpha[inner] = np.tensordot(_D1, w_grid, axes=1) / h
    vel = np.tensordot(_D1, pos, axes=1) / h
    acc = np.tensordot(_D2, pos, axes=1) / h**2
    return pos, R, vel, acc, w, alpha


def _angles(motion: Motion, times: np.ndarray) -> np.ndarray:
    return motion.coordinates_many(times)[:, 3:6]


def _envelope(held, pos, vel, acc, R, w, alpha, rng) -> np.ndarray:
    """The envelope's zero readings as the trajectory gives them, with their noise."""
    from observa.filter.envelope import envelope_readings
    from observa.model.envelope import ENVELOPE_SIGMA

    true = envelope_readings(held, pos[4], vel, acc, R[4], w, alpha)
    return true + rng.normal(0.0, ENVELOPE_SIGMA, true.shape)


def _vee_many(S: np.ndarray) -> np.ndarray:
    A = 0.5 * (S - np.swapaxes(S, -1, -2))
    return np.stack([A[..., 2, 1], A[..., 0, 2], A[..., 1, 0]], axis=-1)
