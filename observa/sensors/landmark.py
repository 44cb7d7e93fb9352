"""Landmark camera: bearings to known world points, as normalised image
coordinates.

The camera sits at its point ``r + R p`` and looks along the **+x axis of
its own frame** (turned by the mounting rotation ``M``, so by default it
looks forward; this is observa's x-forward convention, not the z-forward
one of OpenCV).  A landmark ``l`` (layout key ``landmarks``, world metres:
ENU for FLU layouts, NED for FRD ones) is at

    c = M^T R^T (l - (r + R p))

in the camera frame, and the camera reads ``u = c_y / c_x``,
``v = c_z / c_x``: two rows per landmark, ``u0 v0 u1 v1 ...`` in the
order of the list (the tangents of the bearing, dimensionless; at a focal
length of f pixels, one pixel is 1/f).

A camera sees a landmark only inside its field of view, a cone of full
angle ``field_of_view`` (degrees, default 120: a wide lens) about its +x
axis; one outside it, behind the camera above all, is not seen.  The
layout may still place one there at the default state (the operating point
moves the body anyway), and the model then reads it all the same (behind
the camera, the point reflected through the camera centre, ``-c``, which
has the same ratios), while ``valid`` says there is no reading and the
simulator gives none (NaN): a filter takes the landmark when it comes into
view.  Without the cone a random mounting turned landmarks 90 degrees off
axis into tangents of 10^3, readings no lens gives, on which a standard
EKF ran away.  Not polynomial in the emission view's feature states (quotients):
the kind gives ``h`` itself and the emission view leaves it out.

Three known points fix the camera's position and attitude locally, but not
globally: perspective-three-point has up to four solutions, and
``observa rank --view local --ambiguities`` finds the others.
"""

from __future__ import annotations

import numpy as np

from observa.model.kinematics import rotation_zyx, rotation_zyx_array
from observa.sensors.keys import POSITION, POSITION_LIMIT, ROTATION, Key
from observa.sensors.kind import SensorKind

LANDMARKS = Key("landmarks", "points", "the known world points it sees, [[x, y, z], ...], metres",
                required=True, limit=POSITION_LIMIT)  # fmt: skip
#: A wide lens's: 60 degrees either side of the camera's axis.
FIELD_OF_VIEW = 120.0


def _field(value) -> str | None:
    return None if 0 < value < 180 else f"must be above 0 and below 180 degrees, got {value:g}"


FOV = Key("field_of_view", "number", "the cone it sees, full angle about its +x axis, degrees (default 120)",
          default=FIELD_OF_VIEW, check=_field)  # fmt: skip


def rows_for(options: dict) -> tuple:
    """``u0 v0 u1 v1 ...``: two rows per landmark."""
    return tuple(f"{c}{i}" for i in range(len(options.get("landmarks") or ())) for c in "uv")


def in_camera(sensor, x) -> np.ndarray:
    """Each landmark's offset ``c`` from the camera, in the camera frame (rows),
    at the kinematic states ``x`` (numpy, complex-safe)."""
    R = rotation_zyx_array(x[9], x[10], x[11])
    camera = x[0:3] + R @ np.array(sensor.numeric_position(), float)
    return (np.array(sensor.option("landmarks"), float) - camera) @ R @ rotation_zyx(*sensor.rotation)  # rows: c^T


def reading(sensor, layout, x):
    """``(c_y / c_x, c_z / c_x)`` per landmark at the kinematic states ``x``
    (numpy, complex-safe)."""
    c = in_camera(sensor, x)
    return (c[:, 1:3] / c[:, 0:1]).ravel()


def in_view(sensor, c) -> np.ndarray:
    """Which camera-frame offsets ``c`` (rows) lie inside the field of view."""
    half = np.radians(sensor.option("field_of_view", FIELD_OF_VIEW)) / 2
    return c[..., 0] > np.cos(half) * np.linalg.norm(c, axis=-1)


def valid(sensor, layout, x) -> np.ndarray:
    """Each landmark's two readings exist where it is inside the field of view."""
    return np.repeat(in_view(sensor, in_camera(sensor, np.real(x))), 2)


def simulate(sensor, traj):
    """Each landmark's offset from the simulated camera point, into the
    camera frame, divided by its depth along the camera's axis; NaN (no
    reading, which the filter skips) for a landmark outside the field of
    view, as a real camera sees none there."""
    camera = traj.point_position(traj.body_point(sensor))
    out = []
    for landmark in sensor.option("landmarks"):
        c = traj.to_sensor(sensor, np.asarray(landmark, float) - camera)
        depth = np.where(in_view(sensor, c), c[:, 0], np.nan)
        out += [c[:, 1] / depth, c[:, 2] / depth]
    return np.stack(out, axis=1)


def anchors(sensor) -> list:
    """Its landmarks: the points the turns that keep its bearings pivot on."""
    return [(f"{sensor.name}'s landmark {i}", tuple(p)) for i, p in enumerate(sensor.option("landmarks"))]


KIND = SensorKind(
    name="landmark",
    motion="pose",
    anchors=anchors,
    unit="1",
    measures="camera bearings to known world points (normalised image coordinates)",
    keys=(POSITION, ROTATION, LANDMARKS, FOV),
    reading=reading,
    rows=("u", "v"),
    rows_for=rows_for,
    simulate=simulate,
    valid=valid,
    noise=2e-3,
    noun=("landmark camera", "landmark cameras"),
    example={"sensors": [
        {"type": "landmark", "name": "cam", "position": [0.2, 0.1, -0.1], "rotation": [3, 4, 5],
         "landmarks": [[8.0, 1.0, 0.0], [9.0, -2.0, 1.0], [7.0, 0.0, -2.0]]},
        {"type": "accelerometer", "position": [0.1, 0.0, 0.0]}]},  # fmt: skip
    ros_absent="robot_localization fuses states, not bearings: a localiser must turn them into a pose",
)
