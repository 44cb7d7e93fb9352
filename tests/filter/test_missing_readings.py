"""A reading that is not there (a rangefinder whose ray misses the floor
reads NaN) is no reading, and a run whose bound, or whose standard EKF
from the default prior, stopped checks nothing."""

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
    assert not v.diverged and v.checked
    p_z = next(c for c in v.checks if c.state == "p_z")
    assert p_z.predicted == "observable" and np.isfinite(p_z.sigma) and p_z.sigma < 0.05 and p_z.agrees
    # (in 8 s the standard EKF grows sure of yaw, 10° off, and ends 15 of its σ off in roll: no agreement
    # there, which the rule that counts a lock lost again as one hid; over 60 s it agrees on every state)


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
    v = verify(LAYOUT, motion="excite", duration=4.0, rate=50.0)
    assert list(v.diverged) == ["standard EKF, wide prior"] and v.agreement > 0


def test_a_standard_ekf_that_stopped_checks_nothing(monkeypatch):
    """The standard EKF from the default prior is the evidence: when it stops
    (its estimate no longer a number), no state is checked, whatever the bound
    learns, and the summary names when it stopped, not a later run's end."""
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
    v = verify(LAYOUT, motion="excite", duration=4.0, rate=50.0)
    assert list(v.diverged) == ["standard EKF"] and not v.checked and v.agreement == 0.0
    assert v.stopped_at == pytest.approx(2.0, abs=0.05)


@pytest.mark.parametrize("start_yaw, takes", [(5.0, True), (-10.0, False)])
def test_a_standard_ekf_takes_no_reading_its_estimate_puts_out_of_view(start_yaw, takes):
    """A landmark 55° off the camera's axis is in its 120° view, and read; a
    standard EKF that starts turned -10° in yaw puts it at 65°, out of view,
    where its h is a formula's and not the sensor's: it does not take the
    reading (its estimate stays where it started); turned +5°, it does."""
    from observa.filter.ekf import run_filter
    from observa.filter.simulate import Path
    from observa.filter.stochastic import prior_sigma, process_model
    from observa.model.physical import PhysicalModel

    bearing = np.radians(55.0)
    lay = layout_from_dict({"name": "camera", "sensors": [
        {"type": "landmark", "position": [0, 0, 0], "landmarks": [[4 * np.cos(bearing), 4 * np.sin(bearing), 0.0]]}]})
    model = PhysicalModel.of(lay)
    rec = record(lay, Path(lambda t: np.zeros((len(t), 6))), 0.02, 50.0, seed=1)
    assert np.isfinite(rec.readings[0]).all()  # the camera sees it
    x0 = rec.truth[0].copy()
    x0[11] = np.radians(start_yaw)
    sigma0 = prior_sigma(model)
    run = run_filter(model, rec.times, rec.readings, rec.noise, rec.truth, x0, np.diag(sigma0**2), process_model(lay))
    moved = abs(run.estimates[0, 11] - x0[11]) > 1e-6
    assert moved == takes
