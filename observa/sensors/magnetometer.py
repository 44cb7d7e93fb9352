"""Magnetometer: the world magnetic field seen in its own frame.

``reading = M^T R^T m`` with ``m`` the field in the world frame (layout key
``field``, tesla; default 20 uT north and 45 uT down).  Linear in the nine
entries of ``R``; position does not enter (a uniform field).
"""

from __future__ import annotations

from observa.sensors.base import make_template, matvec, transpose
from observa.sensors.keys import AXES as AXES_KEY, ROTATION, Key
from observa.sensors.kind import SensorKind
from observa.model.symbols import AXES, Sym, group_states

#: Earth's field in the world frame by layout frame (about 20 uT north, 45 uT down).
DEFAULT_FIELD = {"FLU": (0.0, 2.0e-5, -4.5e-5), "FRD": (2.0e-5, 0.0, 4.5e-5)}

FIELD = Key("field", "triple", "the world magnetic field, tesla (default 20 uT north, 45 uT down)",
            default=DEFAULT_FIELD.get, limit=(1e2, "T"),
            check=lambda f: "the field cannot be zero" if not any(f) else None)  # fmt: skip


def derive(centripetal: str, bias: bool):
    s = Sym.get()
    reading = matvec(transpose(s["rotation"]), matvec(transpose(s["R"]), s["field"]))
    return make_template(reading, group_states("R", centripetal), ("rotation", "field"), AXES)


def simulate(sensor, traj):
    """The world field seen through the simulated attitude, into the sensor frame."""
    import numpy as np

    return traj.to_sensor(sensor, np.broadcast_to(np.asarray(sensor.field, float), traj.rate.shape))


def geometry(sensors) -> list:
    """A vertical field is parallel to gravity: it adds no heading."""
    import numpy as np

    found = []
    for s in sensors:
        f = np.array(s.field)
        if np.linalg.norm(np.cross(f, [0, 0, 1])) <= 1e-9 * np.linalg.norm(f):
            found.append(f"{s.name}'s field is vertical: parallel to gravity, it adds no heading")
    return found


KIND = SensorKind(
    name="magnetometer",
    unit="T",
    measures="Earth field in the body frame, R^T m",
    keys=(FIELD, ROTATION, AXES_KEY),
    brings=("R",),
    derive=derive,
    simulate=simulate,
    noise=2e-7,
    geometry=geometry,
)
