"""Range: the distance from the sensor's point to a beacon at a known world
position (acoustic ranging to a transponder, UWB to an anchor).

The point ``p`` of the body is at ``r + R p`` in the world, so the sensor
reads ``|r + R p - b|`` with ``b`` the layout's ``beacon`` (metres, world
frame: ENU for FLU layouts, NED for FRD ones).  Not polynomial in the
emission view's feature states (a square root), so the kind gives ``h``
itself: the emission view names it and leaves it out.

Ranges to four non-coplanar beacons from the body origin fix the position
and nothing of the attitude; from a point off the origin they fix where
that point is, so one rotation about the line from the origin to the point
stays free.
"""

from __future__ import annotations

import numpy as np

from observa.model.kinematics import rotation_zyx_array
from observa.sensors.keys import POSITION, POSITION_LIMIT, Key
from observa.sensors.kind import SensorKind

BEACON = Key("beacon", "triple", "the beacon's world position, metres", required=True, limit=POSITION_LIMIT)


def reading(sensor, layout, x):
    """``|r + R p - b|`` at the kinematic states ``x`` (numpy, complex-safe)."""
    R = rotation_zyx_array(x[9], x[10], x[11])
    d = x[0:3] + R @ np.array(sensor.numeric_position(), float) - np.array(sensor.option("beacon"), float)
    return np.array([np.sqrt(d @ d)])  # d @ d, not a norm: complex steps need the analytic square


def simulate(sensor, traj):
    """The distance from the simulated point's track to the beacon."""
    d = traj.point_position(traj.body_point(sensor)) - np.array(sensor.option("beacon"), float)
    return np.linalg.norm(d, axis=1)[:, None]


def anchors(sensor) -> list:
    """Its beacon: the point the turns that keep its range pivot on."""
    return [(f"{sensor.name}'s beacon", tuple(sensor.option("beacon")))]


KIND = SensorKind(
    name="range",
    anchors=anchors,
    unit="m",
    measures="distance from its point to a beacon at a known world position",
    keys=(POSITION, BEACON),
    reading=reading,
    rows=("",),
    simulate=simulate,
    noise=0.05,
    noun=("range sensor", "range sensors"),
    example={"sensors": [
        {"type": "range", "name": "r0", "position": [0.3, -0.2, 0.1], "beacon": [10.0, 0.0, -2.0]},
        {"type": "range", "name": "r1", "position": [-0.4, 0.1, 0.2], "beacon": [1.0, -2.0, -30.0]},
        {"type": "accelerometer", "position": [0.1, 0.0, 0.0]}]},  # fmt: skip
    ros_absent="robot_localization fuses states, not ranges to beacons: a localiser must turn them into a pose",
)
