"""Magnetometer: the world magnetic field seen in its own frame.

``reading = M^T R^T m`` with ``m`` the field in the world frame (layout key
``field``, tesla; default 20 uT north and 45 uT down).  Linear in the nine
entries of ``R``; position does not enter (a uniform field).
"""

from __future__ import annotations

from observa.sensors.base import SensorKind, make_template, matvec, transpose
from observa.model.symbols import AXES, Sym, group_states


def derive(centripetal: str, bias: bool):
    s = Sym.get()
    reading = matvec(transpose(s["rotation"]), matvec(transpose(s["R"]), s["field"]))
    return make_template(reading, group_states("R", centripetal), ("rotation", "field"), AXES)


def simulate(sensor, traj):
    """The world field seen through the simulated attitude, into the sensor frame."""
    import numpy as np

    return traj.to_sensor(sensor, np.broadcast_to(np.asarray(sensor.field, float), traj.rate.shape))


KIND = SensorKind(
    name="magnetometer",
    measures="Earth field in the body frame, R^T m",
    keys=("field", "rotation", "axes"),
    position_required=False,
    brings=("R",),
    derive=derive,
    simulate=simulate,
    noise=2e-7,
)
