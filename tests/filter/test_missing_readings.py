"""A reading that is not there (a rangefinder whose ray misses the floor
reads NaN) is no reading, and a run whose filter diverged checks nothing."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import observa.filter.verify as verify_module
from observa.filter.simulate import Motion, record
from observa.filter.verify import verify
from observa.layout import layout_from_dict

# an IMU and a rangefinder pitched 30 degrees down: turning, its ray sometimes misses the floor
LAYOUT = layout_from_dict({"name": "slanted rangefinder", "sensors": [
    {"type": "accelerometer", "position": [0, 0, 0]}, {"type": "gyroscope"},
    {"type": "rangefinder", "position": [0.2, 0, 0], "rotation": [0, 30, 0], "floor": -5}]})  # fmt: skip


@pytest.fixture(scope="module")
def slanted():
    return verify(LAYOUT, motion="excite", duration=8.0, rate=50.0)


def test_readings_a_ray_misses_are_skipped_not_trusted(slanted):
    rec = record(LAYOUT, Motion.named("excite", 0), 8.0, 50.0, 0)
    assert np.isnan(rec.readings[:, -1]).sum() > 20  # the motion does make it miss
    v = slanted
    assert not v.diverged and v.passed
    p_z = next(c for c in v.checks if c.state == "p_z")
    assert p_z.predicted == "observable" and np.isfinite(p_z.sigma) and p_z.sigma < 0.05


def test_a_diverged_run_agrees_on_nothing(monkeypatch):
    real = verify_module.run_filter

    def breaks_halfway(*args, **kwargs):
        run = real(*args, **kwargs)
        half = len(run.times) // 2
        est, sig = run.estimates.copy(), run.sigmas.copy()
        est[half:], sig[half:] = np.nan, np.inf
        return replace(run, estimates=est, sigmas=sig, diverged_at=float(run.times[half]),
                       covariance=np.full_like(run.covariance, np.inf))  # fmt: skip

    monkeypatch.setattr(verify_module, "run_filter", breaks_halfway)
    v = verify(LAYOUT, motion="excite", duration=1.0, rate=50.0)
    assert set(v.diverged) == {"bound", "bound, wide prior", "standard EKF", "standard EKF, wide prior"}
    assert not v.passed and v.agreement == 0.0


def test_the_bound_over_time_skips_the_same_missing_readings_as_verify(slanted):
    from observa.filter.bound import bound_over_time

    v = slanted
    b = bound_over_time(LAYOUT, "excite", 8.0, 50.0, 0)
    for c in v.checks:
        if c.state in ("p_z", "roll", "pitch"):
            assert abs(b.sigma[-1, b.states.index(c.state)] - c.sigma) <= 1e-9 * c.sigma


def test_only_the_wide_prior_standard_run_diverging_still_checks(monkeypatch):
    real = verify_module.run_filter
    calls = []

    def fourth_breaks(*args, **kwargs):
        run = real(*args, **kwargs)
        calls.append(run)
        if len(calls) in (4, 6):  # narrow, wide, standard, standard wide (and a restart's pair): the wide ones
            return replace(run, diverged_at=float(run.times[-1]))
        return run

    monkeypatch.setattr(verify_module, "run_filter", fourth_breaks)
    v = verify(LAYOUT, motion="excite", duration=8.0, rate=50.0)
    assert list(v.diverged) == ["standard EKF, wide prior"] and v.agreement > 0


def test_a_standard_ekf_that_diverged_is_evidence_of_nothing_learnt(monkeypatch):
    """The bound's runs stand, so every state is judged; the standard EKF's
    σ, infinite from where it stopped, show nothing learnt: a state the bound
    learns disagrees, one it does not learn agrees."""
    real = verify_module.run_filter
    calls = []

    def third_breaks(*args, **kwargs):
        run = real(*args, **kwargs)
        calls.append(run)
        if len(calls) == 3:  # narrow, wide, standard: the standard EKF from the default prior
            half = len(run.times) // 2
            est, sig = run.estimates.copy(), run.sigmas.copy()
            est[half:], sig[half:] = np.nan, np.inf
            return replace(run, estimates=est, sigmas=sig, diverged_at=float(run.times[half]),
                           covariance=np.full_like(run.covariance, np.inf))  # fmt: skip
        return run

    monkeypatch.setattr(verify_module, "run_filter", third_breaks)
    v = verify(LAYOUT, motion="excite", duration=8.0, rate=50.0)
    assert list(v.diverged) == ["standard EKF"] and v.checked and not v.passed
    learns = {c.state for c in v.checks if c.expected}
    assert "p_z" in learns and "p_x" not in learns
    assert {c.state for c in v.checks if not c.agrees} == learns
