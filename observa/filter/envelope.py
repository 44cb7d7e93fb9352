"""The simulator's side of the motion envelope (``[motion]``): a motion held
to it, and the constrained quantities read off the simulated trajectory.

``planar`` keeps the body level on z = 0 (the height, roll and pitch of the
motion at zero).  ``nonholonomic`` turns the body to face along its own
velocity (yaw the heading of the horizontal velocity, and without
``planar`` pitch its climb), so no body velocity is lateral or vertical;
the motion is driven forward at :data:`CRUISE` m/s at least, its other
translations scaled below that speed, so that the heading is defined at
every instant (a wheeled robot that stops has no heading to keep).  A
motion without translation (``still``) is left as it is.

The readings (:func:`envelope_readings`) come from the trajectory the
simulator built, never from a model: the height and its derivatives, the
attitude's entries, the finite-difference body velocity and acceleration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: The forward speed (m/s) a nonholonomic motion keeps at least.
CRUISE = 1.0
#: The translations across the heading stay below this share of the forward speed.
ACROSS = 0.6


@dataclass(frozen=True)
class EnvelopedMotion:
    """A :class:`~observa.filter.simulate.Motion` held to an envelope; it gives
    the same ``coordinates_many`` (position and Z-Y-X angles)."""

    base: object
    planar: bool
    nonholonomic: bool

    @classmethod
    def of(cls, motion, envelope) -> "EnvelopedMotion":
        from dataclasses import replace

        if envelope.nonholonomic and (np.any(motion.amplitudes[:3]) or motion.drift is not None):
            amp = motion.amplitudes.copy()
            drift = np.zeros(6) if motion.drift is None else np.array(motion.drift, float)
            drift[0] = max(drift[0], CRUISE)
            drift[1:3] = 0.0
            speed = lambda row: float(np.sum(np.abs(amp[row] * motion.frequencies[row])))  # noqa: E731
            if speed(0) > 0.5 * drift[0]:  # forward speed at least half the drift
                amp[0] *= 0.5 * drift[0] / speed(0)
            for row in (1, 2):
                if speed(row) > ACROSS * 0.5 * drift[0]:
                    amp[row] *= ACROSS * 0.5 * drift[0] / speed(row)
            motion = replace(motion, amplitudes=amp, drift=drift)
        return cls(motion, envelope.planar, envelope.nonholonomic)

    def coordinates_many(self, t: np.ndarray) -> np.ndarray:
        t = np.asarray(t, float)
        c = self.base.coordinates_many(t)
        if self.planar:
            c[:, 2] = 0.0
            c[:, 3:5] = 0.0
        if self.nonholonomic:
            v = self.velocity(t)
            moving = np.hypot(v[:, 0], v[:, 1]) > 1e-9
            c[moving, 5] = np.arctan2(v[moving, 1], v[moving, 0])
            if not self.planar:
                c[moving, 4] = -np.arctan2(v[moving, 2], np.hypot(v[moving, 0], v[moving, 1]))
        return c

    def velocity(self, t: np.ndarray) -> np.ndarray:
        """The position's time derivative, from the sinusoids themselves."""
        m = self.base
        rates = m.amplitudes[None, :3] * m.frequencies[None, :3] * np.cos(m.frequencies[None, :3] * t[:, None, None]
                                                                           + m.phases[None, :3])  # fmt: skip
        v = rates.sum(axis=2)
        if m.drift is not None:
            v = v + np.asarray(m.drift, float)[:3]
        if self.planar:
            v[:, 2] = 0.0
        return v


def envelope_readings(features: tuple, positions, velocity, acceleration, attitudes, rates, angular) -> np.ndarray:
    """The constrained features along a simulated run, ``(T, len(features))``:
    ``p_z`` (the height), ``u_*`` and ``a_z`` (the body-frame velocity and
    acceleration of the origin, by finite differences), ``R31 R32`` (the
    attitude's entries), ``w_*`` and ``alpha_*`` (the body rates and their
    derivative)."""
    body_velocity = np.einsum("tji,tj->ti", attitudes, velocity)
    body_acceleration = np.einsum("tji,tj->ti", attitudes, acceleration)
    columns = {
        "p_z": positions[:, 2], "u_y": body_velocity[:, 1], "u_z": body_velocity[:, 2],
        "a_z": body_acceleration[:, 2], "R31": attitudes[:, 2, 0], "R32": attitudes[:, 2, 1],
        "w_x": rates[:, 0], "w_y": rates[:, 1], "alpha_x": angular[:, 0], "alpha_y": angular[:, 1],
    }  # fmt: skip
    return np.stack([columns[f] for f in features], axis=1) if features else np.zeros((len(positions), 0))
