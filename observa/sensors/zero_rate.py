"""Zero-rate pseudo-sensor: the seed page's calibration step.

While the vehicle is held still, a "sensor" asserting ``w = 0`` with tiny
variance pins the rates, so that biased gyroscopes can solve for their
offsets.  It reads the three rates directly.
"""

from __future__ import annotations

from observa.sensors.base import make_template
from observa.sensors.kind import SensorKind
from observa.model.symbols import AXES, Sym, group_states


def derive(centripetal: str, bias: bool):
    s = Sym.get()
    return make_template(s["w"], group_states("w", centripetal), (), AXES)


def simulate(sensor, traj):
    """The pseudo-sensor asserts w = 0 whatever the motion (hence ``--motion still``)."""
    import numpy as np

    return np.zeros_like(traj.rate)


KIND = SensorKind(
    name="zero_rate",
    motion="rate",
    unit="rad/s",
    measures="calibration pseudo-sensor: asserts w = 0",
    needs_rest=True,
    brings=("w",),
    derive=derive,
    simulate=simulate,
    noise=1e-4,
    noun=("zero-rate assertion", "zero-rate assertions"),
    example={"sensors": [{"type": "zero_rate"}, {"type": "gyroscope", "bias": True}]},
    ros_absent="robot_localization has no zero-rate assertion: the IMU's angular velocity at rest says it",
)
