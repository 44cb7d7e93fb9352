"""Placement: feasibility, the search against exhaustive search, the
relaxation's bound, removal."""

from __future__ import annotations

import numpy as np
import pytest

from helpers import layout
from observa.analysis.placement import suggest
from observa.analysis.placement.criteria import Problem
from observa.analysis.placement.search import barrier, exhaustive, greedy, relaxation, swaps, value_gradient
from observa.analysis.views import VIEWS
from observa.errors import InputError

BOX = {"box": {"min": [-0.5, -0.3, -0.2], "max": [0.5, 0.3, 0.2]}}
DEPTH3 = ({"type": "depth", "position": [0.5, 0.1, -0.1]}, {"type": "depth", "position": [-0.5, 0.15, -0.08]},
          {"type": "depth", "position": [0.1, -0.2, -0.12]})  # fmt: skip


def test_a_fourth_depth_sensor_goes_off_the_plane_of_three_and_determines_them():
    lay = layout(*DEPTH3, mounting=BOX)
    s = suggest(lay, VIEWS["emission"], add="depth")
    assert s.feasible and s.targets == ("R31", "R32", "R33", "p_z") and len(s.added) == 1
    p = np.array(s.added[0].position)
    lo, hi = np.array(BOX["box"]["min"]), np.array(BOX["box"]["max"])
    assert np.all(p >= lo - 1e-12) and np.all(p <= hi + 1e-12)
    pts = np.array([d["position"] for d in DEPTH3])
    normal = np.cross(pts[1] - pts[0], pts[2] - pts[0])
    assert abs((p - pts[0]) @ normal) / np.linalg.norm(normal) > 0.1  # well off their plane
    new = layout(*DEPTH3, {"type": "depth", "position": list(p)})
    emission = VIEWS["emission"].analyze(new, compare=False)[0]
    assert {"p_z", "R31", "R32", "R33"} <= set(emission.observable)
    local = VIEWS["local"].analyze(new, compare=False)[0]
    assert {"p_z", "roll", "pitch"} <= set(local.observable)
    assert s.before.rank == 3 and s.after.rank == 4 and 0 < s.bound_gap <= 1


def test_gyroscopes_cannot_give_yaw_and_a_magnetometer_can_once_tilt_is_known():
    gyro = layout({"type": "gyroscope"})
    s = suggest(gyro, VIEWS["local"], targets=("yaw",), add="gyroscope")
    assert not s.feasible and s.reaches[0].per_target["yaw"] is None
    assert any(p[0] == "magnetometer" or p[2] == "magnetometer" for p in s.pairs)
    # roll and pitch from three depth sensors: then one magnetometer fixes yaw
    tilt = layout({"type": "gyroscope"}, *DEPTH3)
    s = suggest(tilt, VIEWS["local"], targets=("yaw",))
    assert s.feasible and s.added[0].type == "magnetometer" and len(s.added) == 1
    assert s.before.sigma["yaw"] is None and s.after.sigma["yaw"] > 0


def test_removal_names_a_duplicated_sensor_and_drops_the_cheapest():
    lay = layout({"type": "gyroscope", "name": "g1"}, {"type": "gyroscope", "name": "g2"}, {"type": "magnetometer"},
                 *DEPTH3)  # fmt: skip
    s = suggest(lay, VIEWS["local"], remove=1)
    assert {"g1", "g2"} <= set(s.removable)
    assert "magnetometer1" not in s.removable  # yaw goes with it
    assert len(s.drop) == 1 and s.drop[0] in s.removable


def small_problem(seed=0, C=12, k=3, r=1):
    rng = np.random.default_rng(seed)
    n = 5
    base = rng.normal(size=(2, n))
    rows = rng.normal(size=(C, r, n))
    return Problem.build(tuple(f"s{j}" for j in range(n)), ("s0", "s1", "s2"), base, rows, "d"), k


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_greedy_and_swaps_match_exhaustive_search_and_the_relaxation_bounds_it(seed):
    problem, k = small_problem(seed)
    chosen = swaps(problem, greedy(problem, k))
    best, best_value = exhaustive(problem, k)
    assert problem.of(chosen) >= best_value - 1e-9 * abs(best_value) - 1e-9
    relaxed = relaxation(problem, k)
    assert relaxed.bound >= best_value - 1e-9
    assert abs(relaxed.z.sum() - k) < 1e-6 and np.all((relaxed.z > 0) & (relaxed.z < 1))


@pytest.mark.parametrize("seed", [3, 4])
def test_the_column_generation_bound_is_certified_on_a_small_support(seed):
    # 40 candidates, a first support of 4 and 2 more a round: the bound must
    # come from the gradient over all 40, not from the restricted optimum
    problem, k = small_problem(seed, C=40)
    _, best_value = exhaustive(problem, k)  # 9,880 sets
    relaxed = relaxation(problem, k, first=4, grow=2)
    assert relaxed.rounds > 1 and relaxed.support < 40
    assert relaxed.bound >= best_value and 0 <= relaxed.bound - relaxed.value <= relaxed.tol
    # the full relaxation near its optimum lies below the bound (the first
    # support's own optimum does not: 6.56 against 6.81 nats for seed 3)
    z, _, _ = barrier(problem, k, 1.0, np.arange(40), 1e-3)
    assert relaxed.bound >= value_gradient(problem, z)[0] + 2 * np.log(problem.scale[:3]).sum() - 1e-9


def test_the_certified_bound_equals_the_full_newton_relaxation():
    problem, k = small_problem(5, C=150, k=4, r=2)
    z, gap, _ = barrier(problem, k, 1.0, np.arange(150), 1e-7)
    full = value_gradient(problem, z)[0] + 2 * np.log(problem.scale[:3]).sum()
    relaxed = relaxation(problem, k, start=swaps(problem, greedy(problem, k)), first=8, grow=4)
    assert relaxed.support < 150
    assert full - 1e-9 <= relaxed.bound <= full + gap + relaxed.tol


def test_criteria_a_and_e_read_the_variances():
    problem, k = small_problem(4)
    var = problem.variances(problem.base + problem.info[[0, 1, 2]].sum(axis=0))
    a = Problem(**{**problem.__dict__, "criterion": "a"})
    e = Problem(**{**problem.__dict__, "criterion": "e"})
    assert a.of([0, 1, 2]) == pytest.approx(-var.sum()) and e.of([0, 1, 2]) == pytest.approx(-var.max())


def test_bad_inputs_are_refused_in_words():
    lay = layout(*DEPTH3)
    with pytest.raises(InputError, match="did you mean 'pitch'"):
        suggest(lay, VIEWS["local"], targets=("pitc",))
    with pytest.raises(InputError, match="unknown sensor type 'dept'; did you mean 'depth'"):
        suggest(lay, VIEWS["local"], add="dept")
    with pytest.raises(InputError, match=r"\[mounting\]"):
        suggest(lay, VIEWS["emission"], add="depth")
    with pytest.raises(InputError, match="at least 1"):
        suggest(lay, VIEWS["local"], add="depth", count=0)


def test_a_single_axis_part_gets_mounting_directions_that_span_space():
    lay = layout(*DEPTH3, mounting=BOX)
    s = suggest(lay, VIEWS["local"], add="accelerometer", count=9, options={"axes": ["x"]}, step=0.25)
    assert s.feasible and s.rotations_tried == 13 and len(s.added) == 9
    # each part's x axis in the body frame: R e_x = (cos p cos y, cos p sin y, -sin p)
    pitch, yaw = (np.radians([a.rotation[k] for a in s.added]) for k in (1, 2))
    axes = np.stack([np.cos(pitch) * np.cos(yaw), np.cos(pitch) * np.sin(yaw), -np.sin(pitch)], axis=1)
    assert np.linalg.matrix_rank(axes, tol=1e-6) == 3  # nine parts along one axis would leave w and alpha unknown
    assert all(a.options["axes"] == ["x"] for a in s.added)
    assert set(s.targets) <= set(VIEWS["local"].analyze(layout(*DEPTH3, *(a.table() for a in s.added)),
                                                         compare=False)[0].observable)  # fmt: skip


def test_progress_is_told_in_order_and_ends_done():
    seen = []
    suggest(layout(*DEPTH3, mounting=BOX), VIEWS["emission"], add="depth", remove=0,
            progress=lambda stage, fraction: seen.append((stage, fraction)))  # fmt: skip
    fractions = [f for _, f in seen]
    assert fractions == sorted(fractions) and seen[-1] == ("done", 1.0)
    stages = [stage for stage, _ in seen]
    assert "what losing each sensor costs" in stages and "what depth sensors reach" in stages
    assert any(stage.startswith("every one of 350 sets") for stage in stages)
