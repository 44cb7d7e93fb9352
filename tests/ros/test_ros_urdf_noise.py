"""--noise FILE (what the messages carry) and --urdf (URDF or xacro: where each
topic's frame is) for observa ros."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from observa.errors import LayoutError
from observa.layout.ros.robot import read_robot

from helpers import run_cli

DUAL = Path(__file__).parent / "configs" / "rl_dual_ekf_navsat_example.yaml"
XACRO = """<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="bot">
  <xacro:property name="imu_x" value="0.2"/>
  <xacro:macro name="mount" params="name x yaw">
    <link name="${name}_link"/>
    <joint name="${name}_joint" type="fixed"><parent link="base_link"/><child link="${name}_link"/>
      <origin xyz="${x} 0 0.1" rpy="0 0 ${yaw}"/></joint>
  </xacro:macro>
  <link name="base_link"/>
  <xacro:mount name="imu" x="${imu_x}" yaw="${pi/2}"/>
  <xacro:mount name="gps" x="-0.3" yaw="0"/>
</robot>
"""


def test_a_xacro_is_expanded_and_a_find_is_refused(tmp_path):
    path = tmp_path / "bot.urdf.xacro"
    path.write_text(XACRO)
    robot = read_robot(path)
    # the macro placed imu_link 0.2 m ahead, 0.1 m up, turned a quarter turn in yaw
    assert robot.pose("imu_link", "base_link") == ((0.2, 0.0, 0.1), (0.0, 0.0, 90.0))
    found = tmp_path / "with_find.xacro"
    found.write_text(XACRO.replace('<link name="base_link"/>', '<link name="base_link"/>\n  <xacro:include '
                                   'filename="$(find husky_description)/urdf/decorations.urdf.xacro"/>'))
    with pytest.raises(LayoutError, match=r"\$\(find husky_description\) cannot be resolved here \(no ROS package "
                                          r"path"):  # fmt: skip
        read_robot(found)


def test_noise_and_links_reach_the_sensors(tmp_path):
    (tmp_path / "bot.xacro").write_text(XACRO)
    (tmp_path / "noise.toml").write_text('["imu/data"]\norientation = 0.02\nangular_velocity = 0.001\n'
                                         'linear_acceleration = "0.05 m/s^2"\n\n'
                                         '["odometry/gps"]\nposition = 2.5\nlink = "gps_link"\n')  # fmt: skip
    r = run_cli("ros", str(DUAL), "--node", "ekf_filter_node_map", "--urdf", str(tmp_path / "bot.xacro"), "--noise",
                str(tmp_path / "noise.toml"), "--duration", "2", "--json")  # fmt: skip
    assert r.returncode == 0, r.stderr
    sensors = {s["name"]: s for s in json.loads(r.stdout)["nodes"][0]["sensors"]}
    # imu/data's frame is imu_link (named after the topic: guessed), gps's the noise file's link
    assert sensors["imu0_gyro"]["assumed_noise"] == [] and sensors["odom0_twist"]["assumed_noise"] != []
    from observa.cli.ros import load

    _, noise, links = load(str(DUAL), str(tmp_path / "bot.xacro"), str(tmp_path / "noise.toml"))
    assert links["imu/data"] == ((0.2, 0.0, 0.1), (0.0, 0.0, 90.0)) and links["odometry/gps"][0] == (-0.3, 0.0, 0.1)
    assert noise["imu/data"]["sigma"]["ax"] == 0.05 and noise["odometry/gps"]["sigma"]["y"] == 2.5


def test_a_bad_noise_file_is_named_whole(tmp_path):
    (tmp_path / "noise.toml").write_text('["imu/data"]\norientaton = 0.02\nyaw = -1\n')
    r = run_cli("ros", str(DUAL), "--noise", str(tmp_path / "noise.toml"))
    assert r.returncode == 2
    assert "imu/data.orientaton: unknown key; did you mean 'orientation'?" in r.stderr
    assert "imu/data.yaw: expected a σ above zero (SI units), got -1" in r.stderr
    links = tmp_path / "links.toml"
    links.write_text('["imu/data"]\nlink = "imu_link"\n')
    r = run_cli("ros", str(DUAL), "--noise", str(links))
    assert r.returncode == 2 and "it names links; give the robot's --urdf too" in r.stderr


def test_a_topic_s_rate_and_correlation_time_become_its_sensors_keys():
    from observa.layout.ros import read_ros
    from observa.layout.ros.mapping import plan
    from observa.layout.ros.noise import noise_from_table

    noise = noise_from_table({"odometry/gps": {"position": 1.5, "rate": "1 Hz", "correlation_time": "1 min"}})
    assert (noise["odometry/gps"]["rate"], noise["odometry/gps"]["correlation_time"]) == (1.0, 60.0)
    node = read_ros(DUAL).node("ekf_filter_node_map")
    sensors = {s["name"]: s for s in plan(node, noise).table["sensors"]}
    # the GPS fix reads once a second with an error correlated over a minute; the others, without a rate of their
    # own, read at the layout's rate (the node's 30 Hz frequency) with white errors
    assert (sensors["odom1_position"]["rate"], sensors["odom1_position"]["correlation_time"]) == (1.0, 60.0)
    assert "rate" not in sensors["odom0_twist"] and plan(node, noise).table["model"]["rate"] == 30.0
    with pytest.raises(LayoutError) as bad:
        noise_from_table({"gps": {"rate": 0, "correlation_time": "5 m"}}, "n.toml")
    assert bad.value.problems == ["n.toml: gps.rate: expected a rate in Hz above 0 and at most 10000, got 0",
                                  "n.toml: gps.correlation_time: '5 m' is not a time, as \"60 s\""]  # fmt: skip
