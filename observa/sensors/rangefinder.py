"""Rangefinder: the distance along its own axis to a flat floor (a sonar or
laser altimeter).

The sensor looks along the x axis of its frame, ``u = R M e_x`` in the
world (``M`` the mounting rotation), from its point ``r + R p``.  The floor
is the horizontal plane at height ``floor`` (layout key, metres, default 0;
a height, so up in either world: ENU for FLU layouts, NED for FRD ones,
where the floor's z coordinate is ``-floor``).  With ``s`` the sign of up in
the world's z (+1 ENU, -1 NED), the point's height over the floor is
``z = s (r + R p)_z - floor`` and the ray climbs by ``c = s u_z`` per metre,
so it meets the floor after

    d = -z / c.

A ray that never meets the floor (pointing level or away from it), or
meets it beyond ``max_range`` (metres, default 50: an altimeter's reach),
has no reading: there ``h`` still gives ``-z / c`` (negative, or infinite
when level), which no real sensor reports, and the simulator gives NaN: no
reading, which the filter skips.  Without the reach a ray turned near level
read thousands of metres, changing by thousands a radian, on which a
standard EKF ran away.  Looking straight down is
``rotation = [0, 90, 0]`` in FLU and ``[0, -90, 0]`` in FRD; the default
(no rotation) looks forward.

Not polynomial in the emission view's feature states (a quotient): the
kind gives ``h`` itself and the emission view leaves it out.  A flat floor
has no features: no rangefinder sees ``p_x``, ``p_y`` or yaw.
"""

from __future__ import annotations

import numpy as np

from observa.model.kinematics import GRAVITY_SIGN, rotation_zyx, rotation_zyx_array
from observa.sensors.keys import POSITION, POSITION_LIMIT, ROTATION, Key, positive
from observa.sensors.kind import SensorKind

FLOOR = Key("floor", "number", "height of the flat floor in the world, metres (up; default 0)",
            default=0.0, limit=POSITION_LIMIT)  # fmt: skip
#: An altimeter's reach: the common sonar and laser parts read to 40-50 m.
MAX_RANGE = 50.0


REACH = Key("max_range", "number", "the farthest it reads, metres (default 50)", default=MAX_RANGE,
            limit=POSITION_LIMIT, check=positive, unit="m")  # fmt: skip


def reading(sensor, layout, x):
    """``-z / c`` at the kinematic states ``x`` (numpy, complex-safe)."""
    up = GRAVITY_SIGN[layout.frame]
    R = rotation_zyx_array(x[9], x[10], x[11])
    point = x[0:3] + R @ np.array(sensor.numeric_position(), float)
    ray = R @ rotation_zyx(*sensor.rotation)[:, 0]
    height = up * point[2] - sensor.option("floor", 0.0)
    return np.array([-height / (up * ray[2])])


def in_reach(sensor, d: np.ndarray) -> np.ndarray:
    """Which distances ``d`` along the ray are readings: the floor ahead of it
    (``d > 0``) and within its reach (``d <= max_range``)."""
    return (d > 0) & (d <= sensor.option("max_range", MAX_RANGE))


def valid(sensor, layout, x) -> np.ndarray:
    """The ray meets the floor within its reach."""
    return in_reach(sensor, np.real(reading(sensor, layout, x)))


def simulate(sensor, traj):
    """Height of the simulated point over the floor, over the ray's climb
    (world up seen in the sensor frame); NaN where the ray misses the floor
    or meets it beyond its reach."""
    up = GRAVITY_SIGN[traj.frame]
    height = up * traj.point_position(traj.body_point(sensor))[:, 2] - sensor.option("floor", 0.0)
    climb = traj.to_sensor(sensor, np.broadcast_to([0.0, 0.0, float(up)], traj.rate.shape))[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        d = -height / climb
    return np.where(in_reach(sensor, d), d, np.nan)[:, None]


KIND = SensorKind(
    name="rangefinder",
    motion="pose",
    unit="m",
    measures="distance along its x axis to a flat floor at a known height",
    keys=(POSITION, ROTATION, FLOOR, REACH),
    reading=reading,
    rows=("",),
    simulate=simulate,
    valid=valid,
    noise=0.02,
    # rays that look down at the floor of an ENU world (the FLU frame) along the suite's motions
    example={"frame": "FLU", "sensors": [
        {"type": "rangefinder", "name": "down", "position": [0.3, -0.2, 0.1], "rotation": [0, 90, 0], "floor": -6.0},
        {"type": "rangefinder", "name": "slant", "position": [-0.2, 0.1, 0.0], "rotation": [10, 90, 40],
         "floor": -6.0},
        {"type": "accelerometer", "position": [0.1, 0.0, 0.0]}]},  # fmt: skip
    ros_absent="robot_localization fuses states, not a distance to the floor: publish it as a pose's z",
)
