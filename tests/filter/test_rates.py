"""Each sensor at its own rate, inside its windows, with correlated errors,
from a known start: facts of the bound over time a wrong schedule, a wrong
augmentation or a wrong prior would break."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from helpers import layout, run_cli
from observa.errors import InputError, LayoutError
from observa.filter.bound import bound_over_time
from observa.filter.schedule import schedule
from observa.filter.simulate import Motion, record
from observa.filter.stochastic import PROCESS, prior_sigma
from observa.model.physical import PhysicalModel

LAYOUTS = Path(__file__).parents[2] / "layouts"
AUV = [{"type": "dvl", "name": "dvl", "position": [0.3, 0.0, 0.2], "noise": 0.003},
       {"type": "depth", "name": "depth", "position": [-0.4, 0.0, -0.1], "noise": 0.01},
       {"type": "gyroscope", "name": "gyro", "bias": True, "noise_density": 1e-4, "bias_sigma": 0.01},
       {"type": "magnetometer", "name": "mag", "bias": True, "noise": 2e-7}]  # layouts/auv.toml  # fmt: skip


def one_axis_kalman(times, read, sigma, q, floor, p0):
    """σ of x in an independent three-state Kalman recursion of one axis
    under white jerk (x, its rate, its acceleration), reading x with noise
    ``sigma`` where ``read`` says: the physics the bound must reproduce."""
    P = np.diag(np.asarray(p0, float) ** 2)
    out = []
    for k, t in enumerate(times):
        if k:
            dt = t - times[k - 1]
            F = np.array([[1, dt, dt**2 / 2], [0, 1, dt], [0, 0, 1]])
            Q = q * np.array([[dt**5 / 20, dt**4 / 8, dt**3 / 6], [dt**4 / 8, dt**3 / 3, dt**2 / 2],
                              [dt**3 / 6, dt**2 / 2, dt]]) + floor * dt * np.eye(3)  # fmt: skip
            P = F @ P @ F.T + Q
        if read[k]:
            h = np.array([1.0, 0.0, 0.0])
            K = P @ h / (h @ P @ h + sigma**2)
            P = P - np.outer(K, h @ P)
        out.append(np.sqrt(P[0, 0]))
    return np.array(out)


@pytest.mark.parametrize("hz", [1.0, 100.0])
def test_a_gnss_at_its_rate_is_a_one_axis_kalman_recursion(hz):
    """A GNSS at the body's origin reads p itself: along a cruise the bound's
    σ(p_x) is the white-jerk chain's own recursion, reading once a second or
    every step (the steps at 100 Hz either way); the attitude, which nothing
    reads, does not leak into it (held in the body frame, the step's noise
    made it 4.5 times the recursion between fixes)."""
    lay = layout({"type": "gnss", "position": [0, 0, 0], "noise_horizontal": 0.5, "rate": hz})
    b = bound_over_time(lay, "cruise", duration=20.0, rate=100.0)
    read = schedule(lay, 20.0, 100.0).mask[:, 0]
    assert read.sum() == 20 * hz + 1  # a reading when it happens, and only then
    want = one_axis_kalman(b.times, read, 0.5, PROCESS["a"] * 1.0, PROCESS["floor"], (1.0, 0.5, 3.0))
    got = b.sigma[:, b.states.index("p_x")]
    assert np.max(np.abs(got / want - 1)) < 0.02
    if hz == 1.0:  # between fixes σ grows as the chain says, and a fix pulls it down
        k = int(np.searchsorted(b.times, 10.0))
        assert got[k - 1] > 1.5 * got[k]


def test_a_correlated_error_does_not_average_down():
    """With a Gauss-Markov error of 60 s, 600 fixes in a minute are nearly
    one fix: σ(p_x) stays near the error's σ, where white errors of the
    same σ average down (a slowly moving body: a_random_walk 0.05)."""
    tables = {"type": "gnss", "position": [0, 0, 0], "noise_horizontal": 1.0, "rate": 10}
    white = bound_over_time(layout(tables, model={"a_random_walk": 0.05, "rate": 10}), "still", 60.0, 10.0)
    slow = bound_over_time(layout({**tables, "correlation_time": 60.0}, model={"a_random_walk": 0.05, "rate": 10}),
                           "still", 60.0, 10.0)  # fmt: skip
    j = white.states.index("p_x")
    assert white.sigma[-1, j] < 0.35  # 600 white fixes: the wander of p (q) limits the averaging
    assert slow.sigma[-1, j] > 0.9 and slow.sigma[-1, j] > 2.5 * white.sigma[-1, j]  # one error for the minute


def test_the_simulated_correlated_error_has_its_sigma_and_its_time():
    """The simulator's error of a correlated sensor: σ as stated, one step's
    correlation exp(-dt / tau), in place of the white noise."""
    lay = layout({"type": "depth", "position": [0, 0, 0], "noise": 0.2, "correlation_time": 0.5}, model={"rate": 10})
    rec = record(lay, Motion.named("still", 0), 300.0, 10.0, seed=4)
    e = rec.correlated[:, 0]
    assert np.allclose(rec.readings[:, 0] - rec.truth[:, 2], e, atol=1e-9)  # depth reads p_z + its error only
    assert e.std() == pytest.approx(0.2, rel=0.1)
    assert np.corrcoef(e[1:], e[:-1])[0, 1] == pytest.approx(np.exp(-0.1 / 0.5), abs=0.03)


def test_an_auv_from_a_known_start_shows_its_drift():
    """From a known start (1 cm) the dead-reckoning drift is the figure: σ of
    the horizontal position grows as a power of t, given as a share of the
    distance cruised; from the default 1 m prior the prior hides it."""
    known = bound_over_time(layout(*AUV, prior={"p_x": 0.01, "p_y": 0.01}), "cruise", 60.0, 20.0)
    default = bound_over_time(layout(*AUV), "cruise", 60.0, 20.0)
    j = known.states.index("p_y")
    assert known.prior[j] == 0.01 and default.prior[j] == 1.0
    assert known.sigma[-1, j] < 0.2 * default.sigma[-1, j]
    d = known.drift["p_y"]
    assert 0.3 < d.power < 2.5 and d.rate > 0
    assert d.rate * 60.0**d.power == pytest.approx(known.sigma[-1, j], rel=0.25)  # the fit describes the run
    assert d.percent_of_distance == pytest.approx(100 * known.sigma[-1, j] / 48.0, rel=0.15)  # 0.8 m/s for 60 s
    assert "p_y" not in default.drift or default.drift["p_y"].power < d.power  # the prior dominates it there


def test_an_auv_that_surfaces_at_the_start_and_the_end():
    """GNSS while surfaced, 0-10 s and 50-60 s: σ of the horizontal position
    grows while submerged and falls after it surfaces again."""
    gnss = {"type": "gnss", "name": "gnss", "position": [0, 0, -0.3], "rate": 1, "available": [[0, 10], [50, 60]],
            "noise_horizontal": 0.3}  # fmt: skip
    b = bound_over_time(layout(*AUV, gnss), "cruise", 60.0, 20.0)
    j = b.states.index("p_y")
    at = {t: b.sigma[int(np.searchsorted(b.times, t - 1e-9)), j] for t in (10.0, 30.0, 49.95, 60.0)}
    assert at[10.0] < at[30.0] < at[49.95]
    assert at[60.0] < 0.7 * at[49.95]
    assert b.sensors["gnss"] == (1.0, ((0.0, 10.0), (50.0, 60.0)))


def test_an_accelerometer_alone_under_tumble_does_not_end_the_bound():
    """Its position and attitude grow without bound, as they should; the
    square-root recursion carries them (the covariance form stopped at
    20.5 s here, sweep seed 7:1)."""
    lay = layout({"type": "accelerometer", "position": [-0.03, 0.44, -0.36]})
    b = bound_over_time(lay, "tumble", 60.0, 100.0, seed=49)
    assert b.ended is None and np.isfinite(b.sigma).all()
    assert b.sigma[-1, b.states.index("p_x")] > 100.0


def test_prior_and_rate_reach_the_filter():
    lay = layout({"type": "gyroscope", "bias": True, "noise_density": 1e-4},
                 {"type": "depth", "position": [0, 0, 0], "noise_density": 0.01, "rate": 25},
                 prior={"yaw": 2.0, "b_gyroscope1_z": 1e-3, "p_z": 0.5})  # fmt: skip
    model = PhysicalModel.of(lay)
    sigma = dict(zip(model.states, prior_sigma(model)))
    assert sigma["yaw"] == pytest.approx(np.radians(2.0)) and sigma["b_gyroscope1_z"] == 1e-3
    assert sigma["p_z"] == 0.5 and sigma["roll"] == pytest.approx(np.radians(20.0))  # the default stays
    fast = lay.at_rate(400.0)  # --rate: a sensor without a rate reads at it, its density converted there
    assert fast.sensors[0].noise == pytest.approx(1e-4 * 20) and fast.sensors[1].noise == pytest.approx(0.01 * 5)
    plan = schedule(layout({"type": "depth", "position": [0, 0, 0], "rate": 30}), 1.0, 100.0)
    assert len(plan.times) == 101 + 31 - 11  # 30 Hz between the steps; 0.1 s, 0.2 s ... are both
    assert plan.mask[:, 0].sum() == 31 and np.all(np.diff(plan.times) > 0)


@pytest.mark.parametrize("table, key, message", [
    ({"rate": 0}, "sensors[0].rate", "must be positive"),
    ({"rate": 2e4}, "sensors[0].rate", "beyond 10000 Hz"),
    ({"available": [[5, 2]]}, "sensors[0].available[0]", "reversed"),
    ({"available": [[0, 5], [4, 8]]}, "sensors[0].available[1]", "overlaps"),
    ({"available": [[-1, 5]]}, "sensors[0].available[0][0]", "at least 0"),
    ({"correlation_time": 0}, "sensors[0].correlation_time", "must be positive"),
])  # fmt: skip
def test_bad_timing_keys_name_the_key(table, key, message):
    with pytest.raises(LayoutError) as exc:
        layout({"type": "depth", "position": [0, 0, 0], **table})
    assert f"test.toml: {key}: " in str(exc.value) and message in str(exc.value)


@pytest.mark.parametrize("prior, message", [
    ({"yawn": 1.0}, "prior.yawn: not a state of this layout; did you mean 'yaw'?"),
    ({"b_depth1": 1.0}, "prior.b_depth1: not a state of this layout"),
    ({"p_x": 0.0}, "prior.p_x: must be positive"),
])  # fmt: skip
def test_bad_priors_name_the_key(prior, message):
    with pytest.raises(LayoutError) as exc:
        layout({"type": "depth", "position": [0, 0, 0]}, prior=prior)
    assert message in str(exc.value)


def test_a_window_past_the_run_is_exit_2(tmp_path):
    with pytest.raises(InputError, match=r"sensor depth1: available\[0\] = \[0, 30\] ends after the run's 10 s"):
        bound_over_time(layout({"type": "depth", "position": [0, 0, 0], "available": [[0, 30]]}), duration=10.0)
    path = tmp_path / "late.toml"
    path.write_text('[[sensors]]\ntype = "depth"\nposition = [0, 0, 0]\navailable = [[0, 5], [20, 30]]\n')
    result = run_cli("sigma", str(path), "--duration", "10", "--rate", "20")
    assert result.returncode == 2 and "available[1] = [20, 30] ends after the run's 10 s" in result.stderr


def test_a_run_too_small_or_too_large_names_both_options():
    """The run's size is --duration × --rate: both named with their values, exit 2,
    whichever of the two limits it meets (an error's ``about``, not its wording)."""
    from helpers import run_cli

    small = run_cli("sigma", str(LAYOUTS / "depth4.toml"), "--duration", "0.01")
    large = run_cli("sigma", str(LAYOUTS / "depth4.toml"), "--duration", "1e9")
    assert small.returncode == 2 and "--duration 0.01, --rate 100: " in small.stderr
    assert large.returncode == 2 and "--duration 1e+09, --rate 100: 1e+11 samples" in large.stderr


def test_a_target_error_is_not_taken_for_the_runs_size():
    """An error whose wording holds 'sample' but is about a target keeps --target, not
    --duration/--rate (the old test of the message's wording failed this)."""
    from helpers import run_cli

    r = run_cli("sigma", str(LAYOUTS / "depth4.toml"), "--duration", "1", "--target", "samples=1")
    assert r.returncode == 2 and "--duration" not in r.stderr and "samples" in r.stderr
