"""The vehicle layouts know what layouts/README.md says they know."""

from __future__ import annotations

from pathlib import Path

import pytest

from observa.analysis.views import analyze
from observa.layout import load_layout

LAYOUTS = Path(__file__).parents[2] / "layouts"


def tiers(name: str) -> dict:
    r = analyze(load_layout(LAYOUTS / f"{name}.toml"), "dynamic")
    return {tier: {s for s, t in r.tier.items() if t == tier} for tier in ("any_motion", "smooth_motion", "never")}


def test_the_auv_dead_reckons():
    t = tiers("auv")
    assert t["never"] == {"p_x", "p_y"}
    assert {"v_x", "v_y", "yaw", "b_gyro_z", "b_mag_x", "b_mag_y", "b_mag_z"} <= t["any_motion"]
    assert analyze(load_layout(LAYOUTS / "auv.toml"), "local").observable == ()


@pytest.mark.parametrize("name", ["quadrotor", "ground_robot"])
def test_gnss_vehicles_know_every_state_over_time(name):
    t = tiers(name)
    assert t["never"] == set() and t["smooth_motion"] == set()


def test_the_ground_robots_antennas_give_pitch_and_heading_not_roll_at_an_instant():
    r = analyze(load_layout(LAYOUTS / "ground_robot.toml"), "local")
    assert {"pitch", "yaw"} <= set(r.observable) and "roll" not in r.observable
