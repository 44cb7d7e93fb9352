"""Noise as datasheets give it: the layout's numbers reach the simulator,
the filter's prior and process noise, and the bounds alike."""

from __future__ import annotations

import numpy as np
import pytest

from helpers import layout
from observa.filter.bound import bound_over_time
from observa.filter.simulate import Motion, record
from observa.filter.stochastic import prior_sigma, process_model
from observa.model.physical import PhysicalModel


def test_noise_density_is_sigma_per_sample_at_its_rate():
    lay = layout({"type": "gyroscope", "noise_density": 1e-4},
                 {"type": "depth", "position": [0, 0, 0], "noise_density": 0.01, "rate": 25}, model={"rate": 400})
    assert lay.sensors[0].noise == pytest.approx(1e-4 * 20)  # the layout's rate, 400 Hz
    assert lay.sensors[1].noise == pytest.approx(0.01 * 5)  # its own, 25 Hz
    # the simulator reads it: a still gyroscope's samples spread by density * sqrt(rate)
    rec = record(lay, Motion.named("still", 0), 10.0, 400.0, seed=5)
    assert rec.readings[:, :3].std() == pytest.approx(2e-3, rel=0.05)


def test_bias_sigma_is_the_prior_and_the_simulated_spread():
    tables = [{"type": "gyroscope", "name": f"g{i}", "bias": True, "bias_sigma": 0.2, "noise": 1e-3} for i in range(60)]
    lay = layout(*tables)
    model = PhysicalModel.of(lay)
    sigma = dict(zip(model.states, prior_sigma(model)))
    assert sigma["b_g7_y"] == 0.2 and sigma["w_x"] == 0.5
    rec = record(lay, Motion.named("still", 0), 1.0, 20.0, seed=3)
    assert np.std(rec.truth[0, 18:]) == pytest.approx(0.2, rel=0.15)  # 180 draws


def test_bias_random_walk_drifts_the_simulated_bias():
    lay = layout(*[{"type": "accelerometer", "name": f"a{i}", "position": [0.1, 0, 0], "bias": True,
                    "bias_random_walk": 0.01} for i in range(10)])  # fmt: skip
    rec = record(lay, Motion.named("still", 0), 50.0, 20.0, seed=1)
    steps = np.diff(rec.truth[:, 18:], axis=0)  # 30 axes x 1000 increments
    assert steps.std() == pytest.approx(0.01 * np.sqrt(1 / 20), rel=0.05)


def test_the_motion_models_random_walks_set_the_process_noise_and_the_bound():
    calm = layout({"type": "depth", "position": [0.2, 0.1, 0]}, model={"a_random_walk": 0.5})
    rough = layout({"type": "depth", "position": [0.2, 0.1, 0]}, model={"a_random_walk": 5.0})
    assert process_model(calm)["a"] == 0.25 and process_model(rough)["a"] == 25.0
    z = [b.sigma[-1, b.states.index("a_z")] for b in (bound_over_time(lay, duration=5, rate=20) for lay in (calm, rough))]
    assert z[0] < 0.5 * z[1]


def test_a_drifting_bias_is_known_less_well_and_stops_being_learnt():
    tables = [{"type": "gyroscope", "bias": True}, {"type": "magnetometer"}]
    still = bound_over_time(layout(*tables), duration=60.0, rate=20.0)
    drifting = bound_over_time(layout({**tables[0], "bias_random_walk": 1e-3}, tables[1]), duration=60.0, rate=20.0)
    for axis in "xyz":
        j = still.states.index(f"b_gyroscope1_{axis}")
        assert drifting.sigma[-1, j] > 1.5 * still.sigma[-1, j]
    model = PhysicalModel.of(layout({**tables[0], "bias_random_walk": 1e-3}, tables[1]))
    from observa.filter.stochastic import bias_intensities

    # the stated walk squared, in the bias's own unit ((rad/s)^2 per second), and nothing added
    assert bias_intensities(model) == pytest.approx([1e-6] * 3, rel=1e-12)


def test_a_scalar_bias_finds_its_sensor():
    lay = layout({"type": "barometer", "name": "baro", "position": [0, 0, 0], "bias": True, "bias_sigma": 0.7},
                 {"type": "gyroscope", "name": "g_1", "bias": True, "bias_sigma": 0.02})  # fmt: skip
    model = PhysicalModel.of(lay)
    assert dict(zip(model.states[18:], prior_sigma(model)[18:])) == {
        "b_baro": 0.7, "b_g_1_x": 0.02, "b_g_1_y": 0.02, "b_g_1_z": 0.02}
