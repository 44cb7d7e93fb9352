"""Depth sensor: the vertical world coordinate of its own point.

The point ``p`` of the body is at ``r + R p`` in the world, so the sensor
reads ``p_z + R31 p_x + R32 p_y + R33 p_z``: the seed page's row
``[p_x p_y p_z 1] [R31 R32 R33 z]^T``.  (In NED this is depth; in ENU it is
height, the negative of depth: the sign does not change what is observable.)
"""

from __future__ import annotations

from observa.sensors.base import make_template, matvec
from observa.sensors.keys import POSITION
from observa.sensors.kind import RosInput, SensorKind
from observa.model.symbols import Sym, group_states


def derive(centripetal: str, bias: bool):
    s = Sym.get()
    world_point = matvec(s["R"], s["position"])
    reading = [s["p_z"] + world_point[2]]
    states = group_states("R", centripetal) + group_states("p_z", centripetal)
    return make_template(reading, states, ("position",), ("",))


def simulate(sensor, traj):
    """The vertical world coordinate of the sensor's simulated point."""
    return traj.point_position(traj.body_point(sensor))[:, 2:3]


def count_note(count: int) -> str | None:
    """Three depth sensors leave a second attitude with the same readings."""
    if count >= 3:
        return ("three depth sensors leave a mirror attitude (reflected in their plane) that a fourth, "
                "off that plane, removes")
    return None


KIND = SensorKind(
    name="depth",
    unit="m",
    measures="vertical world position of its point, p_z + (R p)_z",
    keys=(POSITION,),
    brings=("R", "p_z"),
    rows=("",),
    derive=derive,
    simulate=simulate,
    count_note=count_note,
    noise=5e-3,
    noun=("depth sensor", "depth sensors"),
    example={"sensors": [{"type": "depth", "name": "d1", "position": [-0.5, 0.12, -0.3]},
                         {"type": "depth", "name": "d2", "position": [0.4, -0.2, 0.1]}]},  # fmt: skip
    ros=RosInput("pose", (("", "z"),)),
)
