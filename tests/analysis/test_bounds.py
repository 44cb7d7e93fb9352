"""The snapshot Cramér–Rao bound: weighted least squares attains it, so its
spread over many noisy readings must match the bound; states without a
bound are exactly the ones not called observable."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from observa.analysis.bounds import snapshot_bound
from observa.analysis.views import VIEWS
from observa.layout import load_layout
from observa.model.emission import build_emission
from observa.model.physical import PhysicalModel, random_state

LAYOUTS = Path(__file__).parents[2] / "layouts"
TRIALS = 4000


def _spread(H, noise, rng):
    """Weighted least squares over TRIALS draws of the readings about x = 0."""
    W = H / noise[:, None]
    pinv = np.linalg.pinv(W, rcond=1e-10)
    e = rng.normal(0.0, 1.0, (TRIALS, len(noise)))  # whitened readings of x = 0
    return e @ pinv.T  # estimates (min-norm, so their estimable parts are the BLUE)


def _check(H, noise, report, rng):
    bound = snapshot_bound(H, noise, report.states, report.observable, report.combinations, report.rank)
    estimates = _spread(H, noise, rng)
    for j, s in enumerate(report.states):
        if s in report.observable:
            assert abs(estimates[:, j].std() / bound.sigma[s] - 1) < 0.05, s
        else:
            assert bound.sigma[s] is None
    for c, sigma in zip(report.combinations, bound.combination_sigma):
        v = np.array([c.get(s, 0.0) for s in report.states])
        assert abs((estimates @ v).std() / sigma - 1) < 0.05, c


@pytest.mark.parametrize("path", sorted(LAYOUTS.glob("*.toml")), ids=lambda p: p.stem)
def test_snapshot_bound_matches_least_squares_by_monte_carlo(path):
    lay = load_layout(path)
    rng = np.random.default_rng(7)
    report, _ = VIEWS["emission"].analyze(lay, condition_seconds=0)
    model = build_emission(lay)
    _check(model.numeric(), model.noise, report, rng)
    local, _ = VIEWS["local"].analyze(lay, compare=False)
    physical = PhysicalModel.of(lay)
    _check(physical.jacobian(random_state(physical, 0)), physical.noise, local, rng)


def test_a_second_sensor_of_the_same_noise_shrinks_sigma_by_root_two():
    from helpers import layout

    one = layout({"type": "gyroscope", "noise": 0.01})
    two = layout({"type": "gyroscope", "noise": 0.01}, {"type": "gyroscope", "noise": 0.01})
    sig = []
    for lay in (one, two):
        report, _ = VIEWS["emission"].analyze(lay)
        model = build_emission(lay)
        sig.append(snapshot_bound(model.numeric(), model.noise, report.states, report.observable,
                                  report.combinations, report.rank).sigma["w_x"])  # fmt: skip
    assert sig[0] == pytest.approx(0.01) and sig[1] == pytest.approx(0.01 / np.sqrt(2))


def test_rank_sigma_in_the_cli_follows_the_schema():
    import json

    from helpers import run_cli, validator

    result = run_cli("rank", str(LAYOUTS / "robosub.toml"), "--view", "local", "--sigma", "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    validator("rank").validate(data)
    assert data["sigma"]["p_z"] > 0 and data["sigma"]["p_x"] is None
    assert data["sigma_units"]["roll"] == "rad" and data["sigma_units"]["b_gyro_x"] == "rad/s"
    human = run_cli("rank", str(LAYOUTS / "depth4.toml"), "--view", "local", "--sigma", env={"COLUMNS": "80"})
    assert "roll" in human.stdout and "deg" in human.stdout
    over = json.loads(run_cli("rank", str(LAYOUTS / "depth4.toml"), "--view", "dynamic", "--sigma", "--json").stdout)
    validator("rank").validate(over)
    # after the window, from the prior: depth learnt, the unseen horizontal position still at its prior's scale
    assert over["sigma"]["p_z"] < 0.01 and over["sigma"]["p_x"] > 1.0
