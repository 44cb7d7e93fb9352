"""verify judged against the bound: layouts the dynamic view alone
misjudged, because a filter learns from the motion's smoothness or too
slowly for the run, now agree, and the table says why."""

from __future__ import annotations

import pytest

from helpers import layout
from observa.filter.verify import verify

# a classic gyro-free IMU: six single-axis accelerometers on a cube's faces
CUBE = [
    {"type": "accelerometer", "position": [0.1, 0, 0], "rotation": [0, 0, 90], "axes": ["x"]},
    {"type": "accelerometer", "position": [-0.1, 0, 0], "rotation": [0, 0, 90], "axes": ["x"]},
    {"type": "accelerometer", "position": [0, 0.1, 0], "rotation": [0, -90, 0], "axes": ["x"]},
    {"type": "accelerometer", "position": [0, -0.1, 0], "rotation": [0, -90, 0], "axes": ["x"]},
    {"type": "accelerometer", "position": [0, 0, 0.1], "axes": ["x"]},
    {"type": "accelerometer", "position": [0, 0, -0.1], "axes": ["x"]},
]


@pytest.mark.slow
def test_six_accelerometers_on_a_cube_pass_verify():
    report = verify(layout(*CUBE))
    assert report.passed, [(c.state, c.tier, c.expected, c.converged) for c in report.checks if not c.agrees]
    checks = {c.state: c for c in report.checks}
    # the readings give w' + w_j w_k and the specific force, so any start rate fits them with its own
    # alpha(t): w is never observable (a witness gives two motions), but the bound's motion model
    # (alpha a random walk of known intensity) finds the other motion's alpha unlikely, and a minute
    # teaches it: judged by the number
    assert checks["w_x"].tier == "never" and checks["w_x"].expected and checks["w_x"].converged
    assert checks["roll"].tier == "never" and not checks["roll"].expected


@pytest.mark.slow
def test_the_standard_ekfs_false_confidence_is_not_learning():
    report = verify(layout({"type": "gyroscope", "bias": True}, {"type": "magnetometer"}), duration=30.0)
    checks = {c.state: c for c in report.checks}
    assert report.passed
    for s in ("roll", "pitch", "yaw"):  # the EKF may grow confident; the bound says it cannot know
        assert not checks[s].expected and not checks[s].converged
