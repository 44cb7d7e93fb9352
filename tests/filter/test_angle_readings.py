"""A reading that is an angle (a pose's or an orientation's roll, pitch,
yaw) enters every filter as a small angle across the half turn: yaw read as
179 degrees and predicted as -179 is 2 degrees off, not 358."""

from __future__ import annotations

import numpy as np
import pytest

from observa.filter.ekf import ekf_update, run_filter
from observa.filter.simulate import Path, record
from observa.filter.stochastic import prior_sigma, process_model
from observa.layout import layout_from_dict
from observa.model.physical import PhysicalModel, wrapped

LAYOUT = layout_from_dict({"name": "a pose and a gyroscope", "sensors": [
    {"type": "pose", "position": [0, 0, 0], "noise_attitude": 0.1}, {"type": "gyroscope"}]})  # fmt: skip


def spin(t):
    """Turning at 2 rad/s about z from yaw 170 degrees: through the half turn every 3.1 s."""
    t = np.asarray(t, float)
    out = np.zeros((len(t), 6))
    out[:, 0] = 0.3 * np.sin(0.5 * t)
    out[:, 5] = np.radians(170.0) + 2.0 * t
    return out


def test_only_a_kinds_angle_rows_wrap():
    model = PhysicalModel.of(LAYOUT)
    marks = dict(zip(model.measurements, model.angle_rows))
    assert {m for m, a in marks.items() if a} == {"pose1.roll", "pose1.pitch", "pose1.yaw"}  # not x y z, not the gyroscope
    assert wrapped(np.array([3.0, np.radians(358.0)]), np.array([0.0, 1.0]))[1] == pytest.approx(np.radians(-2.0))


def test_the_update_across_the_half_turn_moves_yaw_by_the_small_angle():
    model = PhysicalModel.of(LAYOUT)
    x = np.zeros(len(model.states))
    x[11] = np.radians(-179.0)  # the estimate; the reading says +179: 2 degrees away
    z = model.h(x)
    z[model.measurements.index("pose1.yaw")] = np.radians(179.0)
    P = np.diag(prior_sigma(model) ** 2)
    new, _, y = ekf_update(x, P, z, np.diag(model.noise**2), model)
    assert y[model.measurements.index("pose1.yaw")] == pytest.approx(np.radians(-2.0))
    assert abs(np.degrees(new[11])) > 178.0  # turned the short way, towards 179, not back through 0


@pytest.mark.parametrize("filtered", ["standard", "invariant"])
def test_an_ekf_tracks_a_spin_through_the_half_turn(filtered):
    """Read 0.1 rad apart from its prediction across the half turn, yaw's
    innovation was 2 pi off and the filter's attitude 50-77 of its σ off
    (taken unwrapped, on this seed); wrapped, within 3: the standard EKF
    and the invariant one."""
    from observa.filter.invariant import run_invariant

    run_with = run_filter if filtered == "standard" else run_invariant
    model = PhysicalModel.of(LAYOUT)
    rec = record(LAYOUT, Path(spin), 30.0, 20.0, seed=3)
    assert np.ptp(np.unwrap(rec.truth[:, 11])) > 50.0  # some ten half turns
    sigma0 = prior_sigma(model)
    run = run_with(model, rec.times, rec.readings, rec.noise, rec.truth, rec.truth[0] + 0.5 * sigma0,
                   np.diag(sigma0**2), process_model(LAYOUT))  # fmt: skip
    assert run.diverged_at is None
    half = len(rec.times) // 2
    assert (np.abs(run.errors[half:, 9:12]) < 3 * run.sigmas[half:, 9:12]).all()


def test_an_attitude_read_through_pitch_90_is_differenced_by_its_nearer_name():
    """An AHRS (all three angles) and a gyroscope under ``flip``: past pitch 90°
    the reported angles jump (roll and yaw by a half turn, pitch turns back)
    while the attitude moves a little; the filter takes the reading's other
    name (roll + π, π − pitch, yaw + π) where it is nearer its prediction.  Its
    attitude then stays within 0.12° of the truth (0.15° taking each angle
    wrapped on its own, this seed), measured as a rotation, not as angles."""
    from observa.filter.simulate import Motion
    from observa.model.kinematics import rotation_zyx_rad

    lay = layout_from_dict({"name": "an AHRS", "sensors": [{"type": "orientation"}, {"type": "gyroscope"}]})
    model = PhysicalModel.of(lay)
    assert model.attitude_rows == ((3, 4, 5),)
    rec = record(lay, Motion.named("flip", 0), 20.0, 50.0, seed=0)
    sigma0 = prior_sigma(model)
    run = run_filter(model, rec.times, rec.readings, rec.noise, rec.truth, rec.truth[0] + 0.5 * sigma0,
                     np.diag(sigma0**2), process_model(lay))  # fmt: skip
    off = [np.degrees(np.arccos(np.clip((np.trace(rotation_zyx_rad(*e).T @ rotation_zyx_rad(*t)) - 1) / 2, -1, 1)))
           for e, t in zip(run.estimates[250:, 9:12], rec.truth[250:, 9:12])]  # fmt: skip
    assert max(off) < 0.12
