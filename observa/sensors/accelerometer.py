"""Accelerometer: specific force at its point, in its own frame.

For a rigid body with origin acceleration ``a`` (body frame), angular rate
``w`` and angular acceleration ``alpha`` (both body frame), the point ``p``
accelerates by ``a + alpha x p + w x (w x p)`` (Euler and centripetal terms;
the Coriolis term vanishes because ``p`` is fixed in the body).  The sensor
feels that minus gravity: ``- R^T g_world = s g R^T e_z``, with ``s = +1`` in
ENU (FLU bodies) and ``-1`` in NED (FRD bodies).  The sensor frame is turned
by its mounting rotation ``M``: ``reading = M^T (...)``.

``gravity_removed = true``: a driver (or robot_localization's
``imuN_remove_gravitational_acceleration``) has subtracted gravity with an
attitude estimate of its own, so the reading is the point's acceleration
alone and tells nothing of tilt: the gravity parameter of its block is 0.
"""

from __future__ import annotations

from observa.sensors.base import (
    add,
    bias_states,
    cross,
    make_template,
    matvec,
    rate_products_to_features,
    scale,
    transpose,
)
from observa.model.symbols import AXES, Sym, group_states
from observa.sensors.kind import RosInput, SensorKind
from observa.sensors.keys import AXES as AXES_KEY, BIAS, BIAS_RANDOM_WALK, BIAS_SIGMA, POSITION, ROTATION, Key


def derive(centripetal: str, bias: bool):
    s = Sym.get()
    p, M, G = s["position"], s["rotation"], s["gravity"]
    a, alpha, w, R = s["a"], s["alpha"], s["w"], s["R"]
    gravity_term = scale(G, matvec(transpose(R), [0, 0, 1]))  # s g R^T e_z
    specific_force = add(a, cross(alpha, p), cross(w, cross(w, p)), gravity_term)
    reading = rate_products_to_features(matvec(transpose(M), specific_force), centripetal)
    if bias:
        reading = add(reading, s["bias"])
    states = (
        group_states("a", centripetal)
        + group_states("alpha", centripetal)
        + group_states("products", centripetal)
        + group_states("R", centripetal)
        + bias_states(bias)
    )
    return make_template(reading, states, ("position", "rotation", "gravity"), AXES)


GRAVITY_REMOVED = Key("gravity_removed", "boolean", "gravity already subtracted (with another attitude "
                      "estimate): the point's acceleration alone, nothing of tilt")  # fmt: skip


def simulate(sensor, traj):
    """Specific force at the sensor's point: the second difference of the
    point's world position, minus gravity (unless removed), into the sensor frame."""
    felt = traj.point_acceleration(traj.body_point(sensor))
    if not sensor.option("gravity_removed"):
        felt = felt - traj.gravity
    return traj.to_sensor(sensor, felt)


def geometry(sensors) -> list:
    """An accelerometer at the body origin feels neither alpha x p nor w x (w x p)."""
    return [f"{s.name} sits at the body origin: it feels neither α×p nor ω×(ω×p)"
            for s in sensors if all(isinstance(c, float) and abs(c) <= 1e-12 for c in s.position)]


KIND = SensorKind(
    name="accelerometer",
    motion="acceleration",
    unit="m/s²",
    measures="specific force at its point: a + alpha x p + w x (w x p) + gravity term",
    keys=(POSITION, ROTATION, AXES_KEY, BIAS, BIAS_SIGMA, BIAS_RANDOM_WALK, GRAVITY_REMOVED),
    brings=("a", "alpha", "products", "R"),
    derive=derive,
    simulate=simulate,
    noise=0.02,
    bias_spread=0.05,
    bias_prior=0.2,
    geometry=geometry,
    # a mounting rotation of each kind of turn, and a biased one keeping two axes
    example={"sensors": [
        {"type": "accelerometer", "name": "acc0", "position": [0.45, -0.2, 0.13]},
        {"type": "accelerometer", "name": "acc1", "position": [-0.3, 0.25, 0.05], "rotation": [0, 0, 90]},
        {"type": "accelerometer", "name": "acc2", "position": [0.1, 0.4, -0.2], "rotation": [30, -20, 135]},
        {"type": "accelerometer", "name": "acc3", "position": [0.2, -0.1, 0.3], "rotation": [-75, 40, 10],
         "axes": ["x", "z"], "bias": True}]},  # fmt: skip
    ros=RosInput("imu", (("x", "ax"), ("y", "ay"), ("z", "az")), role="acceleration",
                 options=(("gravity_removed", True),)),
    kalibr="accelerometer",
)
