"""Witnesses: two motions, run through the independent simulator, whose
readings agree while a never state differs; none for an observable state."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from helpers import layout, run_cli
from observa.analysis.views import analyze
from observa.analysis.witness import AGREE, MOVED, _Case, witness, witnesses
from observa.filter.stochastic import prior_sigma
from observa.layout import load_layout
from observa.model.physical import PhysicalModel

ROOT = Path(__file__).parents[2]
BUNDLED = sorted((ROOT / "layouts").glob("*.toml")) + sorted((ROOT / "examples/ci").glob("*.toml"))


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.stem)
def test_every_never_state_of_a_bundled_layout_has_a_witness(path):
    """Each witness is a motion b built to read as a and then simulated with
    a by finite differences of the two trajectories (no model): every
    reading agrees within 1e-3 σ, and together they move every state the
    dynamic view calls never, each by at least 1e-4 of its prior σ."""
    lay = load_layout(path)
    never = set(analyze(lay, "dynamic", compare=False).never)
    found = witnesses(lay)
    assert bool(found) == bool(never)
    moved = set()
    prior = dict(zip(PhysicalModel.of(lay).states, prior_sigma(PhysicalModel.of(lay))))
    for w in found:
        assert w.tier == "never" and w.indistinguishable, (w.state, w.max_reading_difference)
        moved |= {s for s, v in w.state_difference.items() if abs(v) >= MOVED * prior[s]}
    assert never <= moved


def test_a_state_that_is_not_hidden_gets_no_witness():
    """The control: the same solve asked to move the depth of four depth
    sensors (observable) by half its prior cannot keep their readings: the
    model's own residual stays thousands of σ away."""
    lay = load_layout(ROOT / "layouts/depth4.toml")
    model = PhysicalModel.of(lay)
    case = _Case(lay, model, 0, 0, 1.5, 50.0, prior_sigma(model))
    j = model.states.index("p_z")
    move = np.zeros(len(model.states))
    move[j] = 0.5
    from observa.analysis.witness import _guess

    _, residual = case.solve_b(j, 0.5, _guess(case.solve, model, case.x0, move))
    assert residual > 10  # the readings of four depth sensors cannot follow: tens of σ apart


def test_gnss_and_an_imu_have_no_witness_for_the_attitude():
    """Attitude is smooth_motion with GNSS, an accelerometer and a gyroscope:
    exit 1, and the special motion that hides it named."""
    w = witness(layout({"type": "gnss", "position": [0, 0, 0]}, {"type": "accelerometer", "position": [0, 0, 0]},
                       {"type": "gyroscope"}), "yaw")  # fmt: skip
    assert (w.observable, w.tier, w.a, w.b) == (True, "smooth_motion", None, None)
    assert "acceleration and angular acceleration stay constant" in w.special


def test_the_cli_answers_and_refuses():
    got = run_cli("witness", str(ROOT / "layouts/depth4.toml"), "--state", "w_x", "--json")
    assert got.returncode == 0
    data = json.loads(got.stdout)
    assert data["tier"] == "never" and data["max_reading_difference"] <= AGREE
    assert data["symmetry"] == "turning the body about the vertical at any rate, about the body origin"
    assert abs(data["state_difference"]["w_x"]) > 0.01
    assert data["b"]["initial"]["w_x"] - data["a"]["initial"]["w_x"] == pytest.approx(data["state_difference"]["w_x"])
    shown = run_cli("witness", str(ROOT / "layouts/depth4.toml"), "--state", "w_x", env={"COLUMNS": "80"}).stdout
    assert "w_x is never observable" in shown and max(map(len, shown.splitlines())) <= 80 and "…" not in shown
    observable = run_cli("witness", str(ROOT / "layouts/robosub.toml"), "--state", "yaw")
    assert observable.returncode == 1 and "observable whatever the motion (any_motion)" in observable.stdout
    bad = run_cli("witness", str(ROOT / "layouts/robosub.toml"), "--state", "yawn")
    assert bad.returncode == 2 and "--state 'yawn': not a state of this layout; did you mean 'yaw'?" in bad.stderr


@pytest.mark.parametrize("yaw", [0.0, 167.0])
def test_an_angle_reading_across_the_half_turn_still_agrees(yaw):
    """An AHRS whose yaw is relative (an unknown offset) beside a gyroscope: yaw is never
    seen.  Mounted at 167 degrees its reading crosses +-180 along the motions; the
    witness compares the readings as angles (the small difference), so it finds the
    two motions alike there as at 0 degrees (unwrapped: 375 σ apart, no witness)."""
    lay = layout({"type": "orientation", "rotation": [0, 0, yaw], "relative": True}, {"type": "gyroscope"})
    w = witness(lay, "yaw", seed=0)
    assert w.tier == "never" and w.max_reading_difference < AGREE
