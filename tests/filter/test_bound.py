"""The bound over time (``observa sigma``): facts a wrong recursion breaks."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from helpers import layout, run_cli, validator
from observa.filter.bound import bound_over_time
from observa.layout import load_layout

LAYOUTS = Path(__file__).parents[2] / "layouts"


@pytest.fixture(scope="module")
def gyro_mag():
    return bound_over_time(load_layout(LAYOUTS / "gyroscope_magnetometer.toml"), duration=30.0, rate=50.0,
                           targets={"b_gyro_z": 1e-3})  # fmt: skip


def test_the_gyroscope_bias_settles_with_a_magnetometer(gyro_mag):
    b = gyro_mag
    j = b.states.index("b_gyro_z")
    assert b.sigma[-1, j] < 0.02 * b.prior[j]
    assert 0.5 < b.reached["b_gyro_z"] < 30.0  # the time the output gives
    # what no reading reaches grows past its prior: position under gyroscope and magnetometer
    k = b.states.index("p_x")
    assert b.sigma[-1, k] > 10 * b.prior[k]


def test_a_bound_only_shrinks_when_a_sensor_is_added():
    one = layout({"type": "depth", "position": [0.3, 0.1, 0.0]}, {"type": "gyroscope"})
    two = layout({"type": "depth", "position": [0.3, 0.1, 0.0]}, {"type": "gyroscope"},
                 {"type": "depth", "position": [-0.2, 0.3, 0.1]})  # fmt: skip
    a, b = (bound_over_time(lay, duration=10.0, rate=20.0) for lay in (one, two))
    assert a.states == b.states
    assert np.all(b.sigma <= a.sigma * (1 + 1e-9))
    assert b.sigma[-1, b.states.index("roll")] < 0.5 * a.sigma[-1, a.states.index("roll")]


def test_sigma_json_follows_its_schema_and_names_units():
    result = run_cli("sigma", str(LAYOUTS / "robosub.toml"), "--duration", "5", "--rate", "20",
                     "--target", "yaw=1", "--json")  # fmt: skip
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    validator("sigma").validate(data)
    assert data["units"]["roll"] == "rad" and data["units"]["b_gyro_x"] == "rad/s"
    assert len(data["times"]) == len(data["sigma"]["p_z"]) == 101
    assert data["targets"][0]["sigma"] == pytest.approx(np.radians(1.0))


@pytest.mark.parametrize("args, message", [
    (["--target", "yaw"], "--target 'yaw': expected STATE=VALUE"),
    (["--target", "yw=1"], "target yw: not a state of this layout"),
    (["--target", "yaw=0"], "--target yaw=0: a standard deviation above zero"),
])  # fmt: skip
def test_bad_targets_are_usage_errors(args, message):
    result = run_cli("sigma", str(LAYOUTS / "depth4.toml"), "--duration", "1", "--rate", "20", *args)
    assert result.returncode == 2 and message in result.stderr
