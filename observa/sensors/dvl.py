"""Doppler velocity log: the velocity over ground of its own point, in its own frame.

The point ``p`` of the body moves at ``v + R (w x p)`` in the world (the body
is rigid), which is ``R^T v + w x p`` in body axes; the instrument reads it
turned into its frame by the mounting rotation ``M``:
``reading = M^T (u + w x p)`` with ``u = R^T v`` the body-frame velocity of
the origin (the emission state group ``u``, states ``u_x u_y u_z``).  Linear
in ``u`` and ``w`` with the position and mounting as coefficients.

``axes`` keeps a partial instrument's axes.  A single axis along the
direction of travel at a wheel's contact point (``axes = ["x"]``, position
at the contact patch) is a wheel odometer: the ground speed of that point,
which is zero sideways and up for a wheel that neither slips nor skids.

A Janus instrument reports along its beams: ``beams = { count = 4, janus
= 30 }`` puts ``count`` beams at the Janus angle from the instrument's +z
axis, at azimuths 45°, 135°, ... about it (the usual "X" pattern; z is the
axis the instrument looks along: down when mounted so).  Each beam is one
reading of this model along its direction, so the layout reader replaces
the sensor by one single-axis ``dvl`` per beam at the same point, named
``<name>_b1`` ... (``axes = ["x"]``, the mounting turning x onto the beam).
"""

from __future__ import annotations

from observa.model.symbols import AXES, Sym, group_states
from observa.sensors.base import add, cross, make_template, matvec, transpose
from observa.sensors.keys import AXES as AXES_KEY, POSITION, ROTATION, Key
from observa.sensors.kind import RosInput, SensorKind


def _check_beams(beams) -> str | None:
    b = dict(beams)
    if b["count"] != int(b["count"]) or not 3 <= b["count"] <= 8:
        return f"count must be a whole number from 3 to 8, got {b['count']:g}"
    if not 0 < b["janus"] < 90:
        return f"janus is the beams' angle from the instrument's axis, between 0 and 90 degrees, got {b['janus']:g}"
    return None


BEAMS = Key("beams", "table", "readings along count beams at the Janus angle (degrees) from the instrument's +z",
            check=_check_beams, fields=(("count", "number", "beams"), ("janus", "number", "degrees")))  # fmt: skip


def expand(sensor) -> tuple:
    """A Janus DVL as one single-axis DVL per beam (the mounting turning x onto the beam)."""
    import math
    from dataclasses import replace

    import numpy as np

    from observa.model.kinematics import rotation_zyx, zyx_from_matrix

    beams = sensor.option("beams")
    if beams is None:
        return (sensor,)
    if sensor.axes != ("x", "y", "z"):
        raise ValueError("beams replace axes: give one or the other")
    b = dict(beams)
    count, janus = int(b["count"]), math.radians(b["janus"])
    mount = rotation_zyx(*sensor.rotation)
    options = tuple((k, v) for k, v in sensor.options if k != "beams")
    parts = []
    for k in range(count):
        azimuth = math.radians(45.0) + 2 * math.pi * k / count
        beam = np.array([math.sin(janus) * math.cos(azimuth), math.sin(janus) * math.sin(azimuth), math.cos(janus)])
        yaw, pitch = math.atan2(beam[1], beam[0]), -math.asin(max(-1.0, min(1.0, beam[2])))
        onto = rotation_zyx(0.0, math.degrees(pitch), math.degrees(yaw))  # sensor x onto the beam
        roll_, pitch_, yaw_ = zyx_from_matrix(mount @ onto)
        parts.append(replace(sensor, name=f"{sensor.name}_b{k + 1}", rotation=(roll_, pitch_, yaw_), axes=("x",),
                             options=options))  # fmt: skip
    return tuple(parts)


def derive(centripetal: str, bias: bool):
    s = Sym.get()
    point_velocity = add(s["u"], cross(s["w"], s["position"]))  # body axes
    reading = matvec(transpose(s["rotation"]), point_velocity)
    states = group_states("w", centripetal) + group_states("u", centripetal)
    return make_template(reading, states, ("position", "rotation"), AXES)


def simulate(sensor, traj):
    """The simulated point's world velocity (finite differences of its track), into the sensor frame."""
    return traj.to_sensor(sensor, traj.point_velocity(traj.body_point(sensor)))


KIND = SensorKind(
    name="dvl",
    motion="velocity",
    unit="m/s",
    measures="velocity over ground of its point, sensor frame: R^T v + w x p",
    keys=(POSITION, ROTATION, AXES_KEY, BEAMS),
    brings=("w", "u"),
    derive=derive,
    simulate=simulate,
    noise=0.01,
    expand=expand,
    # three-axis at turned mountings, kept axes (an odometer's one), and a Janus instrument's beams
    noun=("DVL", "DVLs"),
    example={"sensors": [
        {"type": "dvl", "name": "dvl", "position": [0.4, -0.25, -0.3], "rotation": [30, -20, 135]},
        {"type": "dvl", "name": "wheel", "position": [0.3, 0.25, -0.2], "axes": ["x"]},
        {"type": "dvl", "name": "pair", "position": [-0.1, 0.0, -0.4], "rotation": [0, 90, 0], "axes": ["x", "z"]},
        {"type": "dvl", "name": "janus", "position": [0.3, 0.05, 0.2], "rotation": [180, 0, 10],
         "beams": {"count": 4, "janus": 30}}]},  # fmt: skip
    ros=RosInput("twist", (("x", "vx"), ("y", "vy"), ("z", "vz"))),
)
