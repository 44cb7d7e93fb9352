"""Barometer (pressure altimeter): the height of its own point, with an
optional bias for the weather.

Like :mod:`observa.sensors.depth`, it reads the vertical world coordinate of
its point, ``p_z + R31 p_x + R32 p_y + R33 p_z``: in the ENU world of an
FLU layout that is the point's height (in an NED layout the same model
reads the down coordinate; the sign changes nothing that is observable, and
the simulator follows the same convention).  The pressure at a fixed
height drifts with the weather, a few hectopascals (tens of metres) over a
day: ``bias = true`` gives that offset a state ``b_<sensor>``, and
``bias_random_walk`` lets it drift.  A biased barometer alone leaves the
height confounded with its bias (only changes of height are seen).
"""

from __future__ import annotations

from observa.model.symbols import Sym, group_states
from observa.sensors.base import add, bias_states, make_template, matvec
from observa.sensors.keys import BIAS, BIAS_RANDOM_WALK, BIAS_SIGMA, POSITION
from observa.sensors.kind import RosInput, SensorKind


def derive(centripetal: str, bias: bool):
    s = Sym.get()
    reading = [s["p_z"] + matvec(s["R"], s["position"])[2]]
    if bias:
        reading = add(reading, s["bias"][:1])  # one bias: the scalar's
    states = group_states("R", centripetal) + group_states("p_z", centripetal) + bias_states(bias)[:1]
    return make_template(reading, states, ("position",), ("",))


def simulate(sensor, traj):
    """The vertical world coordinate of the sensor's simulated point."""
    return traj.point_position(traj.body_point(sensor))[:, 2:3]


KIND = SensorKind(
    name="barometer",
    unit="m",
    measures="height of its point, p_z + (R p)_z (+ bias for the weather when bias = true)",
    keys=(POSITION, BIAS, BIAS_SIGMA, BIAS_RANDOM_WALK),
    brings=("R", "p_z"),
    rows=("",),
    derive=derive,
    simulate=simulate,
    noise=0.1,
    bias_spread=2.0,
    bias_prior=10.0,
    example={"sensors": [
        {"type": "barometer", "name": "baro", "position": [0.3, -0.4, 0.6]},
        {"type": "barometer", "name": "drifting", "position": [-0.2, 0.1, 0.0], "bias": True,
         "bias_random_walk": 0.05}]},  # fmt: skip
    ros=RosInput("pose", (("", "z"),), relative=True),
)
