"""Frames and rotations shared by the sensor models, the layout and the tests.

Conventions (SPEC section 1): attitude ``R`` maps body vectors to world
vectors; ``roll, pitch, yaw`` are Z-Y-X angles, ``R = Rz(yaw) Ry(pitch)
Rx(roll)``.  A mounting rotation uses the same convention from the sensor
frame to the body frame, so a triaxial sensor reads ``M.T @ v_body``.
"""

from __future__ import annotations

import math

import numpy as np

#: Sign of the gravity term ``s * g * R.T @ e_z`` in the specific force, per
#: body frame.  FLU bodies live in an ENU world (z up, gravity -g e_z, so a
#: level accelerometer at rest reads +g on z); FRD bodies in NED (z down,
#: gravity +g e_z, reading -g on body z, which again points up).
GRAVITY_SIGN = {"FLU": 1, "FRD": -1}



def _cos_sin_degrees(angle: float) -> tuple[float, float]:
    """cos and sin of an angle in degrees, exact at multiples of 90 degrees.

    ``math.cos(math.pi / 2)`` is 6e-17, not 0; a mounting rotation of 90
    degrees must give exact zeros or an unseen state would look "seen".
    """
    quarter, rest = divmod(angle, 90.0)
    if rest == 0.0:
        return [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)][int(quarter) % 4]
    rad = math.radians(angle)
    return math.cos(rad), math.sin(rad)


def rotation_zyx(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rotation matrix ``Rz(yaw) @ Ry(pitch) @ Rx(roll)`` from angles in degrees.

    >>> rotation_zyx(0, 0, 90).round(12).tolist()
    [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    """
    cr, sr = _cos_sin_degrees(roll)
    cp, sp = _cos_sin_degrees(pitch)
    cy, sy = _cos_sin_degrees(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    ) + 0.0  # "+ 0.0" turns -0.0 into 0.0 for stable printing


def rotation_zyx_rad(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Same as :func:`rotation_zyx` with angles in radians (simulators and
    the filter's hot path: scalar math, no snapping to multiples of 90)."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def quaternion_rotation_unnormalized(q: tuple) -> list[list]:
    """``|q|^2 * R(q)``: a rotation scaled by a constant, polynomial in ``q``.

    Works on any ring (Python ints, numpy arrays, sympy), which is what the
    exact generic rank needs: a random integer quaternion gives a random
    rotation up to a nonzero scale, and scaling a sensor's rows never changes
    a rank.
    """
    w, x, y, z = q
    return [
        [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z],
    ]


#: Below this |cos pitch| the Z-Y-X chart is at gimbal lock: roll and yaw
#: turn about the same axis, and roll is taken as 0.
GIMBAL_LOCK = 1e-12


def zyx_angles(R) -> np.ndarray:
    """Z-Y-X ``(roll, pitch, yaw)`` in radians of rotation matrices, shape
    ``(..., 3, 3)`` to ``(..., 3)``: the inverse of :func:`rotation_zyx_rad`
    in the principal chart (pitch within +-90 degrees).  At gimbal lock roll
    is 0 and yaw carries the turn.  The one Z-Y-X-from-matrix of observa
    (the compiled filter loop inlines the same formulas).

    >>> np.round(zyx_angles(rotation_zyx_rad(0.1, -0.2, 0.3)), 12).tolist()
    [0.1, -0.2, 0.3]
    >>> np.round(np.degrees(zyx_angles(rotation_zyx(40, 90, 10))), 9).tolist()  # locked: roll folds into yaw
    [0.0, 90.0, -30.0]
    """
    R = np.asarray(R, float)
    # atan2 of sin and cos rather than asin: exact near +-90 degrees too
    cos_pitch = np.hypot(R[..., 0, 0], R[..., 1, 0])
    pitch = np.arctan2(-R[..., 2, 0], cos_pitch)
    locked = cos_pitch < GIMBAL_LOCK
    roll = np.where(locked, 0.0, np.arctan2(R[..., 2, 1], R[..., 2, 2]))
    yaw = np.where(locked, np.arctan2(-R[..., 0, 1], R[..., 1, 1]), np.arctan2(R[..., 1, 0], R[..., 0, 0]))
    return np.stack([roll, pitch, yaw], axis=-1)


def zyx_from_matrix(R: np.ndarray) -> tuple[float, float, float]:
    """``(roll, pitch, yaw)`` in degrees of one rotation matrix
    (:func:`zyx_angles`).

    >>> [round(v, 9) for v in zyx_from_matrix(rotation_zyx(10, -20, 30))]
    [10.0, -20.0, 30.0]
    """
    return tuple(float(v) for v in np.degrees(zyx_angles(R)))


def rotation_zyx_array(roll: np.ndarray, pitch: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """:func:`rotation_zyx` for arrays of angles in radians: shape ``(..., 3, 3)``."""
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    R = np.empty(np.shape(roll) + (3, 3), dtype=np.result_type(roll, pitch, yaw, float))  # complex steps too
    R[..., 0, 0] = cy * cp
    R[..., 0, 1] = cy * sp * sr - sy * cr
    R[..., 0, 2] = cy * sp * cr + sy * sr
    R[..., 1, 0] = sy * cp
    R[..., 1, 1] = sy * sp * sr + cy * cr
    R[..., 1, 2] = sy * sp * cr - cy * sr
    R[..., 2, 0] = -sp
    R[..., 2, 1] = cp * sr
    R[..., 2, 2] = cp * cr
    return R


def euler_to_body(roll: float, pitch: float) -> np.ndarray:
    """``E`` with ``w_body = E @ (roll', pitch', yaw')`` for Z-Y-X angles (radians)."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    return np.array([[1.0, 0.0, -sp], [0.0, cr, sr * cp], [0.0, -sr, cr * cp]])
