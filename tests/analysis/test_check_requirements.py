"""``observa check``'s judgement, in process on small layouts: each
requirement against answers worked out by hand, the redundancy sets, the
bounds, the comparison with an earlier run, and the TOML line locator."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pytest

from helpers import layout
from observa.analysis import check as chk
from observa.analysis.check import Job, check_all, check_layout, compare, sensor_paths, snapshot, state_problems
from observa.errors import InputError, LayoutError
from observa.layout import Requirements, load_layout
from observa.layout.lines import key_lines, line_of

ROOT = Path(__file__).parents[2]
GYRO = {"type": "gyroscope"}


def req(**kw) -> Requirements:
    return Requirements(**kw)


def statuses(c) -> dict:
    return {o.requirement: o.status for o in c.outcomes}


def test_the_spof_example_has_exactly_its_one_magnetometer_as_single_point_of_failure():
    c = check_layout(load_layout(ROOT / "examples/ci/spof.toml"))
    assert c.single_points_of_failure == ("mag",)
    assert statuses(c) == {"observable": "passed", "redundancy": "failed"}
    (names, lost), = c.breaking_sets
    assert names == ("mag",) and lost[0].startswith("yaw confounded")
    # the same layout with a second magnetometer has none
    passing = check_layout(load_layout(ROOT / "examples/ci/pass.toml"))
    assert passing.passed and passing.single_points_of_failure == () and passing.breaking_sets == ()


def test_redundancy_reports_minimal_sets_only():
    g = [dict(GYRO, name=f"g{i}") for i in range(3)]
    two = layout(*g[:2], requirements={"observable": ["w_x"], "redundancy": 2})
    c = check_layout(two)
    # neither gyroscope alone is a single point of failure; losing both is the one minimal set
    assert [names for names, _ in c.breaking_sets] == [("g0", "g1")]
    assert c.single_points_of_failure == ()
    three = layout(*g, requirements={"observable": ["w_x"], "redundancy": 2})
    assert check_layout(three).passed
    # a depth sensor's loss breaks p_z; the pairs containing it are not reported again
    mixed = layout(*g[:2], {"type": "depth", "name": "d", "position": [0, 0, 0]},
                   requirements={"observable": ["w_x", "p_z"], "redundancy": 2})  # fmt: skip
    assert [names for names, _ in check_layout(mixed).breaking_sets] == [("d",), ("g0", "g1")]


def test_redundancy_is_skipped_when_observable_fails_and_refuses_too_many_subsets(monkeypatch):
    c = check_layout(layout(GYRO, requirements={"observable": ["p_z"], "redundancy": 1}))
    assert statuses(c) == {"observable": "failed", "redundancy": "skipped"}
    with pytest.raises(InputError, match="observable names no state"):
        check_layout(layout(GYRO), req(redundancy=1))
    monkeypatch.setattr(chk.judging, "MAX_SUBSETS", 2)
    g = [dict(GYRO, name=f"g{i}") for i in range(3)]
    with pytest.raises(InputError, match=r"requirements.redundancy: 1 of 3 sensors is 3 reduced layouts"):
        check_layout(layout(*g, requirements={"observable": ["w_x"], "redundancy": 1}))


def test_the_dynamic_tier_is_judged_as_required():
    # GNSS at the origin with an accelerometer and a gyroscope: along a constant acceleration the
    # body may turn about the specific force unseen; as soon as the acceleration changes direction
    # the attitude is learnt (the smooth-motion tier), so yaw fails any_motion and passes smooth_motion
    lay = layout({"type": "gnss", "position": [0, 0, 0]}, {"type": "accelerometer", "position": [0, 0, 0]},
                 {"type": "gyroscope"})  # fmt: skip
    any_motion = check_layout(lay, req(view="dynamic", observable=("yaw", "p_z")))
    assert not any_motion.passed
    assert any_motion.failures == ("yaw only with smooth motion in the dynamic view (any_motion required)",)
    assert check_layout(lay, req(view="dynamic", observable=("yaw", "p_z"), tier="smooth_motion")).passed
    # depth sensors never see the vertical rate: no tier passes it
    depth3 = load_layout(ROOT / "layouts/depth3.toml")
    never = check_layout(depth3, req(view="dynamic", observable=("w_x",), tier="smooth_motion"))
    assert never.failures == ("w_x never observable in the dynamic view (smooth_motion required)",)


def test_max_sigma_against_a_bound_worked_out_by_hand():
    # one depth sensor at the origin reads p_z plus noise 0.05 m: σ(p_z) = 0.05 m exactly
    lay = layout({"type": "depth", "position": [0, 0, 0], "noise": 0.05}, {"type": "gyroscope"})
    c = check_layout(lay, req(observable=("p_z",), max_sigma=(("p_z", 0.06),)))
    assert c.passed and c.sigma["p_z"] == pytest.approx(0.05, rel=1e-9)
    c = check_layout(lay, req(max_sigma=(("p_z", 0.04),)))
    assert c.failures == ("σ p_z = 0.05 m exceeds 0.04 m; bound of one set of readings, local view",)
    # a state without a bound fails, saying why
    c = check_layout(lay, req(max_sigma=(("p_x", 1.0),)))
    assert c.failures == ("p_x has no bound (not observable); at most 1 m required",)


def test_max_sigma_of_an_angle_is_in_degrees_and_is_rank_sigmas_number():
    from observa.analysis.views import VIEWS

    lay = load_layout(ROOT / "examples/ci/pass.toml")
    report, _ = VIEWS["local"].analyze(lay, sigma=True, compare=False, condition_seconds=0)
    roll = math.degrees(report.sigma["roll"])
    assert check_layout(lay, req(max_sigma=(("roll", roll * 1.01),))).passed
    assert not check_layout(lay, req(max_sigma=(("roll", roll * 0.99),))).passed


def test_max_sigma_after_a_duration_uses_the_bound_over_time():
    from observa.filter.bound import bound_over_time

    lay = layout({"type": "gyroscope", "bias": True}, {"type": "magnetometer"})
    b = bound_over_time(lay, "excite", 5.0, 20.0, 0)
    end = b.sigma[-1, b.states.index("b_gyroscope1_z")]
    lay = replace(lay, rate=20.0)
    c = check_layout(lay, req(max_sigma=(("b_gyroscope1_z", 2 * end),), duration=5.0))
    assert c.passed and c.sigma["b_gyroscope1_z"] == pytest.approx(end, rel=1e-12)
    assert "after 5 s of excite motion at 20 Hz" in c.outcomes[0].summary


def test_a_mistyped_state_is_named_with_its_file_key_and_near_miss():
    lay = layout(GYRO, requirements={"observable": ["w_xx", "yaw"], "max_sigma": {"p_zz": 1.0}})
    assert state_problems(lay, lay.requirements) == [
        "test.toml: requirements.observable: 'w_xx' is not a state of the local view; did you mean 'w_x'?",
        "test.toml: requirements.max_sigma.p_zz: not a state of the local view; did you mean 'p_z'?",
    ]
    with pytest.raises(InputError, match="did you mean 'w_x'"):
        check_layout(lay)
    # the emission view has its own states: roll is not one of them
    assert "not a state of the emission view" in state_problems(lay, req(view="emission", observable=("roll",)))[0]


def test_the_reader_refuses_requirements_that_would_do_nothing():
    cases = {
        "requirements.tier: tiers are the dynamic view's": {"observable": ["p_z"], "tier": "smooth_motion"},
        "requirements.duration: duration says when max_sigma is judged": {"observable": ["p_z"], "duration": 5},
        "requirements: nothing to check": {"view": "local"},
        "requirements.redundancy: says how many sensor losses": {"redundancy": 1, "max_sigma": {"p_z": 1}},
        "requirements.tier: 'never' is not one of": {"view": "dynamic", "observable": ["p_z"], "tier": "never"},
    }
    for message, table in cases.items():
        with pytest.raises(LayoutError, match=message.replace("(", r"\(")):
            layout(GYRO, requirements=table)


def test_sensor_paths_follow_the_tables_and_a_dvls_beams():
    tables = [{"type": "gyroscope"}, {"type": "dvl", "name": "dvl", "position": [0, 0, 0], "beams": {"count": 4, "janus": 30}},
              {"type": "depth", "position": [0, 0, 0]}]  # fmt: skip
    lay = layout(*tables)
    paths = sensor_paths(lay, tables)
    assert paths["gyroscope1"] == ("sensors", 0)
    assert [paths[f"dvl_b{k}"] for k in range(1, 5)] == [("sensors", 1, "name")] * 4
    assert paths["depth1"] == ("sensors", 2)


def test_compare_finds_a_lost_state_and_a_worse_sigma():
    lay = layout({"type": "depth", "position": [0, 0, 0], "noise": 0.05}, GYRO,
                 requirements={"observable": ["p_z"], "max_sigma": {"p_z": 1.0}})  # fmt: skip
    before = snapshot(check_layout(lay))
    noisier = replace(lay, sensors=(replace(lay.sensors[0], noise=0.056), lay.sensors[1]))
    after = check_layout(noisier)
    assert [(x.kind, x.regression) for x in compare(before, after, 0.10)] == [("worse", True)]
    assert compare(before, after, 0.15) == ()
    gone = check_layout(replace(lay, sensors=(lay.sensors[1],)))
    kinds = [x.kind for x in compare(before, gone)]
    assert kinds[0] == "lost" and "failing" not in kinds  # the lost state is the cause
    assert [x.kind for x in compare(None, after)] == ["new"]


def test_a_batch_in_worker_processes_gives_the_answers_of_one_process(monkeypatch):
    lays = [load_layout(ROOT / f"examples/ci/{n}.toml") for n in ("pass", "spof", "fail")]
    jobs = [Job(lay, lay.requirements) for lay in lays]
    serial = check_all(jobs, processes=1)
    monkeypatch.setattr(chk.pool, "PARALLEL_SECONDS", 0.0)
    parallel = check_all(jobs, processes=2)
    assert parallel == serial


TOML = '''\
name = "a # not a comment [[sensors]]"
# [[sensors]]  a comment is no header
[[sensors]]
type = "depth"
position = [
  0.1, # [ a bracket in a comment
  "]", 0.3]
notes = """
[[sensors]]
name = "inside a string"
"""
[[sensors]]
"name" = "second"
[requirements]
observable = ["p_z"]
max_sigma = { p_z = 0.01 }
[requirements.more]
a.b = 1
'''


def test_the_line_locator_is_not_fooled_by_comments_strings_or_multi_line_values():
    lines = key_lines(TOML)
    assert lines[("sensors", 0)] == 3 and lines[("sensors", 0, "position")] == 5
    assert lines[("sensors", 1)] == 12 and lines[("sensors", 1, "name")] == 13
    assert ("sensors", 2) not in lines  # the header inside the multi-line string
    assert line_of(lines, ("requirements", "max_sigma", "p_z")) == 16  # in an inline table: its line
    assert lines[("requirements", "more", "a", "b")] == 18
    assert line_of(lines, ("mounting", "box")) == 1  # nothing written: the first line


DVL = {"type": "dvl", "name": "dvl", "position": [0.3, 0.0, -0.2], "beams": {"count": 4, "janus": 30}, "noise": 0.003}
IMU = ({"type": "gyroscope", "name": "gyro"}, {"type": "accelerometer", "name": "acc", "position": [0, 0, 0]},
       {"type": "magnetometer", "name": "mag"})  # fmt: skip


def test_a_dvl_fails_as_one_instrument_with_all_its_beams():
    tables = [*IMU, DVL]
    lay = layout(*tables, requirements={"view": "dynamic", "observable": ["v_x", "v_y", "v_z"], "redundancy": 1})
    for given in (tables, None):  # with the file's tables, and in process without them
        c = check_layout(lay, tables=given)
        assert "dvl" in c.single_points_of_failure, given
        assert not any(name.startswith("dvl_b") for names, _ in c.breaking_sets for name in names)
    assert [u.name for u in chk.instruments(lay, tables)] == ["gyro", "acc", "mag", "dvl"]
    assert chk.instruments(lay, tables)[3].where == ("sensors", 3, "name")


def test_max_sigma_on_the_prior_alone_fails_as_held_not_learnt():
    gyro = {"type": "gyroscope", "name": "gyro", "noise": 0.001}
    # one gyroscope sees neither position nor attitude: the bounds below are the prior's, generous as they are
    bounds = (("p_x", 20.0), ("roll", 30.0))
    dynamic = check_layout(layout(gyro), req(view="dynamic", observable=("w_x",), max_sigma=bounds))
    assert statuses(dynamic) == {"observable": "passed", "max_sigma.p_x": "failed", "max_sigma.roll": "failed"}
    assert all("held, not learnt" in f for f in dynamic.failures) and "p_x never observable" in dynamic.failures[0]
    timed = check_layout(layout(gyro), req(observable=("w_x",), max_sigma=(("p_x", 1e9), ("w_x", 1.0)), duration=2.0))
    assert statuses(timed)["max_sigma.p_x"] == "failed" and "held, not learnt" in timed.failures[0]
    assert statuses(timed)["max_sigma.w_x"] == "passed"  # read by the gyroscope: learnt
    o = timed.outcomes[-1]
    assert (o.bound, o.unit) == (1.0, "rad/s") and 0 < o.value < 1.0


def test_an_emission_state_no_sensor_of_this_layout_brings_fails_and_a_typo_stays_an_input_error():
    lay = layout({"type": "gyroscope", "name": "g"})
    c = check_layout(lay, req(view="emission", observable=("w_x", "p_z")))
    assert c.failures == ("p_z unseen: no sensor brings it in the emission view",)
    problems = state_problems(lay, req(view="emission", observable=("p_zz", "roll")))
    assert [p.split(": ")[2].split(";")[0] for p in problems] == ["'p_zz' is not a state of the emission view",
                                                                  "'roll' is not a state of the emission view"]
    assert "did you mean 'p_z'?" in problems[0]


def test_regressions_count_the_required_states_unless_all_states_and_each_cause_once():
    depth = {"type": "depth", "name": "d", "position": [0, 0, 0], "noise": 0.05}
    lay = layout(depth, GYRO, requirements={"observable": ["w_x"]})
    before = snapshot(check_layout(lay, with_sigma=True))
    noisier = check_layout(replace(lay, sensors=(replace(lay.sensors[0], noise=0.1), lay.sensors[1])), with_sigma=True)
    assert compare(before, noisier) == ()  # p_z is no state the requirements name
    assert [(x.kind, x.text.split(":")[0]) for x in compare(before, noisier, all_states=True)] == [("worse", "σ p_z worse")]
    # p_z lost: one cause, said once (not again as "observable passed and now fails")
    named = layout(depth, GYRO, requirements={"observable": ["w_x", "p_z"]})
    gone = check_layout(replace(named, sensors=(named.sensors[1],)))
    assert [x.kind for x in compare(snapshot(check_layout(named)), gone) if x.regression] == ["lost"]
