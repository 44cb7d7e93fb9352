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

A Janus instrument reports along its beams (four beams at the Janus angle
from its axis); each beam is one reading of this model along the beam
direction, so such an instrument is written as one single-axis ``dvl`` per
beam at the same point, ``axes = ["x"]`` and ``rotation`` turning x onto
the beam.  (A ``beams`` key would need a kind whose number of rows depends
on its keys in the emission view, which the emission blocks do not have.)
"""

from __future__ import annotations

from observa.model.symbols import AXES, Sym, group_states
from observa.sensors.base import add, cross, make_template, matvec, transpose
from observa.sensors.keys import AXES as AXES_KEY, POSITION, ROTATION
from observa.sensors.kind import SensorKind


def derive(centripetal: str, bias: bool):
    s = Sym.get()
    point_velocity = add(s["u"], cross(s["w"], s["position"]))  # body axes
    reading = matvec(transpose(s["rotation"]), point_velocity)
    states = group_states("w", centripetal) + group_states("u", centripetal)
    return make_template(reading, states, ("position", "rotation"), AXES)


def simulate(sensor, traj):
    """The first difference of the point's simulated world position, into the sensor frame."""
    import numpy as np

    from observa.filter.simulate import derivative

    p = traj.body_point(sensor)
    track = traj.positions + np.einsum("ktij,j->kti", traj.attitudes, p)  # (9, T, 3): t + k h, k = -4..4
    velocity = derivative(lambda k: track[int(round(k))], 4.0, h=1.0) / traj.h  # the same 9-point stencil
    return traj.to_sensor(sensor, velocity)


KIND = SensorKind(
    name="dvl",
    unit="m/s",
    measures="velocity over ground of its point, sensor frame: R^T v + w x p",
    keys=(POSITION, ROTATION, AXES_KEY),
    brings=("w", "u"),
    derive=derive,
    simulate=simulate,
    noise=0.01,
)
