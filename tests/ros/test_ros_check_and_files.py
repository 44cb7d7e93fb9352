"""robot_localization files in CI (observa check, annotations at the flag's
line), and a node written as a layout (import) and a layout as a node
(export), each read back."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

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
