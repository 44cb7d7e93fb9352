"""The DVL: the velocity over ground of its own point, in its own frame."""

from __future__ import annotations

import numpy as np

from observa.analysis.views import analyze
from observa.filter.simulate import Motion, record
from observa.model.physical import PhysicalModel

from helpers import layout


def model_against_simulator(*sensors):
    """Largest difference between the model's readings at the simulated truth
    and the simulator's own (finite differences of point positions), along a
    tumbling trajectory, relative to the largest reading."""
    lay = layout(*sensors)
    rec = record(lay, Motion.named("tumble", 2), 3.0, 20.0, seed=2)
    model = PhysicalModel.of(lay)
    predicted = np.array([model.h(x) for x in rec.truth])
    return np.abs(predicted - rec.readings).max() / np.abs(rec.readings).max()


def test_the_reading_is_the_points_velocity():
    # turning about z at 1 rad/s, standing still: a point 1 m ahead moves 1 m/s to the left (+y)
    lay = layout({"type": "dvl", "position": [1.0, 0.0, 0.0]})
    model = PhysicalModel.of(lay)
    x = np.zeros(18)
    x[14] = 1.0  # w_z
    np.testing.assert_allclose(model.h(x), [0.0, 1.0, 0.0], atol=1e-15)


def test_horizontal_velocity_observable_and_horizontal_position_never():
    """A DVL with a biased gyroscope, a depth sensor and a magnetometer: dead
    reckoning.  Every velocity is seen at any motion; where the vehicle is
    horizontally is never, whatever it does (the whole path moved sideways
    reads the same)."""
    lay = layout({"type": "dvl", "position": [0.3, 0.1, -0.2]}, {"type": "gyroscope", "bias": True},
                 {"type": "depth", "position": [0.0, 0.0, 0.0]}, {"type": "magnetometer"})  # fmt: skip
    r = analyze(lay, "dynamic")
    assert r.tier["v_x"] == r.tier["v_y"] == "any_motion"
    assert r.tier["p_x"] == r.tier["p_y"] == "never"
    assert {"v_x", "v_y", "v_z", "p_z", "yaw", "b_gyroscope1_z"} <= set(r.observable)
    assert {"name": "moving the whole path horizontally", "states": ["p_x", "p_y"]} in r.symmetries
    # at one instant the DVL's u = R^T v needs the attitude: the velocity is confounded with it
    local = analyze(lay, "local")
    assert "v_x" not in local.observable and {"p_x", "p_y"} <= set(local.unseen)


def test_the_emission_view_brings_body_velocity():
    r = analyze(layout({"type": "dvl", "position": [0.0, 0.0, 0.0]}), "emission")
    assert r.states == ("w_x", "w_y", "w_z", "u_x", "u_y", "u_z")
    assert set(r.observable) == {"u_x", "u_y", "u_z"} and set(r.unseen) == {"w_x", "w_y", "w_z"}


def test_janus_beams_as_single_axis_dvls_see_what_a_three_axis_dvl_sees():
    """Four beams 30 degrees from the instrument's down axis, each a
    single-axis DVL with x along its beam (the documented way to write a
    beam-reporting instrument), span the same velocity as three axes."""
    point = [0.2, 0.0, -0.3]
    beams = [{"type": "dvl", "name": f"beam{k}", "position": point, "axes": ["x"],
              "rotation": [0, 60, 90 * k]} for k in range(4)]  # fmt: skip
    three = analyze(layout({"type": "dvl", "position": point}, {"type": "gyroscope"}), "local")
    four = analyze(layout(*beams, {"type": "gyroscope"}), "local")
    assert four.rank == three.rank and four.observable == three.observable
    assert model_against_simulator(*[{**b, "noise": 0.0} for b in beams]) <= 1e-6
