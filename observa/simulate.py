"""An independent rigid-body simulator: motion as smooth functions of time,
every derivative taken by finite differences.

Nothing here calls a sensor model.  A sensor point's world position is
``r(t) + R(t) p``; its acceleration is the second difference of that, its
angular rate comes from ``R^T dR/dt``.  This is what the derived models are
checked against.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from observa.kinematics import rotation_zyx_rad

# Central-difference weights of order 8 (error O(h^8)) for the first and
# second derivative on the points -4h ... 4h.
_D1 = np.array([1 / 280, -4 / 105, 1 / 5, -4 / 5, 0.0, 4 / 5, -1 / 5, 4 / 105, -1 / 280])
_D2 = np.array([-1 / 560, 8 / 315, -1 / 5, 8 / 5, -205 / 72, 8 / 5, -1 / 5, 8 / 315, -1 / 560])
_OFFSETS = np.arange(-4, 5)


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

    @classmethod
    def random(cls, seed: int = 0, harmonics: int = 3, scale: float = 1.0) -> "Motion":
        rng = np.random.default_rng(seed)
        amp = rng.uniform(0.2, 1.0, (6, harmonics)) * scale
        amp[3:] *= 0.6  # angles: keep pitch away from +-90 degrees
        return cls(
            amplitudes=amp,
            frequencies=rng.uniform(0.3, 2.0, (6, harmonics)),
            phases=rng.uniform(0, 2 * np.pi, (6, harmonics)),
            offsets=rng.uniform(-1, 1, 6) * np.array([1, 1, 1, 0.3, 0.2, 0.3]),
        )

    def coordinates(self, t: float) -> np.ndarray:
        return self.offsets + np.sum(self.amplitudes * np.sin(self.frequencies * t + self.phases), axis=1)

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
