"""Magnetometer: the world magnetic field seen in its own frame.

``reading = M^T R^T m`` with ``m`` the field in the world frame (layout key
``field``, tesla; default 20 uT north and 45 uT down).  Linear in the nine
entries of ``R``; position does not enter (a uniform field).

With ``bias = true`` each measured axis carries a constant offset state
``b_<sensor>_<axis>``, tesla: the hard-iron field of the vehicle's own
magnets and currents, which turns with the body and so adds to the reading
in the sensor frame.  (Soft iron, a distortion of the field's direction,
is not modelled.)
"""

from __future__ import annotations

from observa.sensors.base import add, bias_states, make_template, matvec, transpose
from observa.sensors.keys import AXES as AXES_KEY, BIAS, BIAS_RANDOM_WALK, BIAS_SIGMA, ROTATION, Key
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
    if bias:
        reading = add(reading, s["bias"])
    states = group_states("R", centripetal) + bias_states(bias)
    return make_template(reading, states, ("rotation", "field"), AXES)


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
    motion="attitude",
    unit="T",
    measures="Earth field in the body frame, R^T m (+ hard-iron bias when bias = true)",
    keys=(FIELD, ROTATION, AXES_KEY, BIAS, BIAS_SIGMA, BIAS_RANDOM_WALK),
    brings=("R",),
    derive=derive,
    simulate=simulate,
    noise=2e-7,
    bias_spread=5e-6,  # hard iron: a few microtesla
    bias_prior=2e-5,
    bias_drift=1e-8,  # hard iron moves with temperature: ~0.6 µT in an hour, not teslas
    geometry=geometry,
    example={"sensors": [
        {"type": "magnetometer", "name": "mag", "field": [1.5e-5, 2.0e-5, -4.0e-5], "rotation": [30, -20, 135]},
        {"type": "magnetometer", "name": "hard_iron", "rotation": [20, -35, 110], "bias": True},
        {"type": "magnetometer", "name": "mast", "axes": ["y", "z"], "bias": True}]},  # fmt: skip
    ros_absent="robot_localization takes no magnetic field: a heading reaches it as an AHRS's yaw (an orientation)",
)
