"""Parameter files broken the ordinary ways, and hostile ones: exit 2 (or a
warning where the node would still run) naming the file, line, key and what
to write instead, every problem of a file in one run.  The broken files are
robot_localization's own dual example with the mistake written in, here."""

from __future__ import annotations

from pathlib import Path

import pytest

from observa.errors import LayoutError
from observa.layout.ros import read_ros, ros_from_text

from helpers import run_cli

DUAL = (Path(__file__).parent / "configs" / "rl_dual_ekf_navsat_example.yaml").read_text()
HUSKY = (Path(__file__).parent / "configs" / "husky_ros1.yaml").read_text()


def broken(old: str, new: str, text: str = DUAL) -> str:
    assert text.count(old) >= 1, old
    return text.replace(old, new, 1)


def problems(text: str, source: str = "dual.yaml") -> list:
    with pytest.raises(LayoutError) as info:
        ros_from_text(text, source)
    return info.value.problems


def test_a_config_of_twelve_flags_is_refused_by_ros_2_and_read_by_ros_1():
    twelve = "odom0_config: [false, false, false,\n                  false, false, false,\n" \
             "                  true,  true,  true,\n                  false, false, true]\n"  # fmt: skip
    text = broken("odom0_config: [false, false, false,\n                  false, false, false,\n"
                  "                  true,  true,  true,\n                  false, false, true,\n"
                  "                  false, false, false]\n", twelve)  # fmt: skip
    assert problems(text)[0] == ("dual.yaml:19: odom0_config: 12 flags; a _config has 15, one per variable: x y z roll "
                                 "pitch yaw vx vy vz vroll vpitch vyaw ax ay az")  # fmt: skip
    # ROS 1 reads the first 12 and takes the accelerations as false: the node runs, with a warning
    ros1 = broken("imu0_config: [false, false, false,\n              true, true, true,\n"
                  "              false, false, false,\n              true, true, true,\n"
                  "              false, false, false]", "imu0_config: [false, false, false,\n              true, true, true,\n"
                  "              false, false, false,\n              true, true, true]", HUSKY)  # fmt: skip
    cfg = ros_from_text(ros1, "husky.yaml")
    assert cfg.nodes[0].inputs[1].fuses == ("roll", "pitch", "yaw", "vroll", "vpitch", "vyaw")
    (old,) = [w for w in cfg.warnings if "12 flags" in w.message]
    assert "(the old 12-value form, without accelerations)" in old.message and (old.line, old.key) == (21, "imu0_config")


def test_a_missing_comma_reads_as_one_string_and_says_where():
    text = broken("                  true,  true,  true,\n                  false, false, true,",
                  "                  true,  true,  true,\n                  false false, true,")  # fmt: skip
    assert problems(text) == ["dual.yaml:22: odom0_config[9]: 'false false' is one string: a comma is missing between "
                              "false and false; write false, false"]  # fmt: skip


def test_a_key_given_twice_names_both_lines():
    text = broken("    frequency: 30.0\n", "    frequency: 30.0\n    frequency: 50.0\n")
    assert problems(text)[0] == ("dual.yaml:6: ekf_filter_node_odom.ros__parameters.frequency: given twice (lines 5 "
                                 "and 6); YAML keys are unique and ROS keeps only one: remove one")  # fmt: skip


def test_a_fraction_is_a_string_to_yaml():
    text = broken("    sensor_timeout: 0.1\n", "    sensor_timeout: 1/50\n")
    assert problems(text) == ["dual.yaml:6: sensor_timeout: expected a number, got the string '1/50' (YAML does not "
                              "compute: write the value itself): ROS 2 refuses the file"]  # fmt: skip
    # ROS 1 falls back on the default and runs: a warning, and observa uses the default too
    cfg = ros_from_text(broken("frequency: 50\n", "frequency: 50\nsensor_timeout: 1/50\n", HUSKY), "husky.yaml")
    assert [w.key for w in cfg.warnings][:1] == ["sensor_timeout"] and "ROS 1 ignores it" in cfg.warnings[0].message


def test_a_copied_imu_block_that_kept_imu0_config_is_two_problems_in_one_run():
    block = ("    imu1: imu/data2\n    imu0_config: [false, false, false,\n                  true,  true,  false,\n"
             "                  false, false, false,\n                  true,  true,  true,\n"
             "                  true,  true,  true]\n")  # fmt: skip
    text = broken("    imu0_differential: false\n", "    imu0_differential: false\n" + block)
    got = problems(text)
    # the second imu0_config is a duplicate key (an error); imu1 then has no config (a warning), both at once
    assert got[0].startswith("dual.yaml:36: ekf_filter_node_odom.ros__parameters.imu0_config: given twice (lines 29 "
                             "and 36)")  # fmt: skip
    assert any(p.startswith("dual.yaml:35: imu1: warning: imu1 has no imu1_config, so it fuses nothing") for p in got)


def test_ros_2_refuses_an_integer_for_a_double_and_a_list_of_mixed_numbers():
    text = broken("    frequency: 30.0\n", "    frequency: 30\n")
    text = broken("process_noise_covariance: [1e-3, 1e-3, 1e-3,", "process_noise_covariance: [1e-3, 0, 1e-3,", text)
    got = problems(text)
    assert got[0] == ("dual.yaml:5: frequency: 30 is an integer, and ROS 2 refuses it where the node expects a double "
                      "('expected [double] got [integer]'): write 30.0")  # fmt: skip
    assert got[1].startswith("dual.yaml:41: process_noise_covariance: mixes integers and decimals (0 at line 41)")


def test_inputs_after_a_gap_are_never_read():
    cfg = ros_from_text(broken("    odom1: odometry/gps", "    odom2: odometry/gps"), "dual.yaml")
    warning = next(w for w in cfg.warnings if w.key == "odom2")
    assert warning.line == 70 and "stops at the first gap (no odom1): odom2 is never read; rename it odom1" in \
        warning.message  # fmt: skip
    assert [i.name for i in cfg.nodes[1].inputs] == ["odom0", "imu0"]


@pytest.mark.parametrize("text, message", [
    ("a: &a [x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\nc: &c [*b, *b, *b, *b, *b, *b, "
     "*b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]\ne: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d]\n"
     "f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e]\ng: [*f, *f, *f, *f, *f, *f, *f, *f, *f]\n",
     "its aliases expand past 100,000 values (a 'billion laughs' file); refused"),
    ("ekf:\n  ros__parameters:\n    frequency: !!python/object/apply:os.system ['echo pwned']\n",
     "a Python tag (!!python/object/apply:os.system) builds objects when a file is loaded; refused"),
])  # fmt: skip
def test_hostile_yaml_is_refused_safely(text, message):
    got = problems(text, "evil.yaml")
    assert any(message in p for p in got), got


def test_the_command_says_them_all_and_exits_2(tmp_path):
    path = tmp_path / "dual.yaml"
    path.write_text(broken("    sensor_timeout: 0.1\n", "    sensor_timeout: 1/50\n", broken("    frequency: 30.0\n",
                                                                                          "    frequency: 30\n")))
    r = run_cli("ros", str(path))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "dual.yaml:5: frequency: 30 is an integer" in r.stderr and "dual.yaml:6: sensor_timeout:" in r.stderr
    assert run_cli("ros", str(tmp_path / "nothing.yaml")).returncode == 2
    (tmp_path / "empty.yaml").write_text("# nothing\n")
    empty = run_cli("ros", str(tmp_path / "empty.yaml"))
    assert empty.returncode == 2 and "empty.yaml:1: expected parameters" in empty.stderr


def test_a_file_with_no_filter_node_says_so():
    with pytest.raises(LayoutError, match="no robot_localization filter node here"):
        ros_from_text("amcl:\n  ros__parameters:\n    alpha1: 0.2\n", "nav2.yaml")
    cfg = read_ros(Path(__file__).parent / "configs" / "ridgeback_2015.yaml")
    assert cfg.skipped[0].why.startswith("not a robot_localization filter node")
