"""Gyroscope: the body's angular rate in its own frame, plus an optional bias.

The rate is the same at every point of a rigid body, so the position does
not enter: ``reading = M^T w (+ b)``.  With ``bias = true`` each measured axis
carries a constant offset state ``b_<sensor>_<axis>``; the seed page shows
that any number of biased gyroscopes stays three equations short.
"""

from __future__ import annotations

from observa.sensors.base import add, bias_states, make_template, matvec, transpose
from observa.sensors.keys import AXES as AXES_KEY, BIAS, BIAS_RANDOM_WALK, BIAS_SIGMA, ROTATION
from observa.sensors.kind import RosInput, SensorKind
from observa.model.symbols import AXES, Sym, group_states


def derive(centripetal: str, bias: bool):
    s = Sym.get()
    reading = matvec(transpose(s["rotation"]), s["w"])
    if bias:
        reading = add(reading, s["bias"])
    states = group_states("w", centripetal) + bias_states(bias)
    return make_template(reading, states, ("rotation",), AXES)


def simulate(sensor, traj):
    """The body rate from R^T dR/dt of the simulated attitude, into the sensor frame."""
    return traj.rate @ traj.mount(sensor)


KIND = SensorKind(
    name="gyroscope",
    motion="rate",
    unit="rad/s",
    measures="angular rate w (+ bias when bias = true)",
    keys=(ROTATION, AXES_KEY, BIAS, BIAS_SIGMA, BIAS_RANDOM_WALK),
    brings=("w",),
    derive=derive,
    simulate=simulate,
    noise=1e-3,
    bias_spread=0.01,
    example={"sensors": [
        {"type": "gyroscope", "name": "gyro", "rotation": [30, -20, 135], "bias": True},
        {"type": "gyroscope", "name": "pair", "rotation": [-75, 40, 10], "axes": ["y", "z"]}]},  # fmt: skip
    ros=RosInput("imu", (("x", "vroll"), ("y", "vpitch"), ("z", "vyaw")), role="rates"),
    kalibr="gyroscope",
)
