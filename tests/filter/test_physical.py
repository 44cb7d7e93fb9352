"""Physical states: the feature map, the motion model, the local and dynamic
views, the simulator's closed forms, the filter and verify."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from observa.filter.ekf import ideal_transition, run_filter
from observa.model.kinematics import rotation_zyx_rad, zyx_angles
from observa.layout import load_layout
from observa.model.physical import PhysicalModel, euler_to_body, motion_step, random_state
from observa.filter.simulate import Motion, gravity_world, record
from observa.filter.stochastic import prior_sigma
from observa.filter.verify import verify
from observa.analysis.views import analyze as analyze_view

from helpers import layout, run_cli

LAYOUTS = Path(__file__).parents[2] / "layouts"
ROBOSUB = load_layout(LAYOUTS / "robosub.toml")


def test_measurement_jacobian_matches_finite_differences():
    model = PhysicalModel.of(ROBOSUB)
    x = random_state(model, 3)
    eps = 1e-6
    fd = np.array([(model.h(x + eps * e) - model.h(x - eps * e)) / (2 * eps) for e in np.eye(len(x))]).T
    assert np.abs(model.jacobian(x) - fd).max() < 1e-7


@pytest.mark.parametrize("scheme", ["midpoint", "euler"])
def test_motion_jacobian_is_exact(scheme):
    x = random_state(PhysicalModel.of(ROBOSUB), 5)
    eps = 1e-6
    _, F = motion_step(x, 0.1, scheme)
    fd = np.array([(motion_step(x + eps * e, 0.1, scheme)[0] - motion_step(x - eps * e, 0.1, scheme)[0]) / (2 * eps)
                   for e in np.eye(len(x))]).T  # fmt: skip
    assert np.abs(F - fd).max() < 1e-8


def test_a_world_rotation_is_an_exact_symmetry_of_the_step():
    """Turning the whole trajectory by Q commutes with the step: no
    discretisation error can make heading look observable."""
    x = random_state(PhysicalModel.of(ROBOSUB), 2)
    Q = rotation_zyx_rad(0.0, 0.0, 0.7)
    turned = x.copy()
    turned[9:12] = zyx_angles(Q @ rotation_zyx_rad(*x[9:12]))
    a, b = motion_step(x, 0.1)[0], motion_step(turned, 0.1)[0]
    assert np.allclose(rotation_zyx_rad(*b[9:12]), Q @ rotation_zyx_rad(*a[9:12]), atol=1e-12)


def test_simulated_readings_match_the_model_to_the_noise():
    rec = record(ROBOSUB, Motion.named("excite", 1), 10.0, 50.0, seed=1)
    model = PhysicalModel.of(ROBOSUB)
    residual = np.array([rec.readings[k] - model.h(rec.truth[k]) for k in range(len(rec.times))])
    assert np.all(np.abs(residual.mean(axis=0)) < 0.2 * rec.noise)
    assert np.all(np.abs(residual.std(axis=0) / rec.noise - 1) < 0.15)


def test_simulator_at_rest_and_in_free_fall():
    acc = layout({"type": "accelerometer", "position": [0.3, -0.2, 0.1]}, {"type": "gyroscope"})
    still = Motion.named("still", 4)
    rec = record(acc, still, 1.0, 20.0)
    R = rotation_zyx_rad(*still.coordinates(0.0)[3:])
    # averages over 21 samples: the noise (0.02 and 1e-3) shrinks well inside the tolerances
    assert np.allclose(rec.readings[:, :3].mean(axis=0), R.T @ [0, 0, 9.80665], atol=0.02)  # +g, world up
    assert np.allclose(rec.readings[:, 3:].mean(axis=0), 0.0, atol=1e-3)
    # free fall: world acceleration equals gravity, the accelerometer feels nothing
    fall = Motion(np.zeros((6, 1)), np.zeros((6, 1)), np.zeros((6, 1)), np.zeros(6))

    class Falling(Motion):
        def coordinates_many(self, t):
            out = np.zeros((len(t), 6))
            out[:, 2] = -0.5 * 9.80665 * np.asarray(t) ** 2
            return out

    rec = record(acc, Falling(fall.amplitudes, fall.frequencies, fall.phases, fall.offsets), 1.0, 20.0)
    assert np.abs(rec.readings[:, :3]).mean() < 0.03  # only the noise (0.02)
    assert np.allclose(rec.truth[:, 6:9], gravity_world("FLU", 9.80665), atol=1e-6)


def test_local_view_robosub_and_the_w_equals_zero_drop():
    r = analyze_view(ROBOSUB, "local")
    assert r.rank == 16 and r.unseen == ("p_x", "p_y", "v_x", "v_y", "v_z")
    assert [d["at"] for d in r.rank_drops] == ["w = 0 (not rotating)"]
    assert r.rank_drops[0]["lost"] == ["w_x", "w_y", "w_z", "b_gyro_x", "b_gyro_y", "b_gyro_z"]


def test_three_depth_sensors_fix_depth_roll_pitch_locally():
    r = analyze_view(load_layout(LAYOUTS / "depth3.toml"), "local")
    assert r.observable == ("p_z", "roll", "pitch")


def test_dynamic_view_what_time_adds_and_what_it_never_does():
    r = analyze_view(ROBOSUB, "dynamic")
    assert r.rank == 17 and r.never == ("p_x", "p_y", "v_x", "v_y")
    assert r.only_over_time == ("v_z",)
    gm = analyze_view(load_layout(LAYOUTS / "gyroscope_magnetometer.toml"), "dynamic")
    assert set(gm.only_over_time) >= {"b_gyro_x", "b_gyro_y", "b_gyro_z"}
    assert gm.confounded == (("roll", "pitch", "yaw"),)  # the field alone leaves a turn about itself


def test_dynamic_view_accelerometers_cannot_deliver_tilt():
    r = analyze_view(load_layout(LAYOUTS / "accelerometers4_full.toml"), "dynamic")
    assert r.confounded == (("a_x", "a_y", "a_z", "roll", "pitch", "yaw"),)


def test_depth_sensors_over_time_do_not_see_the_vertical_rate():
    r = analyze_view(load_layout(LAYOUTS / "depth4.toml"), "dynamic")
    assert r.observable == ("p_z", "v_z", "a_z", "roll", "pitch")
    assert r.confounded == (("w_x", "w_y", "w_z", "alpha_x", "alpha_y", "alpha_z"),)


def test_filter_covariance_stays_symmetric_positive_definite():
    model = PhysicalModel.of(ROBOSUB)
    rec = record(ROBOSUB, Motion.named("excite", 2), 5.0, 50.0, seed=2)
    sigma0 = prior_sigma(model)
    run = run_filter(model, rec.times, rec.readings, rec.noise, rec.truth, rec.truth[0] + 0.5 * sigma0,
                     np.diag(sigma0**2))  # fmt: skip
    assert run.diverged_at is None and np.all(np.isfinite(run.sigmas)) and np.all(run.sigmas >= 0)
    # consistent on the observable states: errors mostly inside 3 sigma over the second half
    late = slice(len(rec.times) // 2, None)
    j = [model.states.index(s) for s in ("p_z", "roll", "pitch", "yaw", "b_gyro_x")]
    assert np.mean(np.abs(run.errors[late][:, j]) <= 3 * run.sigmas[late][:, j]) > 0.95


@pytest.mark.slow
@pytest.mark.parametrize("name", ["robosub", "gyroscopes_bias", "gyroscope_magnetometer", "depth3", "depth4",
                                  "accelerometers_magnetometer", "accelerometers4_full"])  # fmt: skip
def test_verify_agrees_with_the_dynamic_view(name):
    r = verify(load_layout(LAYOUTS / f"{name}.toml"), duration=20, rate=50)
    assert r.passed, [c.state for c in r.checks if not c.agrees]


@pytest.mark.slow
def test_verify_reports_the_standard_ekf_false_confidence():
    """Judged like the ideal filter (along the hidden direction, prior widened
    too): the standard EKF turns heading about the field, and tilt from
    accelerometers, into false information; three biased gyroscopes'
    w + b combination is prior-level in both filters, so no false confidence."""
    r = verify(load_layout(LAYOUTS / "gyroscope_magnetometer.toml"), duration=20, rate=50)
    assert r.false_confidence == ("roll", "pitch", "yaw")
    r = verify(load_layout(LAYOUTS / "accelerometers4_full.toml"))  # a minute at 100 Hz, the default
    assert r.passed and r.false_confidence == ("a_x", "a_y", "a_z", "roll", "pitch", "yaw")
    assert verify(load_layout(LAYOUTS / "gyroscopes_bias.toml"), duration=20, rate=50).false_confidence == ()


def _world_rotation(x, t, e, g):
    """The direction in which turning the whole trajectory about ``e`` moves
    the ideal filter's state (``a - g``, ``v - g t`` and ``p - g t^2/2`` turn,
    the attitude's error ``dtheta = e`` in world axes, and the frame the
    noise is held in with it; the body-frame rates do not)."""
    n = np.zeros(len(x) + 3)
    n[0:3] = np.cross(e, x[0:3] - g * t**2 / 2)
    n[3:6] = np.cross(e, x[3:6] - g * t)
    n[6:9] = np.cross(e, x[6:9] - g)
    n[9:12] = n[-3:] = e
    return n


def test_ideal_filter_keeps_the_rotation_symmetries():
    """Accelerometers cannot tell a trajectory from the same one turned about
    any axis (a, v, p and the attitude turn together); nothing that reads
    only positions can tell the attitude turned alone.  The ideal filter's
    linearisation must keep both: F maps each direction at one sample to
    the direction at the next, and H does not see it.  Linearised with the
    process noise fixed in the world frame, the first broke (0.02 per step
    in a, and the filter "learnt" tilt); held in the body frame, the second
    (the attitude's error leaked into a, and a GNSS's position bound grew
    twelve-fold between fixes)."""
    from observa.model import kernels

    lay = load_layout(LAYOUTS / "accelerometers4_full.toml")
    model = PhysicalModel.of(lay)
    rec = record(lay, Motion.named("excite", 0), 5.0, 100.0, seed=0)
    g = gravity_world(lay.frame, lay.gravity)
    for k in (1, 200, 450):
        dt = rec.times[k + 1] - rec.times[k]
        _, F = ideal_transition(rec.truth[k], rec.truth[k + 1], dt)
        H = np.hstack([model.jacobian(rec.truth[k]), np.zeros((len(model.measurements), 3))])
        H[:, 9:12] = H[:, 9:12] @ np.linalg.inv(rotation_zyx_rad(*rec.truth[k, 9:12]) @
                                                 euler_to_body(*rec.truth[k, 9:11]))  # fmt: skip
        body = kernels.error_ideal_transition(rec.truth[k], rec.truth[k + 1], dt)[1]
        for e in np.eye(3):
            now, later = (_world_rotation(rec.truth[j], rec.times[j], e, g) for j in (k, k + 1))
            assert np.abs(F @ now - later).max() < 1e-9
            assert np.abs(H @ now).max() < 1e-9
            plain = F.copy()
            plain[:9, -3:] = 0.0  # the noise fixed in the world
            assert np.abs(plain @ now - later).max() > 1e-4  # the naive linearisation breaks it
            alone = np.zeros(len(F))
            alone[9:12] = e  # the attitude turned alone
            assert np.abs(F @ alone - alone).max() < 1e-12
            assert np.abs(body @ alone[:-3] - alone[:-3]).max() > 1e-4  # held in the body frame it leaked


@pytest.mark.slow
def test_verify_on_accelerometers_exits_0_with_attitude_confounded():
    result = run_cli("verify", str(LAYOUTS / "accelerometers_magnetometer.toml"), "--duration", "20",
                     "--rate", "50", "--json")  # fmt: skip
    assert result.returncode == 0, result.stdout
    data = json.loads(result.stdout)
    rows = {s["state"]: s for s in data["states"]}
    for s in ("a_x", "a_y", "a_z", "roll", "pitch", "yaw"):
        assert rows[s]["predicted"] == "confounded" and not rows[s]["converged"]
    for s in ("w_x", "w_y", "w_z", "alpha_x", "alpha_y", "alpha_z"):
        assert rows[s]["predicted"] == "observable" and rows[s]["converged"]


@pytest.mark.slow
def test_verify_cli_contract_and_errors(tmp_path):
    ok = run_cli("verify", str(LAYOUTS / "depth4.toml"), "--duration", "20", "--rate", "50", "--json")
    assert ok.returncode == 0
    data = json.loads(ok.stdout)
    assert data["view"] == "dynamic" and data["agreement"] == 1.0
    assert set(data["states"][0]) >= {"state", "predicted", "converged", "agrees", "initial_error",
                                      "final_error", "sigma"}  # fmt: skip
    still = run_cli("verify", str(LAYOUTS / "gyroscope_zero_rate.toml"))
    assert still.returncode == 2 and "verify it with the still motion" in still.stderr


def test_rank_views_in_the_cli():
    data = json.loads(run_cli("rank", str(LAYOUTS / "robosub.toml"), "--view", "dynamic", "--json").stdout)
    assert (data["view"], data["rank"], data["never"]) == ("dynamic", 17, ["p_x", "p_y", "v_x", "v_y"])
    drop = run_cli("rank", str(LAYOUTS / "robosub.toml"), "--view", "local", "--at", "w_x=0,w_y=0,w_z=0", "--quiet")
    assert drop.stdout == "Palouse RoboSub: rank 13 of 21 states (local view); at a generic operating point 16\n"
    bad = run_cli("rank", str(LAYOUTS / "robosub.toml"), "--view", "local", "--at", "rol=3")
    assert bad.returncode == 2 and "did you mean 'roll'?" in bad.stderr


def test_mirror_attitude_of_three_depth_sensors_and_not_of_four():
    from observa.analysis.ambiguity import find_ambiguities

    three = load_layout(LAYOUTS / "depth3.toml")
    found = find_ambiguities(three, analyze_view(three, "local").observable)
    assert len(found) == 1 and found[0].differs_in == ("p_z", "attitude")
    four = load_layout(LAYOUTS / "depth4.toml")
    assert find_ambiguities(four, analyze_view(four, "local").observable) == ()


def test_accelerometers_cannot_tell_the_sign_of_the_rates():
    from observa.analysis.ambiguity import find_ambiguities

    lay = load_layout(LAYOUTS / "accelerometers4_full.toml")
    r = analyze_view(lay, "local")
    found = find_ambiguities(lay, r.observable)
    assert len(found) == 1 and found[0].differs_in == ("w_x", "w_y", "w_z")
    w = np.array([r.operating_point[s] for s in ("w_x", "w_y", "w_z")])
    assert np.allclose([found[0].state[s] for s in ("w_x", "w_y", "w_z")], -w, atol=1e-6)


def test_ambiguities_in_the_cli():
    out = run_cli("rank", str(LAYOUTS / "depth3.toml"), "--view", "local", "--ambiguities").stdout
    assert "global ambiguity: the same readings with a different p_z, attitude" in out
    data = json.loads(run_cli("rank", str(LAYOUTS / "depth4.toml"), "--view", "local", "--ambiguities",
                              "--json").stdout)  # fmt: skip
    assert data["ambiguities"] == []


@settings(max_examples=8, deadline=None)
@given(st.integers(0, 10_000), st.sampled_from(["robosub", "gyroscope_magnetometer", "depth3"]))
def test_filter_covariance_is_symmetric_positive_semidefinite(seed, name):
    from observa.filter.ekf import ekf_predict, ekf_update, process_noise

    lay = load_layout(LAYOUTS / f"{name}.toml")
    model = PhysicalModel.of(lay)
    rec = record(lay, Motion.named("tumble", seed), 2.0, 20.0, seed=seed)
    sigma0 = prior_sigma(model)
    x, P = rec.truth[0] + sigma0 * 0.3, np.diag(sigma0**2)
    Rn, Q = np.diag(rec.noise**2), process_noise(model.states, 0.05)
    for k in range(len(rec.times)):
        if k:
            x, P = ekf_predict(x, P, 0.05, Q, model)
        x, P, _ = ekf_update(x, P, rec.readings[k], Rn, model)
        assert np.array_equal(P, P.T)
        assert np.linalg.eigvalsh(P).min() >= -1e-12 * np.abs(P).max()


def test_verify_plot_errors_are_exit_2(tmp_path):
    result = run_cli("verify", str(LAYOUTS / "depth4.toml"), "--duration", "2", "--rate", "20",
                     "--plot", str(tmp_path / "missing" / "run.png"))  # fmt: skip
    assert result.returncode == 2 and "Traceback" not in result.stderr
    # without the plot extra the message says how to get it; with it, which folder is missing
    assert ("needs matplotlib: pip install matplotlib" in result.stderr
            or f"no folder {tmp_path / 'missing'}" in result.stderr)  # fmt: skip


@pytest.mark.parametrize("name", ["robosub", "depth3"])
def test_compiled_filter_matches_the_numpy_reference(name):
    """The compiled loop (observa.filter.loop: a square root of P, Potter's
    scalar updates) against a plain loop over the numpy functions
    ekf_predict / ekf_update (P itself, the batch Joseph update with an
    inverse): the same filter to rounding."""
    from observa.filter.ekf import ekf_predict, ekf_update

    lay = load_layout(LAYOUTS / f"{name}.toml")
    model = PhysicalModel.of(lay)
    rec = record(lay, Motion.named("excite", 1), 3.0, 50.0, seed=1)
    sigma0 = prior_sigma(model)
    x0, P0 = rec.truth[0] + 0.5 * sigma0, np.diag(sigma0**2)
    run = run_filter(model, rec.times, rec.readings, rec.noise, rec.truth, x0, P0)
    x, P = x0, P0
    Rn = np.diag(rec.noise**2)
    for k in range(len(rec.times)):
        if k:  # Q at the rotation after the step: the attitude chain's noise is the body's
            x, P = ekf_predict(x, P, rec.times[k] - rec.times[k - 1], None, model)
        x, P, _ = ekf_update(x, P, rec.readings[k], Rn, model)
        assert np.allclose(run.estimates[k], x, rtol=1e-7, atol=1e-9)
        assert np.allclose(run.sigmas[k], np.sqrt(np.diag(P)), rtol=1e-7, atol=1e-12)


def test_dynamic_view_along_a_tumbling_window_keeps_yaw_hidden_from_accelerometers():
    """At this tumbling start (rates up to 1.4 rad/s, alpha 3.5 rad/s^2)
    projecting the inputs out of the observability matrix and equilibrating
    the remainder made four accelerometers 'observe' a and the attitude."""
    lay = load_layout(LAYOUTS / "accelerometers4_full.toml")
    rec = record(lay, Motion.named("tumble", 3), 1.0, 100.0, seed=3)
    r = analyze_view(lay, "dynamic", x=rec.truth[0])
    assert r.rank == 9
    assert r.observable == ("w_x", "w_y", "w_z", "alpha_x", "alpha_y", "alpha_z")
    assert not {"a_x", "a_y", "a_z", "roll", "pitch", "yaw"} & set(r.observable + r.unseen)  # confounded


@pytest.mark.slow
def test_verify_judges_a_confounded_state_along_its_hidden_direction():
    """Depth sensors never see the rate about the vertical.  At the end of
    this tumble the vertical lies almost along the body's y-z plane, so the
    hidden direction barely moves w_x and the filter's own sigma of w_x looks
    learnt; along the hidden direction it has learnt nothing."""
    r = verify(load_layout(LAYOUTS / "depth4.toml"), motion="tumble", seed=4)
    assert r.passed, [c.state for c in r.checks if not c.agrees]
    w_x = next(c for c in r.checks if c.state == "w_x")
    assert w_x.predicted == "confounded" and not w_x.converged
    assert w_x.sigma <= 0.3 * min(w_x.prior, w_x.sigma_uninformed)  # the marginal alone would say "learnt"
    assert {"w_x", "w_y", "w_z"} <= set(w_x.hidden) and not w_x.judged.learnt


def test_a_diverged_run_says_where_and_json_stays_strict(capsys):
    from observa.render.terminal import print_json

    model = PhysicalModel.of(load_layout(LAYOUTS / "depth3.toml"))
    rec = record(model.layout, Motion.named("excite", 0), 1.0, 20.0, seed=0)
    readings = rec.readings.copy()
    readings[5, 0] = 1e308  # a broken sample (a NaN would be a missing one, skipped)
    sigma0 = prior_sigma(model)
    run = run_filter(model, rec.times, readings, rec.noise, rec.truth, rec.truth[0], np.diag(sigma0**2))
    assert run.diverged_at == rec.times[5]
    assert np.isnan(run.estimates[5:]).all() and np.isfinite(run.estimates[:5]).all()
    assert np.isinf(run.covariance).all()
    print_json({"sigma": float(run.sigmas[-1, 0]), "ok": [1.0, float("nan")]})
    assert json.loads(capsys.readouterr().out) == {"ok": [1.0, None], "sigma": None}


def test_minimum_layout_in_the_local_and_dynamic_views():
    depth4 = str(LAYOUTS / "depth4.toml")
    for view, rank, unresolved in (("emission", 4, 6), ("local", 3, 15), ("dynamic", 9, 9)):
        data = json.loads(run_cli("minimum", depth4, "--view", view, "--json").stdout)
        assert (data["view"], data["generic_rank"], data["deficiency"]) == (view, rank, unresolved)
        spare = [] if view == "emission" else ["depth4"]  # the page's four; locally three (and a mirror)
        assert data["types"] == [{"sensor": "depth", "count": 4, "minimum": 4 - len(spare), "spare": spare}]
    human = run_cli("minimum", depth4, "--view", "local")
    assert human.returncode == 0 and "global ambiguity" in human.stdout
    bad = run_cli("minimum", depth4, "--view", "local", "--centripetal", "diagonal")
    assert bad.returncode == 2 and "the local view is the full physics" in bad.stderr


def test_process_noise_is_the_integrated_white_jerk_model():
    """Q against a quadrature of the continuous model: for each axis the chain
    (p, v, a) driven by white jerk of intensity q_a in the world, and the
    chain (dtheta, w, alpha) by white angular jerk of q_alpha in the body
    (dtheta in world axes: its rows turned by the rotation R after the step);
    Q = q * integral of e^{As} g g^T e^{A^T s} ds, plus the floor."""
    from observa.filter.ekf import PROCESS, process_noise
    from observa.filter.stochastic import bias_intensities

    model = PhysicalModel.of(load_layout(LAYOUTS / "gyroscopes_bias.toml"))
    dt = 0.05
    R = rotation_zyx_rad(0.3, -0.5, 1.1)
    Q = process_noise(model.states, dt, bias=bias_intensities(model), rotation=R)
    s = (np.arange(20_000) + 0.5) * (dt / 20_000)  # midpoint rule
    chain = np.stack([s**2 / 2, s, np.ones_like(s)])  # e^{As} g for x'=v, v'=a, a'=noise
    gram = (chain @ chain.T) * (dt / 20_000)
    floor = PROCESS["floor"] * dt
    for axis in "xyz":
        idx = [model.states.index(f"{k}_{axis}") for k in ("p", "v", "a")]
        assert np.allclose(Q[np.ix_(idx, idx)], PROCESS["a"] * gram + floor * np.eye(3), rtol=1e-6, atol=0)
    rot = list(range(9, 18))
    T = np.eye(9)
    T[:3, :3] = R
    want = T @ np.kron(PROCESS["alpha"] * gram, np.eye(3)) @ T.T + floor * np.eye(9)
    assert np.allclose(Q[np.ix_(rot, rot)], want, rtol=1e-6, atol=1e-9 * np.abs(want).max())
    # each bias its kind's drift in its own unit (a gyroscope: 2e-8 (rad/s)^2/s), no floor
    biases = [j for j, name in enumerate(model.states) if name.startswith("b_")]
    assert biases and np.allclose(np.diag(Q)[biases], 2e-8 * dt, rtol=1e-12)
    off = Q.copy()
    off[np.ix_(rot, rot)] = 0.0
    for j in range(len(Q)):  # nothing else couples different axes or kinds
        off[j, j] = 0.0
    assert np.count_nonzero(off) == 3 * 6


def test_physical_views_say_where_they_differ_from_the_page_model():
    out = run_cli("rank", str(LAYOUTS / "depth3.toml"), "--view", "local")
    assert out.returncode == 0
    said = " ".join(out.stdout.split())  # prose wraps at the terminal's width
    assert "differs from the emission view" in said and "observable here, confounded there: p_z" in said
    assert "--ambiguities looks for one" in said
    data = json.loads(run_cli("rank", str(LAYOUTS / "depth3.toml"), "--view", "local", "--json").stdout)
    assert data["emission_differs"] == [{"state": "p_z", "here": "observable", "emission": "confounded"}]
    data = json.loads(run_cli("rank", str(LAYOUTS / "depth4.toml"), "--view", "local", "--json").stdout)
    assert data["emission_differs"] == []  # four non-coplanar sensors: p_z in both


@pytest.mark.slow
def test_a_cold_cache_says_once_that_it_compiles(tmp_path):
    """A first dynamic view (an empty numba cache) says on stderr that it
    compiles; the next run says nothing; --json stdout stays JSON either way.
    (The view's one kernel, the measurement function: the filter's take four
    times longer to compile and go through the same compile_ahead.)"""
    import os
    import subprocess
    import sys

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}

    def observa(*args):
        return subprocess.run([sys.executable, "-m", "observa", *args], capture_output=True, text=True, env=env)

    args = ("rank", str(LAYOUTS / "depth4.toml"), "--view", "dynamic", "--json")
    cold = observa(*args)
    assert cold.returncode == 0, cold.stderr
    notices = [line for line in cold.stderr.splitlines() if "compiling" in line]
    assert notices == ["observa: compiling the physical model once for this installation (about 2 s)..."], cold.stderr
    assert json.loads(cold.stdout)["view"] == "dynamic"
    warm = observa(*args)
    assert warm.returncode == 0 and "compiling" not in warm.stderr and json.loads(warm.stdout) == json.loads(cold.stdout)
