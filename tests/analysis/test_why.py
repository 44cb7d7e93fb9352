"""Dependencies by removal, generic rank, degenerate placement, minimum counts."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
import sympy as sp
from hypothesis import given, settings

from observa.analysis.degeneracy import exact_condition, symbolize
from observa.analysis.deps import analyze_deps
from observa.model.emission import build_emission
from observa.layout import load_layout
from observa.analysis.linalg import removal_drops, removal_drops_naive, structure
from observa.analysis.minimum import minimum_for_layout, minimum_for_type
from observa.analysis.rank import analyze_rank

from helpers import layout, run_cli
from test_rank import sensor_lists

LAYOUTS = Path(__file__).parents[2] / "layouts"
BUNDLED = sorted(p.name for p in LAYOUTS.glob("*.toml"))


# -- deps ---------------------------------------------------------------------


@pytest.mark.parametrize("name", BUNDLED)
@pytest.mark.parametrize("centripetal", ["full", "diagonal"])
def test_deps_agrees_with_the_naive_loop_on_bundled_layouts(name, centripetal):
    H = build_emission(load_layout(LAYOUTS / name), centripetal).numeric()
    fast_single, fast_pairs = removal_drops(structure(H))
    slow_single, slow_pairs = removal_drops_naive(H)
    assert fast_single.tolist() == slow_single.tolist()
    assert fast_pairs == slow_pairs


@settings(max_examples=int(os.environ.get("OBSERVA_EXAMPLES", "25")), deadline=None)
@given(sensor_lists)
def test_deps_agrees_with_the_naive_loop_on_generated_layouts(tables):
    H = build_emission(layout(*tables)).numeric()
    fast = removal_drops(structure(H))
    slow = removal_drops_naive(H)
    assert fast[0].tolist() == slow[0].tolist() and fast[1] == slow[1]


def test_deps_reproduces_the_page():
    d = analyze_deps(load_layout(LAYOUTS / "accelerometers4_diagonal.toml"))
    # "The first and third collection of three columns are both clearly
    # independent ... the rotation matrix elements and the translational
    # accelerations are co-dependent."
    assert d.independent == ("alpha_x", "alpha_y", "alpha_z", "w_xx", "w_yy", "w_zz")
    assert d.codependent_pairs == (("a_x", "R31"), ("a_y", "R32"), ("a_z", "R33"))
    assert d.groups == (("a_x", "R31"), ("a_y", "R32"), ("a_z", "R33"))
    assert all(d.single[s] == 0 for s in ("R11", "R12", "R13", "R21", "R22", "R23"))


def test_deps_cli_json():
    result = run_cli("deps", str(LAYOUTS / "robosub.toml"), "--json")
    assert result.returncode == 0
    data = json.loads(result.stdout)
    assert data["rank"] == 22 and len(data["states"]) == 28
    assert data["codependent_pairs"] == [["w_x", "b_gyro_y"], ["w_y", "b_gyro_x"], ["w_z", "b_gyro_z"]]
    assert sum(data["single"].values()) == 19
    assert data["groups"] == [["w_x", "b_gyro_y"], ["w_y", "b_gyro_x"], ["w_z", "b_gyro_z"]]


def test_depth_three_every_pair_is_codependent():
    d = analyze_deps(load_layout(LAYOUTS / "depth3.toml"))
    assert len(d.codependent_pairs) == 6 and d.independent == ()


# -- generic rank ---------------------------------------------------------------


def test_generic_rank_matches_sympy_on_a_small_symbolic_layout():
    lay = layout(*[{"type": "depth", "name": f"d{i}", "position": "generic"} for i in range(4)])
    from sympy.polys.matrices import DomainMatrix

    # sympy's exact rank over the field of rational functions of the positions
    # (Matrix.rank's simplifying elimination gives the same 4, 25x slower)
    exact = DomainMatrix.from_Matrix(build_emission(lay).symbolic()).to_field().rank()
    assert analyze_rank(lay).generic_rank == exact == 4


def test_generic_rank_reports_its_bound():
    r = analyze_rank(load_layout(LAYOUTS / "accelerometers4_diagonal.toml"))
    assert (r.generic_rank, r.generic.draws) == (9, 2)  # 9 < min(12, 18): both draws taken
    assert 0 < r.generic.failure_bound < 1e-15
    full = analyze_rank(load_layout(LAYOUTS / "accelerometers3_full.toml"))
    assert (full.generic.draws, full.generic.failure_bound) == (1, 0.0)  # reached min(9, 21)


def test_generic_rank_of_three_symbolic_accelerometers_full():
    lay = layout(*[{"type": "accelerometer", "name": f"a{i}", "position": [f"x{i}", f"y{i}", f"z{i}"]}
                   for i in range(3)])  # fmt: skip
    assert analyze_rank(lay).generic_rank == 9


# -- degenerate placement ---------------------------------------------------------


def test_coplanar_depth_sensors_are_explained():
    # a cap, not a budget: found in under a second on a quiet machine, whatever a busy one takes
    r = analyze_rank(load_layout(LAYOUTS / "depth4_coplanar.toml"), condition_seconds=60)
    assert r.degenerate and r.lost == ("R33", "p_z")
    assert r.geometry == ("the depth sensors depth1, depth2, depth3, depth4 are coplanar",)
    assert r.condition.status == "found"
    assert r.condition.vanishing == ("det[p_i 1] of depth1, depth2, depth3, depth4: zero when they are coplanar",)


def test_condition_for_four_depth_sensors_is_the_coplanarity_determinant():
    lay = load_layout(LAYOUTS / "depth4.toml")
    c = exact_condition(lay, seconds=60)
    assert c.status == "found" and len(c.factors) == 1 and c.vanishing == ()
    sym, _ = symbolize(lay)
    det = sp.Matrix([[*(sp.Symbol(v, real=True) for v in s.position), 1] for s in sym.sensors]).det()
    factor = sp.parse_expr(c.factors[0], local_dict={str(x): x for x in det.free_symbols})  # our own text
    assert sp.expand(factor - det) == 0 or sp.expand(factor + det) == 0


def test_collinear_accelerometers_are_explained():
    line = [[0.1 * k, 0.05 * k, -0.02 * k] for k in range(1, 5)]
    lay = layout(*[{"type": "accelerometer", "name": f"acc{k}", "position": p} for k, p in enumerate(line)])
    r = analyze_rank(lay, condition_seconds=0)  # the exact condition of four accelerometers takes too long
    # on a line through the origin [p_i 1] has rank 2: only c + K u is seen
    assert (r.rank, r.generic_rank) == (6, 12)
    assert r.geometry == ("the accelerometer sensors acc0, acc1, acc2, acc3 are collinear",)
    assert set(r.lost) == {"alpha_x", "alpha_y", "alpha_z", "w_xx", "w_yy", "w_zz", "w_xy", "w_xz", "w_yz"}


def test_degenerate_message_in_the_cli(tmp_path):
    path = tmp_path / "line.toml"
    path.write_text("".join(
        f'[[sensors]]\ntype = "accelerometer"\nname = "a{k}"\nposition = [{0.1 * k}, {0.05 * k}, 0.0]\n'
        for k in range(1, 5)))  # fmt: skip
    out = run_cli("rank", str(path), "--condition-time", "0").stdout
    assert "degenerate placement: the layout's numbers lose 6 rank against the generic 12" in out
    assert "known better in general position: alpha_x alpha_y alpha_z" in out
    assert "geometry: the accelerometer sensors a1, a2, a3, a4 are collinear" in out


def test_parallel_axes_and_vertical_field_are_named():
    gyros = analyze_rank(layout(*[{"type": "gyroscope", "axes": ["x"]} for _ in range(3)]))
    assert gyros.geometry == (
        "the measured axes of gyroscope1, gyroscope2, gyroscope3 span 1 direction(s) of the 3 "
        "they could: their mounting makes them parallel",
    )
    assert gyros.lost == ("w_y", "w_z")
    depth = [{"type": "depth", "position": p} for p in ([0.5, 0.1, -0.1], [-0.5, 0.1, -0.1],
                                                      [0.0, -0.2, -0.12], [0.1, 0.0, 0.15])]  # fmt: skip
    mag = analyze_rank(layout(*depth, {"type": "magnetometer", "field": [0, 0, -4.5e-5]}))
    # in general position the field's horizontal part ties R1* and R2*; vertical, it ties nothing
    assert mag.degenerate and mag.lost == ("R11", "R12", "R13", "R21", "R22", "R23")
    assert mag.geometry == ("magnetometer1's field is vertical: parallel to gravity, it adds no heading",)


def test_world_axes_are_not_called_parallel_by_mounting():
    # a GNSS's axes are the world's: two horizontal-only antennas are no mounting slip
    from observa.analysis.degeneracy import geometry_findings

    gnss = layout(*[{"type": "gnss", "position": p, "axes": ["x", "y"]} for p in ([0.5, 0, 0], [-0.5, 0, 0])])
    assert not any("parallel" in g for g in geometry_findings(gnss))


def test_exact_condition_gives_up_on_time():
    c = exact_condition(load_layout(LAYOUTS / "accelerometers4_full.toml"), seconds=0.05)
    assert c.status == "gave up" and c.note == "no exact condition within 0.05 s"


def test_exact_condition_none_for_three_depth_sensors():
    assert exact_condition(load_layout(LAYOUTS / "depth3.toml")).status == "none"


# -- minimum ------------------------------------------------------------------------


def test_minimum_depth():
    m = minimum_for_type("depth", {})
    assert (m.minimum, m.max_rank, m.condition) == (4, 4, "non-coplanar positions")
    assert [c["rank"] for c in m.counts] == [1, 2, 3, 4, 4]
    assert m.residual_states == ("R11", "R12", "R13", "R21", "R22", "R23")


def test_minimum_accelerometer_diagonal_and_full():
    diag = minimum_for_type("accelerometer", {}, "diagonal")
    assert (diag.minimum, diag.max_rank, diag.condition) == (3, 9, "non-collinear positions")
    full = minimum_for_type("accelerometer", {}, "full")
    assert (full.minimum, full.max_rank, full.condition) == (4, 12, "non-coplanar positions")
    assert full.residual_states == ("a_x", "a_y", "a_z") + tuple(
        f"R{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)
    )


def test_minimum_gyroscope_with_bias_stays_three_short():
    m = minimum_for_type("gyroscope", {"bias": True})
    assert (m.minimum, m.max_rank, len(m.residual)) == (1, 3, 3)
    assert [c["states"] - c["rank"] for c in m.counts] == [3, 3]
    longer = minimum_for_type("gyroscope", {"bias": True}, max_count=6)
    assert longer.counts == m.counts  # the stop is a theorem, not a cap


def test_minimum_single_axis_gyroscopes_need_distinct_mountings():
    m = minimum_for_type("gyroscope", {"axes": ["x"]})
    assert (m.minimum, m.max_rank, m.condition) == (3, 3, "distinct mounting directions")


def test_minimum_for_layout_names_spare_sensors():
    acc = minimum_for_layout(load_layout(LAYOUTS / "accelerometers4_diagonal.toml"))
    assert acc.types == ({"sensor": "accelerometer", "count": 4, "minimum": 3, "spare": ["acc4"]},)
    gyro = minimum_for_layout(load_layout(LAYOUTS / "gyroscopes_bias.toml"))
    assert gyro.types[0]["spare"] == ["g2", "g3"]
    sub = minimum_for_layout(load_layout(LAYOUTS / "robosub.toml"))
    assert all(t["spare"] == [] for t in sub.types)


def test_minimum_cli():
    data = json.loads(run_cli("minimum", "gyroscope", "--with", "bias=true", "--json").stdout)
    assert (data["sensor"], data["minimum"], data["max_rank"], len(data["residual"])) == ("gyroscope", 1, 3, 3)
    assert data["counts"] == [{"n": 1, "rank": 3, "states": 6}, {"n": 2, "rank": 6, "states": 9}]
    bad = run_cli("minimum", "gyro")
    assert bad.returncode == 2
    assert bad.stderr == "observa: error: 'gyro' is neither a sensor type nor a layout file; did you mean 'gyroscope'?\n"
    typo = run_cli("minimum", "gyroscope", "--with", "bias=maybe")
    assert typo.returncode == 2 and "sensors[0].bias: expected true or false" in typo.stderr


def test_deps_in_the_dynamic_view():
    from observa.analysis.views import VIEWS
    from observa.model.physical import PhysicalModel, random_state

    lay = load_layout(LAYOUTS / "gyroscope_magnetometer.toml")
    d = analyze_deps(lay, view=VIEWS["dynamic"])
    model = PhysicalModel.of(lay)
    H = VIEWS["dynamic"].matrix_at(model, random_state(model, 0))
    single, pairs = removal_drops_naive(H)
    assert [d.single[s] for s in d.states] == single.tolist()
    assert d.codependent_pairs == tuple((d.states[i], d.states[j]) for i, j in pairs)
    assert d.ranking.view == "dynamic" and "b_gyro_x" in d.independent


def test_minimum_in_the_physical_views():
    local = minimum_for_type("depth", {}, view="local")
    # the unit-norm row of R gives the equation the linear model lacks
    assert (local.minimum, local.max_rank, local.view) == (3, 3, "local")
    gyro = minimum_for_type("gyroscope", {"bias": True}, view="dynamic")
    assert [c["states"] - c["rank"] for c in gyro.counts] == [15, 15]
    assert gyro.condition == "derived in the emission view only"


def test_minimum_names_the_states_of_its_own_count():
    # each biased gyroscope brings three bias states: one has 6 states, two have 9
    out = run_cli("minimum", "gyroscope", "--with", "bias=true", env={"COLUMNS": "200"}).stdout
    assert "minimum: 1 (rank 3 of 6 states)" in out
