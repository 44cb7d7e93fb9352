"""GNSS receiver: the world position of its antenna.

The antenna sits at the body point ``p_i`` (``position``, the lever arm),
so the fix is ``p + R p_i``: linear in the world position (``p_x p_y``, the
emission group ``p_xy``, and ``p_z``) and in the entries of ``R``, with the
lever arm as coefficients.  The readings are world axes (east, north, up in
an ENU world), so there is no mounting rotation; ``axes`` keeps some of
them (``["x", "y"]`` for a horizontal fix alone).

Horizontal and vertical errors differ (the satellites are all above):
``noise_horizontal`` (x and y) and ``noise_vertical`` (z), metres, or
``noise`` for both.  The defaults are a standalone receiver's; an RTK fix
is about 0.02 m and 0.04 m.

One antenna away from the origin fixes where that point is; two antennas
fix the direction of the line between them too (yaw and pitch for a line
along the body x axis), but not a turn about that line (roll); three not
on one line fix the whole attitude.
"""

from __future__ import annotations

from observa.model.symbols import AXES, Sym, group_states
from observa.sensors.base import add, make_template, matvec
from observa.sensors.keys import AXES as AXES_KEY, POSITION, Key, non_negative
from observa.sensors.kind import RosInput, SensorKind



NOISE_HORIZONTAL = Key("noise_horizontal", "number", "σ of the x and y readings, metres (default: noise, else 1.5)",
                       check=non_negative, unit="m")  # fmt: skip
NOISE_VERTICAL = Key("noise_vertical", "number", "σ of the z reading, metres (default: noise, else 3)",
                     check=non_negative, unit="m")  # fmt: skip
#: A standalone receiver's σ (metres): horizontal, vertical.
DEFAULT_NOISE = (1.5, 3.0)


def derive(centripetal: str, bias: bool):
    s = Sym.get()
    reading = add(s["p"], matvec(s["R"], s["position"]))
    states = group_states("R", centripetal) + group_states("p_xy", centripetal) + group_states("p_z", centripetal)
    return make_template(reading, states, ("position",), AXES)


def row_noise(sensor) -> list:
    """σ of each kept axis: ``noise_horizontal`` for x and y,
    ``noise_vertical`` for z, each falling back on ``noise``, then the default."""
    horizontal = sensor.option("noise_horizontal", sensor.noise if sensor.noise is not None else DEFAULT_NOISE[0])
    vertical = sensor.option("noise_vertical", sensor.noise if sensor.noise is not None else DEFAULT_NOISE[1])
    return [vertical if a == "z" else horizontal for a in sensor.axes]


def simulate(sensor, traj):
    """The world position of the simulated antenna point."""
    return traj.point_position(traj.body_point(sensor))


def geometry(sensors) -> list:
    """Antennas at the body origin fix its position and nothing of the attitude."""
    return [f"{s.name} sits at the body origin: its fix carries no attitude"
            for s in sensors if all(isinstance(c, float) and abs(c) <= 1e-12 for c in s.position)]


KIND = SensorKind(
    name="gnss",
    unit="m",
    measures="world position of its antenna: p + R p_i (lever arm from position)",
    keys=(POSITION, AXES_KEY, NOISE_HORIZONTAL, NOISE_VERTICAL),
    brings=("R", "p_xy", "p_z"),
    derive=derive,
    row_noise=row_noise,
    simulate=simulate,
    noise=DEFAULT_NOISE[0],
    geometry=geometry,
    noun=("GNSS antenna", "GNSS antennas"),
    example={"sensors": [{"type": "gnss", "name": "bow", "position": [0.8, -0.3, 0.5]},
                         {"type": "gnss", "name": "stern", "position": [-0.5, 0.2, 0.1], "axes": ["z", "x"]}]},  # fmt: skip
    ros=RosInput("odom", (("x", "x"), ("y", "y"), ("z", "z")), role="position"),
)
