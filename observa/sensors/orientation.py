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

import math
from functools import lru_cache

import numpy as np

from observa.model.kinematics import rotation_zyx, rotation_zyx_array, rotation_zyx_rad
from observa.sensors.keys import ROTATION, Key, non_negative
from observa.sensors.kind import RosInput, SensorKind

ROWS = ("roll", "pitch", "yaw")
AXES = Key("axes", "axes", "the angles read, a subset of roll pitch yaw (radians, Z-Y-X, sensor frame in the world)")


RELATIVE = Key("relative", "boolean", "an unknown constant offset on each reading (one state each): changes only",
               stores="bias")  # fmt: skip
OFFSET_SIGMA = Key("offset_sigma", "number", "σ of that offset at the start, the reading's unit (with relative)",
                   check=non_negative, stores="bias_sigma", unit="reading")  # fmt: skip


def atan2(y, x):
    """``arctan2`` that also takes complex numbers (complex steps): the
    branch is chosen by the real parts, the value is analytic; a Taylor
    series (the dynamic view's jets) is its own.

    >>> bool(abs(atan2(-1.0 + 0j, -1.0 + 0j).real - np.arctan2(-1.0, -1.0)) < 1e-15)
    True
    """
    if not (isinstance(y, (complex, np.complexfloating)) or isinstance(x, (complex, np.complexfloating))):
        return np.arctan2(y, x)
    xr, yr = np.real(x), np.real(y)
    if xr > 0:
        return np.arctan(y / x)
    if xr < 0:
        return np.arctan(y / x) + (np.pi if yr >= 0 else -np.pi)
    return (np.pi / 2 if yr >= 0 else -np.pi / 2) - np.arctan(x / y)


def angles(S) -> np.ndarray:
    """Z-Y-X angles of one rotation matrix ``S``: floats quickly, and written
    with arc tangents and a root only, so that complex steps and Taylor
    series go through (``pitch = atan2(-S31, sqrt(S32² + S33²))``)."""
    if S.dtype.kind == "f":
        return np.array([math.atan2(S[2, 1], S[2, 2]), -math.asin(min(1.0, max(-1.0, S[2, 0]))),
                         math.atan2(S[1, 0], S[0, 0])])  # fmt: skip
    pitch = atan2(-S[2, 0], np.sqrt(S[2, 1] * S[2, 1] + S[2, 2] * S[2, 2]))
    return np.array([atan2(S[2, 1], S[2, 2]), pitch, atan2(S[1, 0], S[0, 0])], dtype=S.dtype)


@lru_cache(maxsize=256)
def mount(rotation: tuple) -> np.ndarray:
    """The mounting rotation of a sensor's ``rotation`` (degrees), once per process."""
    M = rotation_zyx(*rotation)
    M.setflags(write=False)
    return M


def attitude(x) -> np.ndarray:
    """``R(roll, pitch, yaw)`` of the kinematic states: quick for floats (and
    once for the readings and Jacobians of one state), complex steps and
    Taylor series (object arrays) through numpy."""
    if np.asarray(x).dtype.kind == "f":
        return _attitude(float(x[9]), float(x[10]), float(x[11]))
    return rotation_zyx_array(x[9], x[10], x[11])


@lru_cache(maxsize=16)
def _attitude(roll: float, pitch: float, yaw: float) -> np.ndarray:
    R = rotation_zyx_rad(roll, pitch, yaw)
    R.setflags(write=False)
    return R


def reading(sensor, layout, x):
    """The sensor frame's Z-Y-X angles at the kinematic states ``x``."""
    return angles(attitude(x) @ mount(tuple(sensor.rotation)))


def angle_rates(S_angles, M, body_angles) -> np.ndarray:
    """``d(sensor angles)/d(body angles)``: the body's angular velocity is
    ``E(roll, pitch) (roll', pitch', yaw')``, the sensor frame's is ``M^T``
    of it, and its angles' rates are ``E(roll_s, pitch_s)^-1`` of that."""
    from observa.model.kinematics import euler_to_body

    r, p = float(S_angles[0]), float(S_angles[1])
    cr, sr, cp, tp = math.cos(r), math.sin(r), math.cos(p), math.tan(p)
    inverse = np.array([[1.0, sr * tp, cr * tp], [0.0, cr, -sr], [0.0, sr / cp, cr / cp]])  # E(r, p)^-1
    return inverse @ (M.T @ euler_to_body(float(body_angles[0]), float(body_angles[1])))


def jacobian(sensor, layout, x):
    """``dh/dx`` in closed form: only the angles' columns (:func:`angle_rates`)."""
    x = np.asarray(x, float)
    M = mount(tuple(sensor.rotation))
    J = np.zeros((3, 18))
    J[:, 9:12] = angle_rates(angles(attitude(x) @ M), M, x[9:11])
    return J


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
    jacobian=jacobian,
    rows=ROWS,
    angles=("roll", "pitch", "yaw"),
    simulate=simulate,
    noise=0.01,
    bias_spread=0.3,
    bias_prior=1.0,
    estimate=True,
    example={"sensors": [
        {"type": "orientation", "name": "ahrs", "rotation": [5, 10, -40]},
        {"type": "orientation", "name": "compass", "axes": ["yaw"], "relative": True, "offset_sigma": 0.2}]},  # fmt: skip
    ros=RosInput("imu", (("roll", "roll"), ("pitch", "pitch"), ("yaw", "yaw")), role="attitude", relative=True),
)
