"""robot_localization files in CI (observa check, annotations at the flag's
line), and a node written as a layout (import) and a layout as a node
(export), each read back."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from observa.layout import load_layout
from observa.layout.ros import read_ros

from helpers import run_cli

CONFIGS = Path(__file__).parent / "configs"
ROOT = Path(__file__).parents[2]


def copy(tmp_path, name: str = "rl_dual_ekf_navsat_example.yaml") -> Path:
    path = tmp_path / name
    shutil.copy(CONFIGS / name, path)
    return path


def test_check_annotates_the_flag_at_fault(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    copy(tmp_path)
    r = run_cli("check", "rl_dual_ekf_navsat_example.yaml", "--require", "x,y", "--format", "github")
    assert r.returncode == 1
    # the odom node's x and y are the integral of odom0's vx, vy: the x flag of odom0_config (line 19) is at fault;
    # the map node fuses odom1's x and y and holds them
    assert r.stdout.splitlines()[:2] == [
        "::error file=rl_dual_ekf_navsat_example.yaml,line=19,title=observa check%3A observable::x drifts "
        "(read by odom0 only as a rate)",
        "::error file=rl_dual_ekf_navsat_example.yaml,line=19,title=observa check%3A observable::y drifts "
        "(read by odom0 only as a rate)"]  # fmt: skip
    sarif = json.loads(run_cli("check", "rl_dual_ekf_navsat_example.yaml", "--require", "x", "--format",
                               "sarif").stdout)  # fmt: skip
    (result,) = sarif["runs"][0]["results"]
    assert result["locations"][0]["physicalLocation"]["region"]["startLine"] == 19


def test_a_sidecar_states_the_requirements_and_a_bad_one_is_named(tmp_path):
    path = copy(tmp_path)
    side = tmp_path / "rl_dual_ekf_navsat_example.requirements.toml"
    # yaw is learnt only while the robot moves: a smooth_motion tier accepts it
    side.write_text('[requirements]\nnode = "ekf_filter_node_map"\nobservable = ["x", "y", "yaw"]\n'
                    'tier = "smooth_motion"\n')  # fmt: skip
    data = json.loads(run_cli("check", str(path), "--json").stdout)
    (node,) = data["layouts"]
    assert node["passed"] and node["view"] == "ros" and node["verdicts"]["yaw"] == "with_motion"
    side.write_text('[requirements]\nobservable = ["x", "p_z"]\nmax_sigma = { yaww = 1 }\n')
    bad = run_cli("check", str(path))
    assert bad.returncode == 2
    assert "requirements.observable: 'p_z' is not one of robot_localization's variables" in bad.stderr
    assert "requirements.max_sigma: 'yaww' is not one of robot_localization's variables; did you mean 'yaw'?" \
        in bad.stderr  # fmt: skip
    side.unlink()
    missing = run_cli("check", str(path))
    assert missing.returncode == 2 and "give --require VARIABLES (x,y,yaw) or a sidecar" in missing.stderr


def test_a_glob_gives_the_parameter_files_a_directory_its_layouts(tmp_path):
    copy(tmp_path)
    (tmp_path / "workflow.yaml").write_text("on: push\njobs: {}\n")  # not robot_localization's: left alone
    shutil.copy(ROOT / "layouts" / "depth4.toml", tmp_path / "depth4.toml")
    data = json.loads(run_cli("check", str(tmp_path / "*.yaml"), "--require", "roll,pitch", "--json").stdout)
    assert {Path(d["layout"]).name for d in data["layouts"]} == {"rl_dual_ekf_navsat_example.yaml"}
    data = json.loads(run_cli("check", str(tmp_path), "--require", "roll,pitch", "--json").stdout)
    assert {Path(d["layout"]).name for d in data["layouts"]} == {"depth4.toml"}  # a ROS package has other YAML


def test_import_writes_a_layout_every_command_takes(tmp_path):
    out = tmp_path / "map.toml"
    r = run_cli("ros", "import", str(CONFIGS / "rl_dual_ekf_navsat_example.yaml"), "--node", "ekf_filter_node_map",
                "-o", str(out))  # fmt: skip
    assert r.returncode == 0, r.stderr
    text = out.read_text()
    assert "# odom1 (odometry/gps, nav_msgs/Odometry), line 71: x y" in text  # its _config's line
    lay = load_layout(out)
    assert [s.type for s in lay.sensors] == ["twist", "gnss", "orientation", "gyroscope", "accelerometer"]
    rank = json.loads(run_cli("rank", str(out), "--view", "dynamic", "--json").stdout)
    # GPS x y, the wheels' body velocity, gravity-free acceleration, the IMU's roll and pitch: what the node holds
    assert {"p_x", "p_y", "roll", "pitch", "yaw"} <= set(rank["observable"]) and "p_z" in rank["unseen"]
    several = run_cli("ros", "import", str(CONFIGS / "rl_dual_ekf_navsat_example.yaml"))
    assert several.returncode == 2 and "give --node (one of: ekf_filter_node_odom ekf_filter_node_map)" in \
        several.stderr  # fmt: skip


def test_export_fuses_what_each_sensor_gives_and_reads_back(tmp_path):
    r = run_cli("ros", "export", str(ROOT / "layouts" / "robosub.toml"))
    assert r.returncode == 0, r.stderr
    assert "    imu4_config: [false,   # x: an Imu carries no x" in r.stdout
    assert "# mag (magnetometer): robot_localization takes no magnetic field" in r.stdout
    path = tmp_path / "robosub.yaml"
    path.write_text(r.stdout)
    cfg = read_ros(path)
    assert cfg.ros == 2
    # ROS 2 reads it whole; the node's own rules say only what the layout is: nothing reads x or y (or their rates),
    # and four depth sensors are four absolute sources of z (they agree if their covariances are right)
    said = sorted({w.message.split(":")[0] for w in cfg.warnings})
    assert said == ["neither x nor vx is fused", "neither y nor vy is fused",
                    "z has 4 absolute sources (pose0, pose1, pose2, pose3), none differential"]  # fmt: skip
    inputs = {i.name: i.fuses for i in cfg.nodes[0].inputs}
    assert inputs["imu4"] == ("vroll", "vpitch", "vyaw") and inputs["pose0"] == ("z",)
    # robot_localization subtracts gravity from the accelerometers, so they no longer give tilt at rest; only
    # while the body accelerates does the depth's vertical acceleration, against the body's, tell the tilt
    got = json.loads(run_cli("ros", str(path), "--duration", "2", "--json").stdout)["nodes"][0]["variables"]
    assert got["roll"]["verdict"] == "with_motion" and got["z"]["verdict"] == "bounded"


#: A node at 25 Hz with a start known to σ 0.2 m in x, 0.3 m in y, 5° in yaw (variances: 0.04 m², 0.09 m²,
#: (5π/180)² rad²), and process noise 0.01, 0.04, 0.09 on ax ay az (m²/s⁴ per s).
NODE = """ekf_node:
  ros__parameters:
    frequency: 25.0
    odom0: wheel/odom
    odom0_config: [false, false, false,  false, false, false,  true, true, true,  false, false, true,
                   false, false, false]
    imu0: imu/data
    imu0_config: [false, false, false,  true, true, true,  false, false, false,  true, true, true,
                  true, true, true]
    imu0_remove_gravitational_acceleration: true
    initial_estimate_covariance: [0.04, 0.09, 0.01, 0.0001, 0.0001, 0.007615435494667926,
                                  0.25, 0.25, 0.25, 0.01, 0.01, 0.01, 0.5, 0.5, 0.5]
    process_noise_covariance: [0.05, 0.05, 0.06, 0.03, 0.03, 0.06, 0.025, 0.025, 0.04,
                               0.01, 0.01, 0.02, 0.01, 0.04, 0.09]
"""


def test_import_takes_the_node_s_frequency_start_and_process_noise(tmp_path):
    import math
    import tomllib

    from observa.filter.bound import bound_over_time

    (tmp_path / "bot.yaml").write_text(NODE)
    (tmp_path / "noise.toml").write_text('["wheel/odom"]\nlinear_velocity = 0.05\nangular_velocity = 0.01\n'
                                         'rate = "5 Hz"\n')  # fmt: skip
    out = tmp_path / "bot.toml"
    r = run_cli("ros", "import", str(tmp_path / "bot.yaml"), "--noise", str(tmp_path / "noise.toml"), "-o", str(out))
    assert r.returncode == 0, r.stderr
    table = tomllib.loads(out.read_text())
    # frequency is the filter's step; process noise of ax ay az (m²/s⁴ per s) is the acceleration's random
    # walk, the largest of the three, √0.09 = 0.3 m/s² per √s
    assert table["model"] == {"rate": 25.0, "a_random_walk": pytest.approx(0.3)}
    # [prior] is σ = √ of the diagonal, angles in degrees: √0.04 m, √0.09 m, √((5π/180)²) rad = 5°
    prior = table["prior"]
    assert (prior["p_x"], prior["p_y"], prior["yaw"], prior["v_x"]) == pytest.approx((0.2, 0.3, 5.0, 0.5))
    # the wheels publish at 5 Hz (--noise), the IMU at the node's 25 Hz (no rate of its own: assumed, said)
    rates = {s["name"]: s.get("rate") for s in table["sensors"]}
    assert rates == {"odom0_twist1": 5.0, "odom0_twist2": 5.0, "imu0_attitude": None, "imu0_gyro": None,
                     "imu0_accel": None}  # fmt: skip
    assert "# rate assumed: the node's 25 Hz" in out.read_text()
    lay = load_layout(out)
    b = bound_over_time(lay, "excite", 1.0, lay.rate, 0)
    at = {s: j for j, s in enumerate(b.states)}
    # nothing reads x or y at t = 0 (the wheels give velocity): their σ then is the node's start, 0.2 m, 0.3 m;
    # the start of yaw is 5° (the orientation reading takes it lower at once)
    assert (b.sigma[0, at["p_x"]], b.sigma[0, at["p_y"]]) == pytest.approx((0.2, 0.3))
    assert b.prior[at["yaw"]] == pytest.approx(math.radians(5.0)) and b.sigma[0, at["yaw"]] < b.prior[at["yaw"]]
    assert b.sensors["odom0_twist1"][0] == 5.0 and b.sensors["imu0_gyro"][0] == 25.0
    # observa ros says the same of the node: the wheels at 5 Hz from --noise, the IMU at the node's 25 Hz
    got = json.loads(run_cli("ros", str(tmp_path / "bot.yaml"), "--noise", str(tmp_path / "noise.toml"),
                             "--duration", "1", "--json").stdout)["nodes"][0]  # fmt: skip
    assert {s["name"]: (s["rate"], s["assumed_rate"]) for s in got["sensors"]} == {
        "odom0_twist1": (5.0, False), "odom0_twist2": (5.0, False), "imu0_attitude": (25.0, True),
        "imu0_gyro": (25.0, True), "imu0_accel": (25.0, True)}  # fmt: skip
    # nothing reads position, so the start's 0.2 m is never taken away: x's σ only grows from it
    assert got["frequency"] == 25.0 and got["variables"]["x"]["verdict"] == "drifting"
    assert got["variables"]["x"]["sigma"] >= 0.2 and got["variables"]["y"]["sigma"] >= 0.3
