"""observa verify --runs: χ² bounds against scipy's, seeds from the run's
index, and the invariant EKF consistent where the standard EKF is not."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from helpers import run_cli

from observa.filter.chi2 import chi2_cdf, chi2_quantile
from observa.filter.runs import FILTERS, monte_carlo, nees_bounds, run_seeds
from observa.layout import load_layout

ROOT = Path(__file__).resolve().parents[2]
GYRO_MAG = ROOT / "layouts" / "gyroscope_magnetometer.toml"


@pytest.mark.parametrize("k", [1, 2, 3, 7, 16, 40, 99, 1000, 20000])
def test_chi2_quantiles_are_scipys(k):
    stats = pytest.importorskip("scipy.stats")
    for p in (1e-9, 1e-4, 0.025, 0.3, 0.5, 0.975, 0.9999, 1 - 1e-9):
        assert chi2_quantile(p, k) == pytest.approx(stats.chi2.ppf(p, k), rel=1e-8)
        x = stats.chi2.ppf(p, k)
        assert chi2_cdf(x, k) == pytest.approx(p, rel=1e-9, abs=1e-15)


def test_nees_bounds_are_the_two_sided_95_percent_quantiles_over_n():
    stats = pytest.importorskip("scipy.stats")
    for runs in (2, 16, 40, 500):
        low, high = nees_bounds(runs)
        assert low == pytest.approx(stats.chi2.ppf(0.025, runs) / runs, rel=1e-9)
        assert high == pytest.approx(stats.chi2.ppf(0.975, runs) / runs, rel=1e-9)
    # more runs, tighter bounds around 1 (the mean of χ²_N / N), and never symmetric
    assert nees_bounds(1000)[1] - nees_bounds(1000)[0] < nees_bounds(40)[1] - nees_bounds(40)[0]


def test_every_run_draws_its_own_seeds_from_its_index():
    seeds = [run_seeds(0, i) for i in range(200)]
    flat = [s for pair in seeds for s in pair]
    assert len(set(flat)) == len(flat)  # no run, and no purpose, shares a stream
    assert run_seeds(0, 5) == run_seeds(0, 5) and run_seeds(1, 5) != run_seeds(0, 5)


@pytest.fixture(scope="module")
def gyro_mag():
    """16 runs of 5 s at 50 Hz: a gyroscope with a bias and a magnetometer.
    The turn about the field is unobservable; the standard EKF's updates at
    its own moving estimate gain information along it."""
    return monte_carlo(load_layout(GYRO_MAG), "excite", 5.0, 50.0, 0, 16)


def test_the_standard_ekf_is_overconfident_on_attitude_the_invariant_ekf_is_not(gyro_mag):
    standard, invariant, ideal = (next(f for f in gyro_mag.filters if f.name == n) for n in FILTERS)
    high = gyro_mag.nees_bounds[1]
    assert standard.anees["pitch"] > 10 * high and standard.anees["yaw"] > 10 * high
    # where the filter linearised about the truth is consistent (the model is right), the
    # invariant EKF is too, and the standard EKF is not: its inconsistency is the linearisation's
    judged = [s for s in gyro_mag.states if ideal.consistent[s] and standard.anees[s] > high]
    assert set(judged) >= {"pitch", "yaw"}
    assert all(invariant.anees[s] <= high for s in judged), {s: invariant.anees[s] for s in judged}
    assert gyro_mag.overconfident and set(gyro_mag.overconfident) >= {"pitch", "yaw"}
    # rates are read by the gyroscope: every filter's ANEES sits near 1 there
    assert all(0.3 < f.anees[s] < high for f in gyro_mag.filters for s in ("w_x", "w_y"))


def test_the_invariant_ekf_learns_nothing_about_the_turn_about_the_field():
    # one run: along dtheta = e_m (the field's axis, world frame) no reading says anything, so the
    # invariant EKF's σ there stays at least its prior's; the standard EKF's falls (false confidence)
    from observa.filter.ekf import run_filter
    from observa.filter.invariant import run_invariant
    from observa.filter.simulate import Motion, record
    from observa.filter.stochastic import prior_sigma, process_model
    from observa.model.kinematics import rotation_zyx_rad
    from observa.model.physical import PhysicalModel, euler_to_body

    lay = load_layout(GYRO_MAG)
    model = PhysicalModel.of(lay)
    rec = record(lay, Motion.named("excite", 3), 5.0, 50.0, 3)
    sigma0 = prior_sigma(model)
    x0 = rec.truth[0] + np.random.default_rng(4).normal(0.0, 1.0, len(sigma0)) * sigma0
    args = (model, rec.times, rec.readings, rec.noise, rec.truth, x0, np.diag(sigma0**2), process_model(lay))
    field = np.array(lay.sensors[1].field)
    e = field / np.linalg.norm(field)

    def along_field(run):
        x = run.estimates[-1]
        A = rotation_zyx_rad(*x[9:12]) @ euler_to_body(x[9], x[10])  # d(dtheta)/d(rpy) at the estimate
        C = A @ run.covariance[9:12, 9:12] @ A.T
        return float(np.sqrt(e @ C @ e))

    prior = float(sigma0[9])
    assert along_field(run_invariant(*args)) >= 0.99 * prior
    assert along_field(run_filter(*args)) < 0.5 * prior


def test_where_the_runs_go_changes_no_number():
    from observa.cluster import Where

    lay = load_layout(GYRO_MAG)
    here = monte_carlo(lay, "excite", 2.0, 20.0, 0, 6)
    pooled = monte_carlo(lay, "excite", 2.0, 20.0, 0, 6, Where(workers=2, pool=True))
    assert "pool" in pooled.where and here.where == "in this process"
    for a, b in zip(here.filters, pooled.filters):
        assert a.anees == b.anees and a.rmse == b.rmse
    assert pooled.sigma_bound == here.sigma_bound


def test_cli_says_it_and_exits_1_when_overconfident(tmp_path):
    r = run_cli("verify", str(GYRO_MAG), "--runs", "4", "--duration", "2", "--rate", "20", "--json")
    assert r.returncode == 1, r.stderr
    data = json.loads(r.stdout)
    assert data["runs"] == 4 and data["nees_bounds"] == pytest.approx(list(nees_bounds(4)))
    assert set(data["anees"]) == set(data["consistent"]) == set(data["rmse"]) == set(data["sigma_bound"])
    assert [f["name"] for f in data["filters"]] == list(FILTERS)
    r = run_cli("verify", str(GYRO_MAG), "--runs", "4", "--plot", str(tmp_path / "x.png"))
    assert r.returncode == 2 and "--plot draws one run" in r.stderr
    r = run_cli("verify", str(GYRO_MAG), "--workers", "2")
    assert r.returncode == 2 and "add --runs" in r.stderr
    r = run_cli("verify", str(GYRO_MAG), "--runs", "1")
    assert r.returncode == 2


@pytest.mark.long
def test_robosub_yaw_and_gyro_bias_are_consistent_only_in_the_invariant_ekf():
    # 16 runs of 10 s: the standard EKF's yaw and b_gyro_z ANEES above the bounds, the invariant EKF's within
    r = monte_carlo(load_layout(ROOT / "layouts" / "robosub.toml"), "excite", 10.0, 50.0, 0, 16)
    standard, invariant, _ = r.filters
    high = r.nees_bounds[1]
    assert standard.anees["yaw"] > high and standard.anees["b_gyro_z"] > high
    assert all(v <= high for v in invariant.anees.values()), {s: v for s, v in invariant.anees.items() if v > high}
