"""Twist: the body's linear and angular velocity at a point, in the sensor's
frame (wheel or visual odometry's twist, a ROS ``TwistWithCovariance``).

The point ``p`` moves at ``u + w x p`` in body axes (``u = R^T v`` the
body-frame velocity of the origin, the emission group ``u``); the body
turns at ``w``.  Turned into the sensor frame by the mounting ``M``:
``[vx vy vz] = M^T (u + w x p)`` and ``[wx wy wz] = M^T w``.  Linear in
``u`` and ``w`` with the position and mounting as coefficients, so the
kind has an emission block.  ``axes`` keeps some of the six readings: a
differential-drive robot's odometry gives ``["vx", "wz"]`` (and, if it is
fused, ``vy = 0``: no sideways slip).

The twist carries nothing of where the body is or how it is turned (a
turn about the vertical changes no reading), so position and yaw drift
under it; tilt is unseen too.
"""

from __future__ import annotations

from observa.model.symbols import Sym, group_states
from observa.sensors.base import add, cross, make_template, matvec, transpose
from observa.sensors.keys import POSITION, ROTATION, Key, non_negative
from observa.sensors.kind import RosInput, SensorKind

ROWS = ("vx", "vy", "vz", "wx", "wy", "wz")
AXES = Key("axes", "axes", "the readings kept, a subset of vx vy vz (m/s) wx wy wz (rad/s), sensor frame")


NOISE_LINEAR = Key("noise_linear", "number", "σ of vx vy vz, m/s (default: noise, else 0.05)", check=non_negative,
                   unit="m/s")  # fmt: skip
NOISE_ANGULAR = Key("noise_angular", "number", "σ of wx wy wz, rad/s (default: noise, else 0.02)",
                    check=non_negative, unit="rad/s")  # fmt: skip
#: A wheel odometry's σ: linear (m/s), angular (rad/s).
DEFAULT_NOISE = (0.05, 0.02)


def derive(centripetal: str, bias: bool):
    s = Sym.get()
    MT = transpose(s["rotation"])
    linear = matvec(MT, add(s["u"], cross(s["w"], s["position"])))
    angular = matvec(MT, s["w"])
    states = group_states("w", centripetal) + group_states("u", centripetal)
    return make_template(linear + angular, states, ("position", "rotation"), ROWS)


def row_noise(sensor) -> list:
    """σ of each kept reading: ``noise_linear`` or ``noise_angular``, each
    falling back on ``noise``, then the default."""
    linear = sensor.option("noise_linear", sensor.noise if sensor.noise is not None else DEFAULT_NOISE[0])
    angular = sensor.option("noise_angular", sensor.noise if sensor.noise is not None else DEFAULT_NOISE[1])
    return [linear if a.startswith("v") else angular for a in sensor.axes]


def simulate(sensor, traj):
    """The simulated point's velocity (finite differences of its track) and
    the simulated body rate, both into the sensor frame."""
    import numpy as np

    velocity = traj.point_velocity(traj.body_point(sensor))
    return np.hstack([traj.to_sensor(sensor, velocity), traj.rate @ traj.mount(sensor)])


KIND = SensorKind(
    name="twist",
    unit="m/s, rad/s",
    measures="its point's velocity and the body rate: M^T (u + w x p), M^T w",
    keys=(POSITION, ROTATION, AXES, NOISE_LINEAR, NOISE_ANGULAR),
    brings=("w", "u"),
    derive=derive,
    rows=ROWS,
    simulate=simulate,
    noise=DEFAULT_NOISE[0],
    row_noise=row_noise,
    example={"sensors": [
        {"type": "twist", "name": "odometry", "position": [0.3, -0.2, 0.1], "rotation": [10, -20, 30]},
        {"type": "twist", "name": "wheels", "position": [0.0, 0.25, -0.1], "axes": ["vx", "wz"]}]},  # fmt: skip
    ros=RosInput("twist", (("vx", "vx"), ("vy", "vy"), ("vz", "vz"), ("wx", "vroll"), ("wy", "vpitch"), ("wz", "vyaw")),
                 role="twist"),
)
