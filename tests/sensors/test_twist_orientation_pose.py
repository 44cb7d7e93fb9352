"""The kinds ROS drivers publish: twist (wheel or visual odometry), orientation
(an AHRS), pose (SLAM, VO, GPS odometry), by hand and with the facts a wrong
model would break (the conformance suite runs their examples against the
simulator)."""

from __future__ import annotations

import numpy as np
import pytest

from observa.analysis.views import analyze
from observa.errors import LayoutError
from observa.filter.simulate import Motion, record
from observa.model.physical import KINEMATIC, PhysicalModel

from helpers import layout


def state(**values):
    x = np.zeros(len(KINEMATIC))
    for name, v in values.items():
        x[KINEMATIC.index(name)] = np.radians(v) if name in ("roll", "pitch", "yaw") else v
    return x


def test_a_twist_by_hand():
    # body moving forward at 2 m/s turning left at 0.5 rad/s; the point 1 m to the left moves at 2 - 0.5 = 1.5 m/s
    lay = layout({"type": "twist", "position": [0.0, 1.0, 0.0], "axes": ["vx", "vy", "wz"]})
    assert PhysicalModel.of(lay).h(state(v_x=2.0, w_z=0.5)) == pytest.approx([1.5, 0.0, 0.5])
    # turned 90 degrees in yaw, the world velocity (0, 2) is 2 m/s forward in the body
    assert PhysicalModel.of(lay).h(state(v_y=2.0, yaw=90))[0] == pytest.approx(2.0)


def test_an_orientation_and_a_pose_by_hand():
    lay = layout({"type": "orientation", "rotation": [0, 0, 90]},
                 {"type": "pose", "position": [1.0, 0.0, 0.0], "axes": ["x", "y", "yaw"]})  # fmt: skip
    h = PhysicalModel.of(lay).h(state(p_x=5.0, yaw=30))
    # the sensor turned 90 degrees on a body at yaw 30 points at yaw 120; the point 1 m ahead is at (5 + cos 30, sin 30)
    assert h == pytest.approx([0.0, 0.0, np.radians(120), 5 + np.cos(np.radians(30)), 0.5, np.radians(30)])


def test_a_twist_knows_the_body_velocity_and_rate_never_where_the_body_is():
    r = analyze(layout({"type": "twist", "position": [0.0, 0.0, 0.0]}), "dynamic")
    # u = R^T v is read, but without tilt or heading v itself (world frame) is not; p and yaw drift
    assert {"w_x", "w_y", "w_z", "alpha_x", "alpha_y", "alpha_z"} <= set(r.observable)
    assert r.tier["p_x"] == r.tier["yaw"] == "never"
    # in the emission view its rows are the body velocity and rate: all six known
    assert set(analyze(layout({"type": "twist", "position": [0, 0, 0]}), "emission").observable) == {
        "w_x", "w_y", "w_z", "u_x", "u_y", "u_z"}


def test_a_relative_orientation_knows_the_changes_of_yaw_not_yaw():
    absolute = analyze(layout({"type": "orientation"}), "local")
    assert {"roll", "pitch", "yaw"} <= set(absolute.observable)
    relative = analyze(layout({"type": "orientation", "relative": True, "axes": ["yaw"]}, {"type": "gyroscope"}),
                       "dynamic")  # fmt: skip
    # an unknown offset b: yaw + b is read, so yaw and b move together unseen
    assert relative.tier["yaw"] == relative.tier["b_orientation1_yaw"] == "never"
    assert "b_orientation1_yaw" in PhysicalModel.of(layout({"type": "orientation", "relative": True})).states


def test_a_pose_fixes_what_it_reads_and_the_emission_view_leaves_it_out():
    lay = layout({"type": "pose", "position": [0.0, 0.0, 0.0], "axes": ["x", "y", "yaw"]})
    assert set(analyze(lay, "local").observable) == {"p_x", "p_y", "yaw"}
    assert analyze(lay, "emission").left_out == ("pose1",)


def test_a_relative_pose_reads_its_offset_into_the_filter_and_simulator():
    lay = layout({"type": "pose", "position": [0.0, 0.0, 0.0], "axes": ["x", "yaw"], "relative": True,
                  "offset_sigma": 0.2, "noise": 0.0})  # fmt: skip
    rec = record(lay, Motion.named("excite", 1), 2.0, 20.0, seed=1)
    model = PhysicalModel.of(lay)
    assert model.states[18:] == ("b_pose1_x", "b_pose1_yaw")
    np.testing.assert_allclose([model.h(x) for x in rec.truth], rec.readings, atol=1e-6)
    from observa.filter.stochastic import prior_sigma

    assert prior_sigma(model)[18:].tolist() == [0.2, 0.2]


def test_their_bad_keys_are_named():
    with pytest.raises(LayoutError) as info:
        layout({"type": "twist", "position": [0, 0, 0], "axes": ["x"]},
               {"type": "orientation", "offset_sigma": 0.1},
               {"type": "pose", "position": [0, 0, 0], "noise_position": -1})  # fmt: skip
    assert info.value.problems == [
        "test.toml: sensors[0].axes: unknown axis 'x'; axes are 'vx', 'vy', 'vz', 'wx', 'wy', 'wz'",
        "test.toml: sensors[1].offset_sigma: offset_sigma describes the offset: it needs relative = true",
        "test.toml: sensors[2].noise_position: must be at least 0, got -1",
    ]
