"""Exact results of the bundled layouts (the seed page's conclusions) and
invariants of the rank analysis."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from observa.model.emission import build_emission
from observa.model.kinematics import rotation_zyx, zyx_from_matrix
from observa.layout import load_layout
from observa.analysis.rank import analyze_rank

from helpers import layout

LAYOUTS = Path(__file__).parents[2] / "layouts"
G = 9.80665
R_UNSEEN_BY_GRAVITY = ("R11", "R12", "R13", "R21", "R22", "R23")
TILT_PAIRS = (("a_x", "R31"), ("a_y", "R32"), ("a_z", "R33"))


def rank_of(name, centripetal=None):
    return analyze_rank(load_layout(LAYOUTS / name), centripetal)


@pytest.mark.parametrize("n", [3, 4])
def test_accelerometers_diagonal_rank_nine_of_eighteen(n):
    r = rank_of(f"accelerometers{n}_diagonal.toml")
    assert (r.rank, r.generic_rank, len(r.states)) == (9, 9, 18)
    assert r.observable == ("alpha_x", "alpha_y", "alpha_z", "w_xx", "w_yy", "w_zz")
    assert r.confounded == TILT_PAIRS
    assert r.unseen == R_UNSEEN_BY_GRAVITY
    # Only a_x + g*R31 etc. are known from the translational/gravity pairs.
    assert [g.combinations for g in r.groups] == [
        ({"a_x": 1.0, "R31": G},), ({"a_y": 1.0, "R32": G},), ({"a_z": 1.0, "R33": G},)
    ]
    assert [g.directions for g in r.groups] == [
        ({"a_x": 1.0, "R31": pytest.approx(-1 / G)},),
        ({"a_y": 1.0, "R32": pytest.approx(-1 / G)},),
        ({"a_z": 1.0, "R33": pytest.approx(-1 / G)},),
    ]


def test_four_accelerometers_full_model_rank_twelve():
    r = rank_of("accelerometers4_full.toml")
    assert (r.rank, r.generic_rank, len(r.states)) == (12, 12, 21)
    assert r.observable == ("alpha_x", "alpha_y", "alpha_z",
                            "w_xx", "w_yy", "w_zz", "w_xy", "w_xz", "w_yz")  # fmt: skip
    assert r.confounded == TILT_PAIRS
    assert r.unseen == R_UNSEEN_BY_GRAVITY


def test_three_accelerometers_no_longer_suffice_under_full_physics():
    r = rank_of("accelerometers3_full.toml")
    assert (r.rank, r.generic_rank, len(r.states)) == (9, 9, 21)
    assert r.observable == ()
    assert r.confounded == (
        ("a_x", "a_y", "a_z", "alpha_x", "alpha_y", "alpha_z", "w_xx", "w_yy", "w_zz",
         "w_xy", "w_xz", "w_yz", "R31", "R32", "R33"),
    )  # fmt: skip
    assert r.other_model == {"centripetal": "diagonal", "states": 18, "rank": 9, "generic_rank": 9}
    assert len(r.directions) == 21 - 9


def test_depth_four_non_coplanar_fix_tilt_and_depth():
    r = rank_of("depth4.toml")
    assert (r.rank, r.generic_rank) == (4, 4)
    assert r.observable == ("R31", "R32", "R33", "p_z")
    assert r.unseen == R_UNSEEN_BY_GRAVITY
    assert r.confounded == ()


def test_depth_four_coplanar_lose_one():
    r = rank_of("depth4_coplanar.toml")
    assert (r.rank, r.generic_rank, r.degenerate) == (3, 4, True)
    assert r.observable == ("R31", "R32")
    assert r.confounded == (("R33", "p_z"),)
    assert r.groups[0].combinations == ({"R33": 1.0, "p_z": -10.0},)


def test_depth_three_leave_one_combination():
    r = rank_of("depth3.toml")
    assert (r.rank, r.generic_rank) == (3, 3)
    assert r.confounded == (("R31", "R32", "R33", "p_z"),)


def test_three_gyroscopes_with_bias_three_short():
    r = rank_of("gyroscopes_bias.toml")
    assert (r.rank, len(r.states)) == (9, 12)
    assert r.confounded == (
        ("w_x", "b_g1_x", "b_g2_y", "b_g3_x"),
        ("w_y", "b_g1_y", "b_g2_x", "b_g3_z"),
        ("w_z", "b_g1_z", "b_g2_z", "b_g3_y"),
    )


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_any_number_of_biased_gyroscopes_stays_three_short(n):
    lay = layout(*[{"type": "gyroscope", "bias": True, "rotation": [17 * k, -9 * k, 31 * k]} for k in range(n)])
    r = analyze_rank(lay)
    assert len(r.states) == 3 + 3 * n
    assert (r.rank, r.generic_rank) == (3 * n, 3 * n)


def test_zero_rate_calibration_fixes_the_biases():
    r = rank_of("gyroscope_zero_rate.toml")
    assert r.rank == 6 and r.observable == r.states and r.confounded == ()


def test_robosub():
    r = rank_of("robosub.toml")
    assert (r.rank, r.generic_rank, len(r.states)) == (22, 22, 28)
    assert r.unseen == ("R11", "R12", "R13")
    assert r.confounded == (("w_x", "b_gyro_y"), ("w_y", "b_gyro_x"), ("w_z", "b_gyro_z"))
    assert [g.combinations for g in r.groups] == [
        ({"w_x": 1.0, "b_gyro_y": -1.0},), ({"w_y": 1.0, "b_gyro_x": 1.0},), ({"w_z": 1.0, "b_gyro_z": 1.0},)
    ]
    assert r.other_model == {"centripetal": "diagonal", "states": 25, "rank": 19, "generic_rank": 19}


def test_magnetometer_alone_sees_two_rows_of_R():
    r = analyze_rank(layout({"type": "magnetometer", "field": [0.0, 2e-5, -4.5e-5]}))
    assert r.rank == 3 and r.unseen == ("R11", "R12", "R13")
    assert r.confounded == (("R21", "R31"), ("R22", "R32"), ("R23", "R33"))
    assert r.groups[0].combinations == ({"R21": 1.0, "R31": -2.25},)


def test_single_axis_parts_and_rank_at_numbers_versus_generic():
    """Three single-axis gyroscopes all on body x: rank 1 here, 3 in general."""
    lay = layout(*[{"type": "gyroscope", "axes": ["x"]} for _ in range(3)])
    r = analyze_rank(lay)
    assert (r.rank, r.generic_rank, r.degenerate) == (1, 3, True)
    assert r.observable == ("w_x",) and r.unseen == ("w_y", "w_z")


def test_every_direction_is_null_and_every_combination_observable():
    lay = load_layout(LAYOUTS / "robosub.toml")
    r = analyze_rank(lay)
    H = build_emission(lay).numeric()
    for vec in r.directions:
        x = np.array([vec.get(s, 0.0) for s in r.states])
        assert np.abs(H @ x).max() < 1e-9 * np.abs(H).max()
    for vec in r.combinations:
        c = np.array([vec.get(s, 0.0) for s in r.states])
        y, *_ = np.linalg.lstsq(H.T, c, rcond=None)
        assert np.abs(H.T @ y - c).max() < 1e-8
    assert len(r.directions) == len(r.states) - r.rank


# --------------------------------------------------------------------------
# Invariants over generated layouts

coordinate = st.floats(-1.0, 1.0, allow_nan=False).map(lambda v: round(v, 3))
angle = st.floats(-180.0, 180.0, allow_nan=False).map(lambda v: round(v, 1))


@st.composite
def sensors(draw):
    kind = draw(st.sampled_from(["accelerometer", "gyroscope", "magnetometer", "depth", "zero_rate"]))
    table = {"type": kind}
    if kind in ("accelerometer", "depth"):
        table["position"] = [draw(coordinate) for _ in range(3)]
    if kind in ("accelerometer", "gyroscope", "magnetometer"):
        table["rotation"] = [draw(angle) for _ in range(3)]
        table["axes"] = draw(st.sampled_from([["x", "y", "z"], ["x"], ["y", "z"]]))
    if kind in ("accelerometer", "gyroscope"):
        table["bias"] = draw(st.booleans())
    return table


def named(tables):
    return [{**t, "name": f"s{i}"} for i, t in enumerate(tables)]


sensor_lists = st.lists(sensors(), min_size=1, max_size=5).map(named)
# OBSERVA_EXAMPLES=400 for a deeper search than the suite's default.
FAST = settings(max_examples=int(os.environ.get("OBSERVA_EXAMPLES", "25")), deadline=None)


# the exact degeneracy condition (condition_seconds=0: skipped) is not what these properties are about
@FAST
@given(sensor_lists, sensors(), st.sampled_from(["full", "diagonal"]))
def test_adding_a_sensor_never_lowers_the_rank(tables, extra, centripetal):
    before = analyze_rank(layout(*tables), centripetal, 0)
    after = analyze_rank(layout(*tables, {**extra, "name": "extra"}), centripetal, 0)
    assert after.rank >= before.rank
    assert after.generic_rank >= before.generic_rank


@FAST
@given(sensor_lists, st.randoms(use_true_random=False))
def test_permuting_sensors_changes_nothing(tables, rnd):
    shuffled = list(tables)
    rnd.shuffle(shuffled)
    a, b = analyze_rank(layout(*tables), condition_seconds=0), analyze_rank(layout(*shuffled), condition_seconds=0)
    assert (a.rank, a.generic_rank) == (b.rank, b.generic_rank)
    assert set(a.observable) == set(b.observable) and set(a.unseen) == set(b.unseen)
    assert {frozenset(g) for g in a.confounded} == {frozenset(g) for g in b.confounded}


@FAST
@given(sensor_lists)
def test_rank_at_numbers_never_exceeds_generic_rank(tables):
    r = analyze_rank(layout(*tables), condition_seconds=0)
    assert r.rank <= r.generic_rank <= min(len(r.states), len(r.measurements))


@FAST
@given(sensor_lists, st.tuples(angle, st.floats(-80, 80).map(lambda v: round(v, 1)), angle))
def test_rotating_the_whole_body_keeps_the_rank(tables, body_angles):
    """Relabelling the body frame by Q (p -> Q p, M -> Q M) maps the full model's
    states linearly and invertibly onto themselves, so the rank stays.  (The
    page's diagonal model has no such symmetry: Q W Q^T is not diagonal.)"""
    Q = rotation_zyx(*body_angles)
    moved = []
    for t in tables:
        t = dict(t)
        if "position" in t:
            t["position"] = list(Q @ np.array(t["position"]))
        if "rotation" in t:
            t["rotation"] = list(zyx_from_matrix(Q @ rotation_zyx(*t["rotation"])))
        moved.append(t)
    a, b = analyze_rank(layout(*tables), condition_seconds=0), analyze_rank(layout(*moved), condition_seconds=0)
    assert a.rank == b.rank and a.generic_rank == b.generic_rank
