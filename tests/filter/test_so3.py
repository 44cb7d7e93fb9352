"""The attitude as an error state on SO(3): the filter passes pitch +-90 degrees."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from observa.filter.ekf import _exp, run_filter
from observa.filter.simulate import Motion, record
from observa.filter.stochastic import prior_sigma, process_model
from observa.filter.verify import verify
from observa.layout import load_layout
from observa.model import kernels
from observa.model.kinematics import rotation_zyx_array, rotation_zyx_rad
from observa.model.kinematics import zyx_angles
from observa.model.physical import PhysicalModel, random_state

LAYOUTS = Path(__file__).parents[2] / "layouts"
ROBOSUB = load_layout(LAYOUTS / "robosub.toml")


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_the_flip_passes_pitch_90_and_ends_level(seed):
    rec = record(ROBOSUB, Motion.named("flip", seed), 20.0, 50.0, seed=seed)
    R = rotation_zyx_array(*rec.truth[:, 9:12].T)
    pitch = np.degrees(-np.arcsin(np.clip(R[:, 2, 0], -1, 1)))  # of the rotation, not of the coordinates
    assert np.abs(pitch).max() >= 89.0
    assert np.abs(pitch[-1]) < 45.0  # the run ends away from the chart's singularity


def _near_90(model):
    x = random_state(model, 4)
    x[10] = np.radians(89.999)
    return x


def test_error_state_measurement_jacobian_at_pitch_90():
    """``dh/d(dtheta)`` from R's entries and ``R^T a``, against differences of
    ``h`` at ``Exp(dtheta) R`` (computed from ``R``: the angles' chart is
    singular here); ``h`` from ``R`` is the model's ``h`` at its angles."""
    model = PhysicalModel.of(ROBOSUB)
    x = _near_90(model)
    R = rotation_zyx_rad(*x[9:12])
    He, Hb = model.linear_rows
    h, H = kernels.error_h_and_jacobian(x, np.ascontiguousarray(R.ravel()), He, Hb)
    assert np.allclose(h, model.h(x), atol=1e-9)
    eps = 1e-6

    def h_at(d):
        Rd = _exp(d[9:12]) @ R
        y = x + d
        y[9:12] = zyx_angles(Rd)
        return kernels.error_h_and_jacobian(y, np.ascontiguousarray(Rd.ravel()), He, Hb)[0]

    fd = np.array([(h_at(eps * e) - h_at(-eps * e)) / (2 * eps) for e in np.eye(len(x))]).T
    assert np.abs(H - fd).max() < 1e-6


def test_error_state_motion_jacobian_at_pitch_90():
    model = PhysicalModel.of(ROBOSUB)
    x = _near_90(model)
    R = rotation_zyx_rad(*x[9:12])
    dt, eps = 0.1, 1e-6
    new, R1, F = kernels.error_motion_step(x, np.ascontiguousarray(R.ravel()), dt)
    R1 = R1.reshape(3, 3)

    def step(d):
        y = x + d
        y[9:12] = x[9:12]
        out, Rn, _ = kernels.error_motion_step(y, np.ascontiguousarray((_exp(d[9:12]) @ R).ravel()), dt)
        err = out - new
        Rd = Rn.reshape(3, 3) @ R1.T
        err[9:12] = 0.5 * np.array([Rd[2, 1] - Rd[1, 2], Rd[0, 2] - Rd[2, 0], Rd[1, 0] - Rd[0, 1]])
        return err

    fd = np.array([(step(eps * e) - step(-eps * e)) / (2 * eps) for e in np.eye(len(x))]).T
    assert np.abs(F - fd).max() < 1e-6


@pytest.mark.parametrize("ideal", [True, False])
def test_the_filter_keeps_its_attitude_through_pitch_90(ideal):
    """Robosub observes the attitude: through the flip its error stays at a
    fraction of a degree (an Euler-chart filter divides by cos(pitch) there)."""
    model = PhysicalModel.of(ROBOSUB)
    rec = record(ROBOSUB, Motion.named("flip", 0), 20.0, 100.0, seed=0)
    s0 = prior_sigma(model)
    run = run_filter(model, rec.times, rec.readings, rec.noise, rec.truth, rec.truth[0] + 0.5 * s0, np.diag(s0**2),
                     process_model(ROBOSUB), ideal=ideal)  # fmt: skip
    assert run.diverged_at is None
    Rt, Re = (rotation_zyx_array(*a[:, 9:12].T) for a in (rec.truth, run.estimates))
    D = np.einsum("tji,tjk->tik", Rt, Re)
    angle = np.degrees(np.arccos(np.clip((np.trace(D, axis1=1, axis2=2) - 1) / 2, -1, 1)))
    pitch = np.degrees(-np.arcsin(np.clip(Rt[:, 2, 0], -1, 1)))
    near = np.abs(pitch) > 85
    assert near.sum() > 50 and angle[near].max() < 1.0
    assert np.abs(run.errors[-1, 9:12]).max() < np.radians(1.0)  # in the principal chart, at the end


@pytest.mark.parametrize("name", ["robosub", "gyroscope_magnetometer"])
def test_verify_passes_with_the_flip(name):
    r = verify(load_layout(LAYOUTS / f"{name}.toml"), motion="flip", duration=20, rate=50)
    assert r.passed, [c.state for c in r.checks if not c.agrees]
