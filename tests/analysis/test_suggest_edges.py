"""``suggest`` at its edges: what it refuses, placements that do not reach
their targets, the dynamic view's information, what a removal loses."""

from __future__ import annotations

import numpy as np
import pytest

from observa.analysis.placement import PlacementInputError, suggest
from observa.analysis.placement.removal import Setting, rank_removals
from observa.analysis.placement.rows import matrix
from observa.analysis.views import VIEWS
from observa.layout import layout_from_dict

BOX = {"box": {"min": [-0.5, -0.3, -0.2], "max": [0.5, 0.3, 0.2]}}
POINTS = {"points": [[0.4, 0.2, -0.1], [-0.3, 0.1, 0.2], [0.1, -0.3, -0.2], [-0.2, -0.1, 0.1]]}
IMU = [{"type": "accelerometer", "name": "imu_acc", "position": [0.0, 0.0, 0.0]},
       {"type": "gyroscope", "name": "imu_gyro"}]  # fmt: skip


def lay(sensors, mounting=None):
    return layout_from_dict({"sensors": sensors, **({"mounting": mounting} if mounting else {})})


def test_a_bound_over_time_and_a_kind_without_emission_rows_are_refused_in_the_emission_view():
    imu = lay(IMU, BOX)
    with pytest.raises(PlacementInputError, match="not in the emission view") as e:
        suggest(imu, VIEWS["emission"], duration=2.0)
    assert e.value.about == "duration"
    for kind in ("range", "landmark", "rangefinder"):
        with pytest.raises(PlacementInputError, match="not polynomial in the emission view") as e:
            suggest(imu, VIEWS["emission"], add=kind)
        assert e.value.about == "kind"


def test_a_rangefinder_is_placed_looking_down_and_reaches_its_targets():
    s = suggest(lay(IMU, POINTS), VIEWS["local"], add="rangefinder")
    assert s.feasible and s.reason is None and s.added
    assert set(s.targets) <= set(s.after.observable)
    from observa.model.kinematics import rotation_zyx

    for a in s.added:  # FLU: the ray (the sensor's x axis) looks downwards
        assert rotation_zyx(*a.rotation)[2, 0] < -0.1, a.rotation


def test_options_the_search_sets_itself_are_refused():
    for key in ("type", "name", "position", "rotation"):
        with pytest.raises(PlacementInputError, match="set by the search") as e:
            suggest(lay(IMU, BOX), VIEWS["local"], add="depth", options={key: "x" if key != "position" else [0, 0, 0]})
        assert e.value.about == "options"


def test_coplanar_candidates_are_said_not_to_reach_instead_of_being_reported():
    flat = lay([{"type": "depth", "position": p} for p in ([0.5, 0.1, 0], [-0.5, 0.15, 0], [0.1, -0.2, 0])],
               {"points": [[0.2, 0.1, 0.0], [0.3, -0.1, 0.0], [-0.2, 0.0, 0.0]]})  # fmt: skip
    s = suggest(flat, VIEWS["emission"], add="depth")
    assert not s.feasible and s.bound_gap is None and "lie in a plane" in s.reason
    assert "R33" not in s.after.observable


def test_each_range_sensor_gets_its_own_beacon_and_the_placement_reaches_the_position():
    s = suggest(lay(IMU + [{"type": "magnetometer", "name": "mag"}], POINTS), VIEWS["local"], add="range",
                targets=("p_x", "p_y", "p_z"))  # fmt: skip
    beacons = {tuple(a.options["beacon"]) for a in s.added}
    assert s.count == s.reaches[0].count == len(s.added) == len(beacons) and s.feasible and set(s.targets) <= set(s.after.observable)
    assert all(a.invented == ("beacon",) for a in s.added)


def test_dynamic_removal_sigma_is_the_views_and_the_window_information_has_its_rank():
    depths = [{"type": "depth", "name": f"d{i}", "position": p}
              for i, p in enumerate(([0.5, 0.1, -0.1], [-0.5, 0.15, 0.0]))]  # fmt: skip
    sensors = IMU + depths
    layout = lay(sensors)
    view = VIEWS["dynamic"]
    targets = ("p_z", "roll", "pitch")
    removals, _, _ = rank_removals(layout, Setting(view, targets, "d"))
    assert len(removals) == 4 and any(r.sigma["p_z"] is not None for r in removals)
    for r in removals:
        rest = layout_from_dict({"sensors": [s for s in sensors if s["name"] != r.name]})
        sigma = view.analyze(rest, compare=False, sigma=True)[0].sigma
        for t in targets:
            if r.sigma[t] is not None:
                assert r.sigma[t] == pytest.approx(sigma[t], rel=1e-9)
    # with the input increments nuisance, the window's information on the start state has the view's rank
    from observa.model.physical import PhysicalModel, random_state

    _, _, H, _ = matrix(layout, "window", [random_state(PhysicalModel.of(layout), 0)])
    n = len(PhysicalModel.of(layout).states)
    U, sv, _ = np.linalg.svd(H[:, n:], full_matrices=False)
    Q = U[:, sv > 1e-9 * sv[0]]
    O = H[:, :n] - Q @ (Q.T @ H[:, :n])
    norms = np.linalg.norm(H[:, :n], axis=0)
    O = O / np.where(norms > 0, norms, 1.0)
    sv = np.linalg.svd(O, compute_uv=False)
    assert int(np.sum(sv > 1e-7 * sv[0])) == view.analyze(layout, compare=False)[0].rank


def test_a_removal_loses_only_targets_it_made_observable():
    sensors = [{"type": "depth", "name": n, "position": p} for n, p in
               (("d1", [0.5, 0.1, -0.1]), ("d2", [-0.5, 0.15, -0.08]), ("d3", [0.1, -0.2, -0.12]),
                ("d4", [0.1, 0.2, 0.12]))] + [{"type": "gyroscope", "name": "gyro"}]  # fmt: skip
    s = suggest(lay(sensors), VIEWS["emission"], targets=("p_z", "R33", "w_x"), remove=0)
    lost = {r.name: r.loses for r in s.removals}
    assert lost["gyro"] == ("w_x",) and all("w_x" not in v for k, v in lost.items() if k != "gyro")
    # a state never observable is lost by no one
    s = suggest(lay(sensors[:4]), VIEWS["emission"], targets=("p_z", "R33", "R11"), remove=0)
    assert all("R11" not in r.loses for r in s.removals)


def test_additions_and_drops_together_give_the_sigma_of_the_layout_with_both():
    sensors = [{"type": "depth", "name": n, "position": p} for n, p in
               (("d1", [0.5, 0.1, -0.1]), ("d2", [-0.5, 0.15, -0.08]), ("d3", [0.1, -0.2, -0.12]),
                ("d3_copy", [0.1, -0.2, -0.12]))]  # fmt: skip
    s = suggest(lay(sensors, BOX), VIEWS["emission"], add="depth", remove=1)
    assert s.drop == ("d3",) or s.drop == ("d3_copy",)
    kept = [t for t in sensors if t["name"] not in s.drop] + [a.table() for a in s.added]
    both = VIEWS["emission"].analyze(lay(kept), compare=False, sigma=True)[0]
    assert s.after.rank == both.rank == 4
    assert all(s.after.sigma[t] == pytest.approx(both.sigma[t], rel=1e-12) for t in s.targets)


def test_a_kind_that_touches_nothing_determinable_is_told_it_cannot_help():
    s = suggest(lay(IMU, BOX), VIEWS["local"], add="magnetometer")
    assert not s.feasible and not s.added and "cannot help" in s.reason


def test_a_biased_sensor_a_snapshot_calls_removable_is_flagged():
    sensors = IMU[:1] + [{"type": "gyroscope", "name": "g", "bias": True}, {"type": "magnetometer", "name": "mag"}]
    s = suggest(lay(sensors), VIEWS["local"], remove=0, targets=("roll", "pitch"))
    assert "g" in s.removable and any(w.startswith("g: ") and "dynamic view" in w for w in s.warnings)


def test_invented_options_are_shown_and_a_useless_sigma_is_flagged():
    from observa.report import schema, suggest_json

    s = suggest(lay(IMU, BOX), VIEWS["local"], add="barometer", step=0.5)
    assert any(w.startswith("roll: σ after above 10°") for w in s.warnings)
    assert s.after.sigma["roll"] > np.radians(10)
    s = suggest(lay(IMU + [{"type": "magnetometer", "name": "mag"}], POINTS), VIEWS["local"], add="range",
                targets=("p_x",))  # fmt: skip
    added = suggest_json(s)["added"]
    assert all(a["invented"] == ["beacon"] and len(a["options"]["beacon"]) == 3 for a in added)


def test_fewer_candidates_than_sensors_asked_is_said_with_the_real_count():
    three = lay([{"type": "depth", "position": p} for p in ([0.5, 0.1, -0.1], [-0.5, 0.15, 0], [0.1, -0.2, 0.1])],
                {"points": [[0.2, 0.1, 0.3], [0.3, -0.1, -0.2]]})  # fmt: skip
    s = suggest(three, VIEWS["emission"], add="depth", count=3)
    assert len(s.added) == s.count == 2 and s.candidate_count == 2
    assert any("only 2 of the 3 sensors could be placed" in w for w in s.warnings)


def test_a_part_without_a_position_has_none_in_json_and_the_answer_meets_the_schema():
    import json

    from helpers import validator
    from observa.report import suggest_json

    data = suggest_json(suggest(lay(IMU, BOX), VIEWS["local"], add="gyroscope"))
    assert [a["position"] for a in data["added"]] == [None] and data["reason"] is None
    validator("suggest").validate(json.loads(json.dumps(data)))


def test_the_candidate_limit_counts_points_times_directions():
    # 1,584 points (a 0.06 m grid) x 13 directions = 20,592 candidates: over the limit though the points are not
    with pytest.raises(PlacementInputError, match=r"1,584 points × 13 directions = 20,592 candidates") as e:
        suggest(lay(IMU, BOX), VIEWS["local"], add="accelerometer", options={"axes": ["x"]}, step=0.06)
    assert e.value.about == "step"


def test_the_refinement_does_not_put_two_sensors_on_one_point():
    # refined alone, two of three added depth sensors met at the box's corner
    import itertools

    from observa.analysis.placement import MIN_SPACING

    auv = layout_from_dict({"sensors": [
        {"type": "accelerometer", "position": [0.1, 0.0, 0.05]}, {"type": "gyroscope", "bias": True},
        {"type": "magnetometer"}, {"type": "depth", "position": [0.45, 0.0, 0.0]},
        {"type": "depth", "position": [-0.4, 0.15, 0.0]}, {"type": "depth", "position": [-0.4, -0.15, 0.0]}],
        "mounting": {"box": {"min": [-0.5, -0.3, -0.2], "max": [0.5, 0.3, 0.2]}}})  # fmt: skip
    s = suggest(auv, VIEWS["local"], add="depth", count=3)
    points = [np.array(a.position) for a in s.added]
    assert len(points) == 3
    assert min(np.linalg.norm(p - q) for p, q in itertools.combinations(points, 2)) >= MIN_SPACING


def test_a_kind_registered_anywhere_changes_no_other_kinds_draws():
    """suggest's random draws (generic sensors, invented beacons) are keyed
    by a kind's name: a kind put first in the registry leaves the others'
    draws, and so their answers, as they were."""
    import dataclasses

    from observa.analysis.placement.feasibility import generic_sensors, option_sets
    from observa.sensors import REGISTRY

    base = lay(IMU + [{"type": "depth", "position": [0.1, 0.0, 0.0]}])
    before = (generic_sensors(base, "range", 3, None, 0), option_sets("range", 3, None, 0))
    kept = dict(REGISTRY)
    try:
        REGISTRY.clear()
        REGISTRY.update({"wheel": dataclasses.replace(kept["dvl"], name="wheel"), **kept})
        assert list(REGISTRY).index("range") != list(kept).index("range")
        assert (generic_sensors(base, "range", 3, None, 0), option_sets("range", 3, None, 0)) == before
    finally:
        REGISTRY.clear()
        REGISTRY.update(kept)
