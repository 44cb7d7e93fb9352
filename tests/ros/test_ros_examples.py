"""robot_localization's own examples and configurations as robots publish them
(tests/ros/configs, provenance in its README), each with the physics of what
its filter nodes can and cannot estimate."""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import pytest

from observa.analysis.ros import analyze_ros
from observa.layout.ros import read_ros

from helpers import run_cli, validator

CONFIGS = Path(__file__).parent / "configs"
#: Short runs where σ is looked at; the verdicts are read off the observability matrices alone.
DURATION = 4.0


@lru_cache(maxsize=None)
def report(name: str, node: str | None = None, duration: float | None = None):
    return analyze_ros(read_ros(CONFIGS / name), node, duration)


def verdicts(name: str, node: str | None = None) -> dict:
    r = report(name, node)
    return {n.name: {v: var.verdict for v, var in n.variables.items()} for n in r.nodes}


def with_verdict(table: dict, verdict: str) -> set:
    return {v for v, got in table.items() if got == verdict}


@pytest.mark.parametrize("name", ["rl_dual_ekf_navsat_example.yaml", "rl_dual_ekf_navsat_example_ros1.yaml"])
def test_the_dual_example_odom_node_drifts_where_only_velocities_reach(name):
    node = next(iter(verdicts(name).values()))
    # odom0 gives the wheels' vx vy vz vyaw and imu0 roll, pitch, rates and acceleration: position is their
    # integral and yaw the integral of vyaw, so x, y, z and yaw drift; gravity's direction bounds roll and pitch
    assert with_verdict(node, "drifting") == {"x", "y", "z", "yaw"}
    assert {"roll", "pitch", "vx", "vy", "vz", "vroll", "vpitch", "vyaw", "ax", "ay", "az"} == with_verdict(node, "bounded")
    assert report(name).nodes[0].variables["x"].sources == ("odom0",)


def test_the_odom_node_drifts_as_a_random_walk_of_the_wheels():
    odom = report("rl_dual_ekf_navsat_example.yaml", "ekf_filter_node_odom", DURATION).nodes[0]
    # from a start known to 1e-9 m², x is the integral of a velocity read with white noise: σ grows as √t
    assert odom.variables["x"].growth["power"] == pytest.approx(0.5, abs=0.15)
    assert odom.variables["roll"].growth is None and odom.variables["roll"].sigma < 0.01


@pytest.mark.parametrize("name", ["rl_dual_ekf_navsat_example.yaml", "rl_dual_ekf_navsat_example_ros1.yaml"])
def test_the_dual_example_map_node_bounds_x_y_and_learns_yaw_while_moving(name):
    r = report(name)
    odom, node = (verdicts(name)[n.name] for n in r.nodes)
    # odom1, navsat_transform's GPS odometry, fixes x and y; the heading is the angle between the track the
    # GPS sees and the body velocity the wheels give: known while moving, lost when the robot stands still
    assert {"x", "y"} <= with_verdict(node, "bounded")
    assert with_verdict(node, "with_motion") == {"yaw"}
    assert with_verdict(node, "drifting") == {"z"}  # nothing reads the height, only vz
    assert [s.name for s in r.skipped] == ["navsat_transform"]


def test_robot_localization_s_template_bounds_everything_it_reads():
    node = verdicts("rl_ekf.yaml")["ekf_filter_node"]
    # odom0 x y (absolute), odom1 z, imu0 roll pitch yaw (absolute), twist0 and the rates: all 15 bounded
    assert with_verdict(node, "bounded") == set(node)
    keys = {w.key for w in report("rl_ekf.yaml").nodes[0].warnings}
    assert {"odom0_config", "odom1_config", "use_control"} <= keys  # pose and twist of one odometry; the control term


@pytest.mark.parametrize("name", ["husky_ros1.yaml", "husky_ros2.yaml"])
def test_husky_in_two_d_mode_fixes_the_plane_and_drifts_in_it(name):
    node = next(iter(verdicts(name).values()))
    # two_d_mode holds z, roll, pitch and their rates at zero; the wheels' twist and a differential IMU
    # (its yaw read as a rate) leave position and heading to integrate
    assert with_verdict(node, "fixed") == {"z", "roll", "pitch", "vz", "vroll", "vpitch", "az"}
    assert with_verdict(node, "drifting") == {"x", "y", "yaw"}
    warned = [w for w in report(name).nodes[0].warnings if "two_d_mode replaces" in w.message]
    assert {w.key for w in warned} == {"odom0_config", "imu0_config"}  # vz, roll, pitch, vroll, vpitch thrown away


def test_jackal_traded_a_bounded_yaw_for_a_drifting_one():
    # 2015: the IMU's absolute yaw (a magnetometer's) bounds the heading; today it is off ("Disable absolute yaw
    # in default imu configuration"), and the heading is the integral of the rates
    assert verdicts("jackal_2015.yaml")["jackal_2015"]["yaw"] == "bounded"
    assert verdicts("jackal.yaml")["jackal"]["yaw"] == "drifting"
    node = read_ros(CONFIGS / "jackal_2015.yaml").nodes[0]
    # the anchors and !degrees read as rosparam reads them: Q_R is 90 degrees in radians, aliased into the matrix
    assert node.process_noise[3][3] == pytest.approx(1.5707963267948966)
    assert node.process_noise[0][0] == 0.1


def test_ridgeback_2015_reads_its_old_twelve_flags_and_skips_its_controllers():
    cfg = read_ros(CONFIGS / "ridgeback_2015.yaml")
    assert [n.name for n in cfg.nodes] == ["ekf_localization"]
    assert [s.name for s in cfg.skipped] == ["ridgeback_joint_publisher", "ridgeback_velocity_controller"]
    messages = {(w.line, w.key): w.message for w in cfg.warnings}
    assert "the old 12-value form" in messages[(47, "odom0_config")]
    assert "_differential does nothing" in messages[(51, "odom0_differential")]  # it fuses twist only
    node = verdicts("ridgeback_2015.yaml")["ekf_localization"]
    assert with_verdict(node, "drifting") == {"x", "y", "z", "yaw"}


def test_heron_learns_its_heading_from_the_gps_track_while_it_moves():
    node = verdicts("heron.yaml")["heron"]
    # a surface vessel in two_d_mode: GPS x y and a twist vx vy; no compass, so yaw is learnt only under way
    assert {"x", "y"} <= with_verdict(node, "bounded") and with_verdict(node, "with_motion") == {"yaw"}
    keys = {w.key for w in report("heron.yaml").nodes[0].warnings}
    assert {"twist0_differential", "twist0_relative"} <= keys  # not parameters of a twist input


def test_the_cougars_auv_throws_away_what_two_d_mode_overwrites():
    cfg = read_ros(CONFIGS / "cougars_auv.yaml")
    assert cfg.ros == 2 and [n.name for n in cfg.nodes] == ["/coug1/ekf_node"]
    messages = [w.message for w in cfg.warnings]
    assert any("x has 2 absolute sources (odom0, pose0)" in m for m in messages)  # GPS and dead reckoning fight
    assert any("replaces roll, pitch with 0" in m for m in messages)  # an AUV in two_d_mode loses its tilt
    assert any("takes gravity" in m for m in messages)  # ax ay without gravity removed
    node = verdicts("cougars_auv.yaml")["/coug1/ekf_node"]
    assert {"x", "y", "yaw"} <= with_verdict(node, "bounded") and "roll" in with_verdict(node, "fixed")


def test_the_command_runs_one_node_and_its_json_follows_the_schema():
    path = str(CONFIGS / "rl_dual_ekf_navsat_example.yaml")
    r = run_cli("ros", path, "--node", "ekf_filter_node_map", "--duration", "2", "--json")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    validator("ros").validate(data)
    (node,) = data["nodes"]
    assert node["variables"]["yaw"]["verdict"] == "with_motion" and node["world_frame"] == "map"
    assert {i["name"]: i["fuses"] for i in node["inputs"]}["odom1"] == ["x", "y"]
    assert node["inputs"][1]["line"] == 70 and node["variables"]["z"]["growth"]["power"] > 0
    # GPS odometry is a GNSS fix of σ 1.5 m (assumed: said), averaged over 60 fixes with the wheels' help
    assert node["variables"]["x"]["sigma"] < 0.5 and "x" in node["sensors"][1]["assumed_noise"]
    text = run_cli("ros", path, "--node", "ekf_filter_node_map", "--duration", "2", env={"COLUMNS": "80"}).stdout
    assert "drifting: z" in text.splitlines() and all(len(line) <= 80 for line in text.splitlines())
    bad = run_cli("ros", path, "--node", "ekf_filter_node_mapp")
    assert bad.returncode == 2 and "did you mean 'ekf_filter_node_map'?" in bad.stderr
