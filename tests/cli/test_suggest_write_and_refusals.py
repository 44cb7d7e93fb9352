"""``observa suggest`` on the command line: bad options exit 2 naming the
option, --write of inline arrays and URDF layouts, checks before the search."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from helpers import run_cli

from observa.layout import load_layout

ROOT = Path(__file__).parents[2]
IMU = """name = "imu only"

[[sensors]]
type = "accelerometer"
name = "imu_acc"
position = [0.0, 0.0, 0.0]

[[sensors]]
type = "gyroscope"
name = "imu_gyro"

[mounting]
box = { min = [-0.5, -0.3, -0.2], max = [0.5, 0.3, 0.2] }
"""


def test_what_crashed_exits_2_naming_the_option(tmp_path):
    imu = tmp_path / "imu.toml"
    imu.write_text(IMU)
    cases = [
        (("--duration", "2", "--view", "emission"), "--duration: a bound over time"),
        (("--add", "range", "--view", "emission"), "--add: a range sensor is not polynomial in the emission view"),
        (("--add", "depth", "--with", "name=foo"), "--with: name: set by the search"),
        (("--add", "depth", "--with", "position=[0, 0, 0]"), "--with: position: set by the search"),
        (("--add", "zero_rate"), "--add: zero_rate: an assertion, not a part"),
    ]
    for args, message in cases:
        r = run_cli("suggest", str(imu), *args)
        assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)


def test_an_inline_sensors_array_is_refused_for_writing_and_nothing_is_written(tmp_path):
    inline = tmp_path / "inline.toml"
    inline.write_text('name = "inline"\nsensors = [\n  { type = "depth", position = [0.5, 0.1, -0.1] },\n'
                      '  { type = "depth", position = [-0.5, 0.15, -0.08] },\n'
                      '  { type = "depth", position = [0.1, -0.2, -0.12] },\n]\n\n'
                      '[mounting]\nbox = { min = [-0.5, -0.3, -0.2], max = [0.5, 0.3, 0.2] }\n')  # fmt: skip
    new = tmp_path / "new.toml"
    r = run_cli("suggest", str(inline), "--add", "depth", "--view", "emission", "--write", str(new))
    assert r.returncode == 2 and "sensors: an inline array" in r.stderr and not new.exists()


def test_a_urdf_layout_written_elsewhere_keeps_its_urdf_and_writing_onto_the_input_is_safe(tmp_path):
    src = tmp_path / "robot"
    src.mkdir()
    shutil.copy(ROOT / "layouts" / "urdf" / "robot.urdf", src / "robot.urdf")
    text = (ROOT / "layouts" / "urdf" / "imu_dvl.toml").read_text()
    (src / "box.toml").write_text(text + '\n[mounting]\nbox = { min = [-0.5, -0.3, -0.2], max = [0.5, 0.3, 0.2] }\n')
    (tmp_path / "out").mkdir()
    new = tmp_path / "out" / "new.toml"
    r = run_cli("suggest", str(src / "box.toml"), "--add", "depth", "--view", "emission", "--json", "--write",
                str(new))  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert 'urdf = "../robot/robot.urdf"' in new.read_text()
    assert load_layout(new).sensors[-1].name == json.loads(r.stdout)["added"][0]["name"]
    # onto the input itself: the file is replaced whole, and loads
    r = run_cli("suggest", str(new), "--view", "emission", "--remove", "1", "--write", str(new))
    assert r.returncode == 0, r.stderr
    assert len(load_layout(new).sensors) == len(load_layout(src / "box.toml").sensors)


def test_removing_an_unnamed_sensor_does_not_rename_the_others(tmp_path):
    dup = tmp_path / "dup.toml"
    body = "".join(f'[[sensors]]\ntype = "depth"\nposition = {p}\n\n' for p in
                   ("[0.5, 0.1, -0.1]", "[0.5, 0.1, -0.1]", "[-0.5, 0.15, -0.08]", "[0.1, -0.2, -0.12]",
                    "[0.1, 0.2, 0.15]"))
    dup.write_text('name = "dup"\n\n' + body)
    new = tmp_path / "new.toml"
    r = run_cli("suggest", str(dup), "--view", "emission", "--remove", "1", "--json", "--write", str(new))
    assert r.returncode == 0, r.stderr
    dropped = json.loads(r.stdout)["drop"]
    kept = [s.name for s in load_layout(new).sensors]
    assert len(dropped) == 1 and dropped[0] not in kept
    assert kept == [n for n in ("depth1", "depth2", "depth3", "depth4", "depth5") if n not in dropped]


def test_remove_with_nothing_determined_is_refused(tmp_path):
    flat = tmp_path / "flat.toml"
    flat.write_text("".join(f'[[sensors]]\ntype = "depth"\nposition = {p}\n\n' for p in
                            ("[0.5, 0.1, 0.0]", "[-0.5, 0.15, 0.0]")))
    r = run_cli("suggest", str(flat), "--view", "emission", "--remove")
    assert r.returncode == 2 and "--remove: this layout determines no state in this view" in r.stderr


def test_options_are_checked_before_the_search(tmp_path):
    imu = tmp_path / "imu.toml"
    imu.write_text(IMU)
    cases = [
        (("--add", "depth", "--step", "nan"), "--step: grid step nan: a positive number of metres"),
        (("--duration", "nan"), "--duration: duration nan: a positive number of seconds"),
        (("--motion", "excite"), "--motion: the trajectory of a bound over time; give --duration too"),
        (("--target", ","), "--target: name at least one state"),
        (("--add", "depth", "--plot", str(tmp_path / "p.xyz")), "an image format matplotlib writes"),
    ]
    for args, message in cases:
        r = run_cli("suggest", str(imu), *args)
        assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)


def test_a_part_without_a_position_is_shown_without_one():
    r = run_cli("suggest", str(ROOT / "layouts" / "depth3_box.toml"), "--add", "gyroscope", "--quiet",
                env={"COLUMNS": "200"})  # fmt: skip
    assert r.returncode == 0 and r.stdout.startswith("Add one gyroscope for w_x, w_y, w_z: gyroscope_new1")
    assert " m;" not in r.stdout and "0.000" not in r.stdout and "bound gap" not in r.stdout
    r = run_cli("suggest", str(ROOT / "layouts" / "depth3_box.toml"), "--add", "gyroscope", env={"COLUMNS": "80"})
    assert "nothing to choose: gyroscopes read the same wherever they sit" in r.stdout
    assert "bound gap" not in r.stdout and "candidate points" not in r.stdout


def test_a_target_of_another_view_is_told_which_view_has_it():
    box = str(ROOT / "layouts" / "depth3_box.toml")
    r = run_cli("suggest", box, "--view", "emission", "--target", "yaw")
    assert r.returncode == 2 and "'yaw': not a state of this view; it is a state of the local and dynamic views" in r.stderr
    r = run_cli("suggest", box, "--target", "R31")
    assert r.returncode == 2 and "it is a state of the emission view" in r.stderr
