"""Poses from a URDF: fixed joints composed from base_link to a sensor's link,
and every way a URDF or a link can be wrong, as a layout error (exit code 2)."""

from __future__ import annotations

import json
import math
import resource
import time
from pathlib import Path

import numpy as np
import pytest

from helpers import run_cli
from observa.errors import LayoutError
from observa.layout import load_layout
from observa.layout.urdf import UrdfProblem, parse_urdf
from observa.model.kinematics import rotation_zyx

ROOT = Path(__file__).parents[2]
BAD = ROOT / "tests" / "bad_layouts" / "urdf"
EXAMPLE = ROOT / "layouts" / "urdf" / "imu_dvl.toml"

# file -> the exact problem line(s) after "<file>: "
EXPECTED = {
    "link_missing.toml": ["sensors[0].link: sensor 'imu': link 'imu_lnk' is not a link of robot.urdf; "
                          "did you mean 'imu_link'?"],
    "revolute.toml": ["sensors[0].link: sensor 'camera_acc': link 'camera_link' hangs from base_link 'base_link' "
                      "through joint 'pan' (robot.urdf line 18), which is revolute, not fixed: a sensor's "
                      "mounting pose must not move"],
    "not_below.toml": ["sensors[0].link: sensor 'world_depth': link 'world' is not below base_link 'base_link' in "
                       "robot.urdf: its chain of joints ends at the root link 'world'"],
    "bad_origin.toml": ["sensors[0].link: sensor 'acc': joint 'bad_joint' (robot.urdf line 28): origin "
                        "xyz='0.1 0.2': expected 3 finite numbers (metres)"],
    "malformed.toml": ["urdf: malformed.urdf line 9, column 3: XML syntax error: mismatched tag"],
    "laughs.toml": ["urdf: laughs.urdf line 3: declares the entity 'lol'; refused, never expanded (entity "
                    "expansion is how a billion-laughs file turns 1 KB into gigabytes)"],
    "missing_urdf.toml": [f"urdf: nowhere.urdf: no such file ({BAD / 'nowhere.urdf'}; a relative urdf is read "
                          "from the layout's folder)"],
    "link_without_urdf.toml": ["sensors[0].link: sensor 'imu' names link 'imu_link', but the layout names no "
                               'URDF: add urdf = "robot.urdf" and base_link = "base_link" at the top'],
    "link_and_position.toml": ["sensors[0]: sensor 'imu': give link (its pose from the URDF) or position, not both"],
    "base_link_missing.toml": ["base_link: base_link 'base' is not a link of robot.urdf; did you mean 'base_link'?"],
    "link_on_zero_rate.toml": ["sensors[0].link: sensor 'zero_rate1': a zero_rate reads the same anywhere and in "
                               "any orientation, so it takes no pose from a link; remove 'link'"],
    "urdf_unused.toml": ['urdf: no sensor names a link; give a sensor link = "..." or remove urdf and base_link'],
}  # fmt: skip


def test_every_bad_urdf_layout_has_an_expectation():
    assert sorted(p.name for p in BAD.glob("*.toml")) == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_bad_urdf_layout_problems(name):
    path = BAD / name
    with pytest.raises(LayoutError) as info:
        load_layout(path)
    assert info.value.problems == [f"{path}: {line}" for line in EXPECTED[name]]


@pytest.mark.parametrize("name", sorted(EXPECTED))
@pytest.mark.parametrize("command", ["rank", "resolve"])
def test_bad_urdf_layout_is_exit_2_with_the_message(name, command):
    path = BAD / name
    result = run_cli(command, str(path))
    expected = "".join(f"{path}: {line}\n" for line in EXPECTED[name])
    assert (result.returncode, result.stdout) == (2, "")
    assert result.stderr == "observa: error: " + expected if len(EXPECTED[name]) == 1 else expected


def test_billion_laughs_is_refused_not_expanded():
    """Ten levels of ten: 10^9 'lol's if expanded.  Refused in milliseconds, with no memory to speak of."""
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    start = time.perf_counter()
    with pytest.raises(UrdfProblem, match=r"declares the entity 'lol'; refused, never expanded"):
        parse_urdf((BAD / "laughs.urdf").read_bytes(), "laughs.urdf")
    assert time.perf_counter() - start < 1.0
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 50_000  # KiB


def test_an_external_entity_is_never_read(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("top secret")
    text = (f'<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY s SYSTEM "file://{secret}">]>\n'
            '<robot><link name="&s;"/></robot>')  # fmt: skip
    with pytest.raises(UrdfProblem, match=r"^r.urdf line 2: declares the entity 's'; refused") as info:
        parse_urdf(text.encode(), "r.urdf")
    assert "top secret" not in str(info.value)


def test_xacro_and_structural_problems_all_at_once():
    text = b"""<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="d" value="0.1"/>
  <link name="a"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="j2" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="j3" type="fixed"><child link="b"/></joint>
</robot>"""
    with pytest.raises(UrdfProblem) as info:
        parse_urdf(text, "r.urdf")
    assert info.value.problems == [
        "r.urdf line 2: <xacro:property> is xacro, not URDF: expand it first (xacro robot.urdf.xacro > robot.urdf)",
        "r.urdf line 4: link 'a' is defined twice (also line 3)",
        "r.urdf line 7: joint 'j2' gives link 'b' a second parent (also joint 'j1', line 6); a URDF is a tree",
        "r.urdf line 8: joint 'j3' has no <parent link>",
    ]


def test_a_bad_link_and_other_mistakes_are_reported_together(tmp_path):
    (tmp_path / "robot.urdf").write_bytes((BAD / "robot.urdf").read_bytes())
    path = tmp_path / "two.toml"
    path.write_text('urdf = "robot.urdf"\nbase_link = "base_link"\n'
                    '[[sensors]]\ntype = "accelerometer"\nlink = "camera_link"\nnoise = -1\n'
                    '[[sensors]]\ntype = "depth"\nlink = 3\n')  # fmt: skip
    with pytest.raises(LayoutError) as info:
        load_layout(path)
    assert [p.removeprefix(f"{path}: ").split(" (")[0] for p in info.value.problems] == [
        "sensors[0].link: sensor 'accelerometer1': link 'camera_link' hangs from base_link 'base_link' through "
        "joint 'pan'",
        "sensors[0].noise: must be at least 0, got -1",
        "sensors[1].link: expected the name of a URDF link, got a number",
    ]


def _numbers_twin(tmp_path) -> Path:
    """layouts/urdf/imu_dvl.toml with the poses worked out by hand from robot.urdf:
    imu = hull (0, 0, -0.05) + tray (0.10, 0.02, 0.08) + Rz(90)·(0.03, 0, 0.01), turned Rz(90)·Rx(180);
    mag = mast (-0.02, -0.03, 0.18) + (0, 0, 0.12), pitched 10 degrees; the depth sensors 0.05 below their joints."""
    path = tmp_path / "numbers.toml"
    path.write_text("""name = "URDF submarine"
frame = "FLU"
[[sensors]]
type = "accelerometer"
name = "imu_acc"
position = [0.10, 0.05, 0.04]
rotation = [180, 0, 90]
noise = 0.02
[[sensors]]
type = "gyroscope"
name = "imu_gyro"
rotation = [180, 0, 90]
noise = 0.001
bias = true
[[sensors]]
type = "magnetometer"
name = "mag"
rotation = [0, 10, 0]
[[sensors]]
type = "depth"
name = "depth_bow"
position = [0.45, 0.05, 0.02]
[[sensors]]
type = "depth"
name = "depth_stern"
position = [-0.40, -0.06, -0.02]
[[sensors]]
type = "depth"
name = "depth_port"
position = [0.05, 0.22, -0.04]
""")
    return path


def test_the_urdf_layout_reads_as_its_numbers(tmp_path):
    urdf, numbers = load_layout(EXAMPLE), load_layout(_numbers_twin(tmp_path))
    assert urdf.sensors == numbers.sensors
    assert all(isinstance(c, float) for s in urdf.sensors for c in (*s.position, *s.rotation))
    assert urdf == type(urdf)(**{**numbers.__dict__, "source": urdf.source})


@pytest.mark.parametrize("view", ["emission", "local", "dynamic"])
def test_rank_answers_the_same_for_the_urdf_and_the_numbers(view, tmp_path):
    urdf = run_cli("rank", str(EXAMPLE), "--view", view, "--json")
    numbers = run_cli("rank", str(_numbers_twin(tmp_path)), "--view", view, "--json")
    assert urdf.returncode == numbers.returncode == 0, urdf.stderr + numbers.stderr
    a, b = json.loads(urdf.stdout), json.loads(numbers.stdout)
    assert a.pop("layout") == b.pop("layout") == "URDF submarine"
    assert a == b
    assert a["rank"] > 0


def _chain(rng, n: int) -> tuple[bytes, list]:
    links = [f"l{i}" for i in range(n + 1)]
    origins = [(rng.uniform(-1, 1, 3), rng.uniform(-math.pi, math.pi, 3)) for _ in range(n)]
    joints = "".join(
        f'<joint name="j{i}" type="fixed"><parent link="l{i}"/><child link="l{i + 1}"/>'
        f'<origin xyz="{" ".join(map(repr, xyz.tolist()))}" rpy="{" ".join(map(repr, rpy.tolist()))}"/></joint>'
        for i, (xyz, rpy) in enumerate(origins)
    )
    text = "<robot>" + "".join(f'<link name="{link}"/>' for link in links) + joints + "</robot>"
    return text.encode(), origins


@pytest.mark.parametrize("seed", range(5))
def test_a_chain_composes_as_homogeneous_transforms(seed):
    """The pose against 4x4 matrices built from observa's own Z-Y-X rotation (SPEC section 1)."""
    rng = np.random.default_rng(seed)
    text, origins = _chain(rng, 4)
    T = np.eye(4)
    for xyz, rpy in origins:
        step = np.eye(4)
        step[:3, :3] = rotation_zyx(*np.degrees(rpy))
        step[:3, 3] = xyz
        T = T @ step
    position, rotation = parse_urdf(text, "r.urdf").pose("l4", "l0")
    assert np.allclose(position, T[:3, 3], atol=1e-9)
    assert np.allclose(rotation_zyx(*rotation), T[:3, :3], atol=1e-9)
    # from a link in the middle: the same chain, shorter
    assert parse_urdf(text, "r.urdf").pose("l1", "l1") == ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))


def test_quarter_turns_come_out_exact_and_gimbal_lock_keeps_the_rotation():
    text = b"""<robot><link name="b"/><link name="m"/><link name="s"/><link name="g"/>
<joint name="j1" type="fixed"><parent link="b"/><child link="m"/><origin rpy="0 0 1.5707963267948966"/></joint>
<joint name="j2" type="fixed"><parent link="m"/><child link="s"/><origin xyz="0.1 0.2 0.3" rpy="1.5707963267948966 0 0"/></joint>
<joint name="j3" type="fixed"><parent link="b"/><child link="g"/><origin rpy="0.3 1.5707963267948966 0.5"/></joint>
</robot>"""  # noqa: E501
    robot = parse_urdf(text, "r.urdf")
    assert robot.pose("s", "b") == ((-0.2, 0.1, 0.3), (90.0, 0.0, 90.0))
    _, angles = robot.pose("g", "b")
    assert angles[0] == 0.0 and angles[1] == 90.0
    assert np.allclose(rotation_zyx(*angles), rotation_zyx(*np.degrees([0.3, math.pi / 2, 0.5])), atol=1e-9)


def test_a_relative_urdf_is_read_from_the_layout_folder(tmp_path, monkeypatch):
    (tmp_path / "robots").mkdir()
    (tmp_path / "robots" / "sub.urdf").write_bytes((ROOT / "layouts" / "urdf" / "robot.urdf").read_bytes())
    path = tmp_path / "robots" / "sub.toml"
    path.write_text('urdf = "sub.urdf"\nbase_link = "base_link"\n[[sensors]]\ntype = "depth"\nlink = "mast"\n')
    monkeypatch.chdir(ROOT)
    assert load_layout(path).sensors[0].position == (-0.02, -0.03, 0.18)
