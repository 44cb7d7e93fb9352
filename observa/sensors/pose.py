"""Pose: the world position of a point of the body and/or the attitude of
the sensor's frame (SLAM, visual odometry, AMCL, GPS odometry: a ROS
``PoseWithCovariance`` in the world frame).

The point ``p`` (``position``) is at ``r + R p`` in the world; the sensor
frame, the body frame turned by the mounting ``M``, has attitude ``R M``.
The six readings are that position (``x y z``, metres, world axes) and the
Z-Y-X angles of ``R M`` (``roll pitch yaw``, radians); ``axes`` keeps some
(a 2-D SLAM: ``["x", "y", "yaw"]``; GPS odometry: ``["x", "y"]``).  The
angles are not polynomial in the feature states, so the kind gives ``h``
itself (numpy, complex-safe), as :mod:`observa.sensors.orientation` does.

``relative = true``: an unknown constant offset on each reading (one state
each, prior σ ``offset_sigma``): a pose taken relative to its first
measurement tells how the pose changed, not where it is.  A pose read
differentially (robot_localization's ``_differential``) is a velocity: a
``twist``.
"""

from __future__ import annotations

import numpy as np

from observa.sensors.keys import POSITION, ROTATION, Key, non_negative
from observa.sensors.kind import RosInput, SensorKind
from observa.sensors.orientation import OFFSET_SIGMA, RELATIVE, angles, attitude, mount

ROWS = ("x", "y", "z", "roll", "pitch", "yaw")
AXES = Key("axes", "axes", "the readings kept, a subset of x y z (m, world) roll pitch yaw (rad)")


NOISE_POSITION = Key("noise_position", "number", "σ of x y z, metres (default: noise, else 0.1)", check=non_negative,
                     unit="m")  # fmt: skip
NOISE_ATTITUDE = Key("noise_attitude", "number", "σ of roll pitch yaw, radians (default: noise, else 0.02)",
                     check=non_negative, unit="rad")  # fmt: skip
#: A SLAM pose's σ: position (m), attitude (rad).
DEFAULT_NOISE = (0.1, 0.02)


def reading(sensor, layout, x):
    """The point's world position and the sensor frame's angles at ``x``."""
    R = attitude(x)
    point = x[0:3] + R @ np.array(sensor.numeric_position(), float)
    return np.concatenate([point, angles(R @ mount(tuple(sensor.rotation)))])


def jacobian(sensor, layout, x):
    """``dh/dx`` in closed form: the point moves with ``p`` and, as the body
    turns by ``dtheta = E dangles`` (body frame), by ``R (dtheta x p_s) =
    -R [p_s]x E dangles``; the angles as :func:`observa.sensors.orientation.angle_rates`."""
    from observa.model.kinematics import euler_to_body
    from observa.sensors.orientation import angle_rates

    x = np.asarray(x, float)
    R = attitude(x)
    p = np.array(sensor.numeric_position(), float)
    skew = np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])
    J = np.zeros((6, 18))
    J[0:3, 0:3] = np.eye(3)
    J[0:3, 9:12] = -R @ skew @ euler_to_body(float(x[9]), float(x[10]))
    M = mount(tuple(sensor.rotation))
    J[3:6, 9:12] = angle_rates(angles(R @ M), M, x[9:11])
    return J


def row_noise(sensor) -> list:
    position = sensor.option("noise_position", sensor.noise if sensor.noise is not None else DEFAULT_NOISE[0])
    attitude = sensor.option("noise_attitude", sensor.noise if sensor.noise is not None else DEFAULT_NOISE[1])
    return [position if a in ("x", "y", "z") else attitude for a in sensor.axes]


def simulate(sensor, traj):
    """The simulated point's track and the simulated attitudes' angles."""
    from observa.model.kinematics import zyx_angles

    point = traj.point_position(traj.body_point(sensor))
    return np.hstack([point, zyx_angles(traj.attitude @ traj.mount(sensor))])


KIND = SensorKind(
    name="pose",
    unit="m, rad",
    measures="world position of its point, r + R p, and Z-Y-X angles of R M",
    keys=(POSITION, ROTATION, AXES, NOISE_POSITION, NOISE_ATTITUDE, RELATIVE, OFFSET_SIGMA),
    reading=reading,
    jacobian=jacobian,
    rows=ROWS,
    angles=("roll", "pitch", "yaw"),
    simulate=simulate,
    noise=DEFAULT_NOISE[0],
    row_noise=row_noise,
    bias_spread=0.3,
    bias_prior=1.0,
    estimate=True,
    example={"sensors": [
        {"type": "pose", "name": "slam", "position": [0.2, 0.1, -0.3], "rotation": [0, 0, 90], "axes": ["x", "y", "yaw"]},
        {"type": "pose", "name": "vo", "position": [-0.1, 0.0, 0.2], "rotation": [20, -30, 0], "relative": True}]},  # fmt: skip
    ros=RosInput("pose", tuple((a, a) for a in ROWS), role="pose", relative=True),
)
