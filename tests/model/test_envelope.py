"""The [motion] envelope: planar (robot_localization's two_d_mode) and
nonholonomic (a wheeled robot), as exact constraints in every view, the
simulator and the bound."""

from __future__ import annotations

import json

import numpy as np
import pytest

from observa.analysis.views import analyze
from observa.errors import LayoutError
from observa.filter.envelope import EnvelopedMotion, envelope_readings
from observa.filter.simulate import Motion, record
from observa.layout import Envelope
from observa.model.physical import PhysicalModel

from helpers import layout, run_cli

ODOMETRY = {"type": "twist", "position": [0.0, 0.0, 0.0], "axes": ["vx", "wz"]}
COMPASS = {"type": "orientation", "axes": ["yaw"]}


@pytest.mark.parametrize("envelope", [Envelope(planar=True), Envelope(nonholonomic=True),
                                      Envelope(planar=True, nonholonomic=True)])  # fmt: skip
def test_the_simulated_motion_stays_in_the_envelope(envelope):
    """The constrained quantities, by finite differences of the simulated track, are zero."""
    motion = EnvelopedMotion.of(Motion.named("excite", 3), envelope)
    lay = layout(ODOMETRY, motion={"planar": envelope.planar, "nonholonomic": envelope.nonholonomic})
    rec = record(lay, Motion.named("excite", 3), 4.0, 25.0, seed=3)
    model = PhysicalModel.of(lay)
    rows = [j for j, m in enumerate(model.measurements) if m.startswith("motion.")]
    # the readings are zero plus the constraint's noise (1e-3): within 5 sigma, and so is the model at the truth
    assert np.abs(rec.readings[:, rows]).max() < 5e-3
    assert np.abs(np.array([model.h(x)[rows] for x in rec.truth])).max() < 1e-6
    t = np.linspace(0.0, 4.0, 41)
    c = motion.coordinates_many(t)
    if envelope.planar:
        assert np.abs(c[:, 2:5]).max() == 0.0
    if envelope.nonholonomic:  # the body faces along its velocity, which never stops
        v = motion.velocity(t)
        assert np.hypot(v[:, 0], v[:, 1]).min() > 0.4
        assert np.allclose(np.cos(c[:, 5]) * v[:, 1] - np.sin(c[:, 5]) * v[:, 0], 0.0, atol=1e-12)


def test_the_readings_off_a_trajectory_are_what_they_name():
    T = 5
    attitudes = np.tile(np.eye(3), (T, 1, 1))
    velocity = np.tile([1.0, 0.2, -0.1], (T, 1))
    out = envelope_readings(("u_y", "u_z", "p_z"), np.ones((T, 3)), velocity, np.zeros((T, 3)), attitudes,
                            np.zeros((T, 3)), np.zeros((T, 3)))  # fmt: skip
    assert out[0].tolist() == [0.2, -0.1, 1.0]


def test_planar_holds_its_states_fixed_and_reports_them_apart(tmp_path):
    lay = layout(ODOMETRY, COMPASS, {"type": "gyroscope"}, motion={"planar": True})
    r = analyze(lay, "local")
    held = {"p_z", "v_z", "a_z", "roll", "pitch", "w_x", "w_y", "alpha_x", "alpha_y"}
    assert set(r.fixed) == held and held <= set(r.observable)
    assert r.verdict("roll") == "fixed" and r.verdict("yaw") == "observable"
    assert "roll" not in r.learnt
    # without the envelope nothing holds roll: the odometry and compass do not see tilt at one instant
    assert "roll" not in analyze(layout(ODOMETRY, COMPASS, {"type": "gyroscope"}), "local").observable
    path = tmp_path / "planar.toml"
    path.write_text('[motion]\nplanar = true\n\n[[sensors]]\ntype = "twist"\nposition = [0, 0, 0]\n'
                    'axes = ["vx", "wz"]\n\n[[sensors]]\ntype = "orientation"\naxes = ["yaw"]\n')
    data = json.loads(run_cli("rank", "--view", "local", "--json", str(path)).stdout)
    assert set(data["fixed"]) == held and not held & set(data["observable"])


def test_nonholonomic_makes_the_world_velocity_known_from_forward_speed_and_heading():
    free = analyze(layout(ODOMETRY, COMPASS, motion={"planar": True}), "local")
    # forward speed and heading: the sideways speed is unknown, so the world velocity is not
    assert not {"v_x", "v_y"} & set(free.observable)
    held = analyze(layout(ODOMETRY, COMPASS, motion={"planar": True, "nonholonomic": True}), "local")
    # no sideways slip: body velocity (vx, 0, 0) turned by the known heading is the world velocity
    assert {"v_x", "v_y"} <= set(held.observable) and not {"v_x", "v_y"} & set(held.fixed)


def test_the_emission_view_takes_the_envelope_rows():
    r = analyze(layout(ODOMETRY, motion={"nonholonomic": True}), "emission")
    # twist vx, wz and the constraints u_y = u_z = 0: the body velocity is known whole
    assert {"u_x", "u_y", "u_z", "w_z"} <= set(r.observable) and r.fixed == ()
    assert r.measurements[-2:] == ("motion.u_y", "motion.u_z")


def test_the_bound_holds_the_fixed_states_at_the_constraint():
    from observa.filter.bound import bound_over_time

    b = bound_over_time(layout(ODOMETRY, COMPASS, motion={"planar": True}), duration=5.0, rate=20.0)
    sigma = dict(zip(b.states, b.sigma[-1]))
    assert sigma["roll"] < 2e-3 and sigma["p_z"] < 2e-3  # the zero readings of sigma 1e-3
    assert sigma["p_x"] > 0.5  # nothing reads where the robot is: it keeps its 1 m prior and more


def test_a_bad_motion_table_is_named():
    with pytest.raises(LayoutError) as info:
        layout(ODOMETRY, motion={"planar": "yes", "holonomic": True})
    assert info.value.problems == [
        "test.toml: motion.holonomic: unknown key; did you mean 'nonholonomic'?",
        "test.toml: motion.planar: expected true or false, got a string ('yes')",
    ]

