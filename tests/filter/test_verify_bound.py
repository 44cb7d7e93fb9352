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


def _check(**kw):
    from observa.filter.verify import Judged, StateCheck

    base = dict(state="p_z", predicted="observable", emission=None, converged=False, agrees=False,
                initial_error=0.1, final_error=0.0, sigma=0.02, sigma_wide=0.02, prior=1.0, sigma_uninformed=1e3,
                standard_converged=True, judged=Judged(0.02, 0.02, 1.0, 1e3), tier="any_motion",
                standard=Judged(0.002, 0.002, 1.0, 1e3), standard_error=0.9, standard_sigma=0.002)  # fmt: skip
    base.update(kw)
    return StateCheck(**base)


def test_a_standard_ekf_far_off_and_sure_of_a_learnt_state_has_lost_lock():
    from observa.filter.verify import Judged, lost_lock

    assert lost_lock(_check())  # 450 of its σ off, its σ 10x below the bound's
    # as sure as the bound and 15 of that σ off: lost too (random:61:21's v_x ended 57 of its σ off)
    assert lost_lock(_check(standard=Judged(0.02, 0.02, 1.0, 1e3), standard_sigma=0.02, standard_error=0.3))
    # 4 of its σ off: an unlucky run, not a lost lock
    assert not lost_lock(_check(standard=Judged(0.02, 0.02, 1.0, 1e3), standard_sigma=0.02, standard_error=0.08))
    # sure of itself but near the truth: inconsistent, not lost
    assert not lost_lock(_check(standard_error=0.01))
    # a state the bound does not learn is false confidence, never a restart
    assert not lost_lock(_check(judged=Judged(0.9, 2.8, 1.0, 1e3), sigma=0.9))


def test_a_lost_lock_is_run_again_nearer_the_truth_and_says_so(monkeypatch):
    """random:23 trial 3 (twist, DVLs, biased accelerometer, GNSS under flip): the standard
    EKF loses lock on v_y from the drawn start; verify restarts it and agrees.  Without the
    restart (lost_lock never true) the same run disagrees: the rule is wired, not just defined."""
    import sys
    from pathlib import Path

    import observa.filter.verify as V

    sys.path.insert(0, str(Path(__file__).parents[2] / "bench"))
    from verify_sweep import random_layouts

    lay, motion, seed = list(random_layouts(23, 4))[3]
    restarted = V.verify(lay, motion, seed=seed)
    assert restarted.restarted and restarted.passed
    monkeypatch.setattr(V, "lost_lock", lambda c: False)
    plain = V.verify(lay, motion, seed=seed)
    assert not plain.restarted and "v_y" in [c.state for c in plain.checks if not c.agrees]


def test_a_restart_keeps_what_the_drawn_start_showed():
    """After a restart the drawn start's false confidence stays reported beside the
    nearer start's, in state order; a lock lost again is said and is no agreement."""
    import numpy as np

    from observa.filter.verify import Judged, VerifyReport

    sure = dict(standard_converged=True, judged=Judged(0.9, 2.8, 1.0, 1e3), sigma=0.9, agrees=True)
    checks = (_check(state="yaw", **sure), _check(state="v_x", standard_converged=False, agrees=True),
              _check(state="pitch"))  # fmt: skip
    r = VerifyReport("l", "flip", 1.0, 10.0, 0, checks, np.zeros(1), np.zeros((1, 3)), np.zeros((1, 3)),
                     lost_lock=("pitch",), lost_lock_again=("pitch",), drawn_false_confidence=("v_x",))  # fmt: skip
    assert r.restarted and r.false_confidence == ("yaw", "v_x") and not r.passed
    assert VerifyReport("l", "flip", 1.0, 10.0, 0, checks[:2], np.zeros(1), np.zeros((1, 2)),
                        np.zeros((1, 2))).restarted is False  # fmt: skip


def test_a_standard_ekf_that_runs_away_while_finite_is_diverged(monkeypatch):
    """A standard EKF whose final error runs to a million of what a filter reading nothing
    could be off by, its numbers finite (random:59:7, a camera seeing everything in front,
    did: tangents of 10^3 as its landmarks passed 90 degrees off axis; with a field of view,
    and no reading its own estimate puts out of view, it no longer does): verify names it
    with the reason and judges it on, to the end: far off every state the bound learns, it
    learnt none of them (exit 1); the others agree."""
    import observa.filter.verify as verify_module
    from dataclasses import replace

    real = verify_module.run_filter
    calls = []

    def third_runs_away(*args, **kwargs):
        run = real(*args, **kwargs)
        calls.append(run)
        if len(calls) in (3, 5):  # narrow, wide, standard (and the restart's): the default prior's
            errors = run.errors.copy()
            errors[-1] *= 1e6
            return replace(run, errors=errors)
        return run

    monkeypatch.setattr(verify_module, "run_filter", third_runs_away)
    lay = layout({"type": "accelerometer", "position": [0, 0, 0]}, {"type": "gyroscope"},
                 {"type": "depth", "position": [0, 0, 0]})  # fmt: skip
    r = verify_module.verify(lay, "excite", duration=4.0, rate=50.0)
    assert "standard EKF" in r.diverged and "ran away" in r.reasons["standard EKF"]
    assert r.ran_away == ("standard EKF",) and r.checked and r.restarted and r.lost_lock_again
    # judged on: far off every state the bound learns, it learnt none of them; what the bound does not learn agrees
    learns = {c.state for c in r.checks if c.expected}
    assert learns and not any(checks_of(r)[s].converged for s in learns)
    assert {c.state for c in r.checks if not c.agrees} <= learns and not r.passed
    assert "p_x" not in learns and checks_of(r)["p_x"].agrees


def checks_of(r) -> dict:
    return {c.state: c for c in r.checks}