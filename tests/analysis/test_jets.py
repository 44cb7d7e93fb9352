"""The dynamic view from the continuous-time model: the readings' jets,
their exactness, and ranks that no order or time scale moves."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from helpers import layout
from observa.analysis.jets import generic_inputs, hidden, jet_matrix, reading_jets
from observa.analysis.views import analyze
from observa.layout import load_layout
from observa.model.kinematics import rotation_zyx_rad, zyx_angles
from observa.model.physical import PhysicalModel, random_state

ROOT = Path(__file__).parents[2]
BUNDLED = sorted((ROOT / "layouts").glob("*.toml")) + sorted((ROOT / "examples/ci").glob("*.toml"))
GNSS_IMU = ({"type": "gnss", "position": [0, 0, 0]}, {"type": "accelerometer", "position": [0, 0, 0]},
            {"type": "gyroscope"})  # fmt: skip
DEPTHS = tuple({"type": "depth", "position": p} for p in
               ([0.5, 0.1, -0.1], [-0.5, 0.1, -0.1], [0.0, -0.2, -0.12], [0.1, 0.0, 0.15]))  # fmt: skip
CAMERA = ({"type": "landmark", "position": [0.3, 0.0, 0.1], "landmarks": [[6.0, 1.0, 0.5], [5.0, -2.0, -0.5]]},
          {"type": "dvl", "position": [0.1, 0.0, -0.2]}, {"type": "gyroscope"})  # fmt: skip


def integrate(model, x0, inputs, t_end, steps=200):
    """The same motion by RK4 on (p, v, R, w) with the polynomial inputs:
    the readings from the compiled model ``h`` at the end (no series)."""
    K = len(inputs)

    def inputs_at(t):
        powers = t ** np.arange(1, K + 1)
        return x0[6:9] + powers @ inputs[:, :3], x0[15:18] + powers @ inputs[:, 3:]

    def f(t, y):
        R, w = y[6:15].reshape(3, 3), y[15:18]
        a, alpha = inputs_at(t)
        W = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
        return np.concatenate([y[3:6], a, (R @ W).ravel(), alpha])

    y = np.concatenate([x0[:6], rotation_zyx_rad(*x0[9:12]).ravel(), x0[12:15]])
    dt, t = t_end / steps, 0.0
    for _ in range(steps):
        k1 = f(t, y)
        k2 = f(t + dt / 2, y + dt / 2 * k1)
        k3 = f(t + dt / 2, y + dt / 2 * k2)
        k4 = f(t + dt, y + dt * k3)
        y, t = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4), t + dt
    a, alpha = inputs_at(t)
    U, _, Vt = np.linalg.svd(y[6:15].reshape(3, 3))  # back onto SO(3) (RK4 drifts off it at 1e-13)
    x = np.concatenate([y[:6], a, zyx_angles(U @ Vt), y[15:18], alpha, x0[18:]])
    return model.h(x)


@pytest.mark.parametrize("lay", [load_layout(ROOT / "layouts/robosub.toml"),
                                 layout({"type": "range", "position": [0.2, 0.1, 0.0], "beacon": [10, 0, -5]},
                                        {"type": "rangefinder", "position": [0.1, 0, -0.2], "rotation": [0, 90, 0],
                                         "floor": -20}, *CAMERA[:1],
                                        {"type": "gnss", "position": [0.3, -0.1, 0.2]})],
                         ids=["robosub", "range-rangefinder-camera-gnss"])  # fmt: skip
def test_the_jets_are_the_motion_models_readings(lay):
    """Σ y_k t^k against the compiled readings of an RK4 integration of the
    same continuous motion (polynomial inputs): the series arithmetic, the
    feature map and the kinds' own h(x) on series agree to 1e-11."""
    model = PhysicalModel.of(lay)
    x0, inputs = random_state(model, 3), generic_inputs(3)
    y, J = reading_jets(model, x0, inputs)
    for t in (0.02, 0.05):
        want = integrate(model, x0, inputs, t)
        got = np.array([np.polyval(row[::-1], t) for row in y])
        assert np.abs(got - want).max() < 1e-11 * max(1.0, np.abs(want).max())
    # complex-step derivatives against a central difference of the same jets (one state, one input jet)
    for column in (10, len(model.states) + 7):
        step = 1e-6
        theta = np.concatenate([x0, inputs.ravel()])
        plus, minus = theta.copy(), theta.copy()
        plus[column] += step
        minus[column] -= step
        n = len(x0)
        yp = reading_jets(model, plus[:n], plus[n:].reshape(inputs.shape))[0]
        ym = reading_jets(model, minus[:n], minus[n:].reshape(inputs.shape))[0]
        assert np.allclose(J[:, :, column], (yp - ym) / (2 * step), rtol=1e-5, atol=1e-7)


def dims(model, x, order, speed=1.0):
    """Hidden dimensions of the two tests, at a motion ``speed`` times as fast."""
    x = x.copy()
    x[3:6] *= speed
    x[6:9] *= speed**2
    x[12:15] *= speed
    x[15:18] *= speed**2
    out = []
    for inputs in (np.zeros((order, 6)), generic_inputs(0, order)):
        inputs = inputs * speed ** (np.arange(1, order + 1)[:, None] + 2)
        out.append(hidden(*jet_matrix(model, x, inputs, order))[0].shape[1])
    return out


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.stem)
def test_the_rank_is_the_same_at_every_order_and_time_scale(path):
    """What the window's step was, the jets' order and the motion's speed
    are here: the hidden dimensions of both tests are the same at orders 8,
    10 and 12, and at a start state whose rates and accelerations are 0.1
    and 10 times the generic one's (two decades of time scale)."""
    model = PhysicalModel.of(load_layout(path))
    x = random_state(model, 0)
    want = dims(model, x, 10)
    assert dims(model, x, 8) == want and dims(model, x, 12) == want
    assert dims(model, x, 10, 0.1) == want and dims(model, x, 10, 10.0) == want


def test_gnss_and_an_imu_learn_the_attitude_along_a_generic_motion():
    """Along a constant acceleration the body may turn about the specific
    force unseen (the GNSS sees the path, the accelerometer only the
    specific force's direction in the body); once the acceleration changes
    direction the turn changes the readings: the attitude is smooth_motion."""
    r = analyze(layout(*GNSS_IMU), "dynamic")
    assert r.rank == 17 and r.smooth_rank == 18
    assert {s for s, t in r.tier.items() if t == "smooth_motion"} == {"roll", "pitch", "yaw"}
    assert r.never == ()


def test_an_accelerometer_off_the_origin_with_four_depth_sensors_leaves_the_turn_at_any_rate():
    """Turning the body about the vertical by any ψ(t), with the
    accelerometer's point carrying its horizontal acceleration turned with
    it, changes no depth and no specific force: seven hidden directions
    (horizontal place and velocity, ψ, ψ', ψ''), rank 11 of 18.  The Euler
    window saw one of them at O(dt) and said 12."""
    r = analyze(layout({"type": "accelerometer", "position": [0.3, 0.2, 0.1]}, *DEPTHS), "dynamic")
    assert r.rank == 11 and r.smooth_rank == 11
    names = {d["name"]: set(d["states"]) for d in r.symmetries}
    assert {"w_x", "w_y", "w_z", "alpha_x", "alpha_y", "alpha_z"} <= names[
        "turning the body about the vertical at any rate, with accelerometer1's acceleration turned with it"]
    assert r.unexplained == ()


def test_a_camera_on_two_landmarks_leaves_the_turn_about_their_line():
    """Bearings to two points do not change when the whole path turns about
    the line through them, nor do the DVL's body-frame velocity and the
    gyroscope's rates: one hidden direction, through position, velocity,
    acceleration and attitude, named."""
    r = analyze(layout(*CAMERA), "dynamic")
    assert r.rank == 17 and len(r.never) == 12
    assert [d["name"] for d in r.symmetries] == ["turning about the line through landmark1's landmark 0 and "
                                                 "landmark1's landmark 1"]  # fmt: skip


def test_gnss_and_an_imu_pass_verify_where_they_learn_the_attitude():
    """The smooth_motion attitude is learnt by the bound and by a standard EKF
    along a motion whose acceleration turns (excite): verify agrees on every
    state and names no false confidence (it used to blame the filter)."""
    from observa.filter.verify import verify

    v = verify(layout(*GNSS_IMU), motion="excite", duration=20.0, rate=50.0, seed=0)
    assert v.passed and v.false_confidence == ()
    attitude = [c for c in v.checks if c.state in ("roll", "pitch", "yaw")]
    assert all(c.expected and c.converged and c.tier == "smooth_motion" for c in attitude)
