"""Orientation: an AHRS or IMU driver's attitude, Z-Y-X angles of its own
frame in the world (a ROS ``Imu.orientation``).

The sensor frame is the body frame turned by the mounting ``M``, so its
attitude is ``R M`` and it reads ``roll = atan2(S32, S33)``, ``pitch =
-asin(S31)``, ``yaw = atan2(S21, S11)`` of ``S = R(roll, pitch, yaw) M``
(radians; ``axes`` keeps some of the three).  Not polynomial in the
emission view's feature states (the arc tangents), so the kind gives
``h`` itself, written once with numpy and complex-safe (its Jacobian is
exact by complex steps).

``relative = true`` adds an unknown constant offset to each reading (one
state each, ``b_<name>_<axis>``, its prior σ ``offset_sigma``): an IMU whose
yaw is not referenced to north, a pose fused relative to the first
measurement (robot_localization's ``_relative``).  Its readings then tell
the changes of the angles, not the angles.

Roll and pitch from an AHRS are gravity's direction: they hold; yaw is the
magnetic heading's, and without it nothing bounds yaw.
"""

from __future__ import annotations

import numpy as np

from observa.model.kinematics import rotation_zyx, rotation_zyx_array
from observa.sensors.keys import ROTATION, Key
from observa.sensors.kind import SensorKind

ROWS = ("roll", "pitch", "yaw")
AXES = Key("axes", "axes", "the angles read, a subset of roll pitch yaw (radians, Z-Y-X, sensor frame in the world)")


def _non_negative(value) -> str | None:
    return f"must be at least 0, got {value:g}" if value < 0 else None


RELATIVE = Key("relative", "boolean", "an unknown constant offset on each reading (one state each): changes only",
               stores="bias")  # fmt: skip
OFFSET_SIGMA = Key("offset_sigma", "number", "σ of that offset at the start, the reading's unit (with relative)",
                   check=_non_negative, stores="bias_sigma")  # fmt: skip


def atan2(y, x):
    """``arctan2`` that also takes complex numbers (complex steps): the
    branch is chosen by the real parts, the value is analytic.

    >>> bool(abs(atan2(-1.0 + 0j, -1.0 + 0j).real - np.arctan2(-1.0, -1.0)) < 1e-15)
    True
    """
    if not (np.iscomplexobj(y) or np.iscomplexobj(x)):
        return np.arctan2(y, x)
    xr, yr = np.real(x), np.real(y)
    if xr > 0:
        return np.arctan(y / x)
    if xr < 0:
        return np.arctan(y / x) + (np.pi if yr >= 0 else -np.pi)
    return (np.pi / 2 if yr >= 0 else -np.pi / 2) - np.arctan(x / y)


def angles(S) -> np.ndarray:
    """Z-Y-X angles of one rotation matrix ``S`` (complex-safe)."""
    return np.array([atan2(S[2, 1], S[2, 2]), -np.arcsin(S[2, 0]), atan2(S[1, 0], S[0, 0])])


def reading(sensor, layout, x):
    """The sensor frame's Z-Y-X angles at the kinematic states ``x``."""
    S = rotation_zyx_array(x[9], x[10], x[11]) @ rotation_zyx(*sensor.rotation)
    return angles(S)


def simulate(sensor, traj):
    """The angles of the simulated attitudes turned by the mounting."""
    from observa.model.kinematics import zyx_angles

    return zyx_angles(traj.attitude @ traj.mount(sensor))


KIND = SensorKind(
    name="orientation",
    unit="rad",
    measures="Z-Y-X angles of its own frame in the world (an AHRS), of R M",
    keys=(ROTATION, AXES, RELATIVE, OFFSET_SIGMA),
    reading=reading,
    rows=ROWS,
    simulate=simulate,
    noise=0.01,
    bias_spread=0.3,
    bias_prior=1.0,
    estimate=True,
)
