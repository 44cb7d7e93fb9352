"""``observa resolve``: the layout with every pose in numbers, as TOML that
loads into the same layout and gives the same answers, or as JSON."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import run_cli, validator
from observa.layout import load_layout

ROOT = Path(__file__).parents[2]
EXAMPLE = ROOT / "layouts" / "urdf" / "imu_dvl.toml"
BUNDLED = sorted((ROOT / "layouts").glob("*.toml")) + [EXAMPLE]


def resolve(path, *options) -> str:
    result = run_cli("resolve", str(path), *options)
    assert (result.returncode, result.stderr) == (0, ""), result.stderr
    return result.stdout


def test_the_urdf_example_resolves_to_numbers_in_place_of_links():
    assert resolve(EXAMPLE).splitlines()[:11] == [
        f"# {EXAMPLE}, resolved by observa resolve",
        "# poses: the fixed joints of robot.urdf, in the frame of base_link 'base_link'",
        'name = "URDF submarine"',
        'frame = "FLU"',
        "",
        "[[sensors]]",
        'type = "accelerometer"',
        'name = "imu_acc"',
        "position = [0.1, 0.05, 0.04]",
        "rotation = [180.0, 0.0, 90.0]",
        "noise = 0.02",
    ]
    text = resolve(EXAMPLE)
    assert "link" not in text.replace("base_link", "") and "urdf =" not in text
    assert 'name = "imu_gyro"\nrotation = [180.0, 0.0, 90.0]\nnoise = 0.001\nbias = true\n' in text  # no position
    assert 'name = "depth_port"\nposition = [0.05, 0.22, -0.04]\n' in text  # no rotation: a depth sensor takes none


@pytest.mark.parametrize("path", BUNDLED, ids=[p.stem for p in BUNDLED])
def test_the_printed_layout_loads_into_the_same_layout(path, tmp_path):
    printed = tmp_path / "resolved.toml"
    printed.write_text(resolve(path))
    again, original = load_layout(printed), load_layout(path)
    assert again == type(original)(**{**original.__dict__, "source": str(printed)})
    def body(text):  # without the header's comment lines
        return [line for line in text.splitlines() if not line.startswith("#")]

    assert body(resolve(printed)) == body(resolve(path))  # resolving a resolved layout changes nothing


@pytest.mark.parametrize("view", ["emission", "local", "dynamic"])
def test_the_printed_layout_gives_the_same_answers(view, tmp_path):
    printed = tmp_path / "resolved.toml"
    printed.write_text(resolve(EXAMPLE))
    answers = []
    for path in (EXAMPLE, printed):
        result = run_cli("rank", str(path), "--view", view, "--json")
        assert result.returncode == 0, result.stderr
        answers.append(json.loads(result.stdout))
    assert answers[0] == answers[1]


def test_json_gives_each_sensor_its_pose_and_follows_the_schema():
    data = json.loads(resolve(EXAMPLE, "--json"))
    assert not list(validator("resolve").iter_errors(data))
    assert (data["urdf"], data["base_link"], data["frame"]) == ("robot.urdf", "base_link", "FLU")
    by_name = {s["name"]: s for s in data["sensors"]}
    assert by_name["imu_acc"] == {"name": "imu_acc", "type": "accelerometer", "link": "imu_link",
                                  "position": [0.1, 0.05, 0.04], "rotation": [180.0, 0.0, 90.0]}  # fmt: skip
    assert by_name["imu_gyro"]["position"] is None and by_name["mag"]["rotation"] == [0.0, 10.0, 0.0]
    assert by_name["depth_stern"]["rotation"] is None and by_name["depth_stern"]["position"] == [-0.4, -0.06, -0.02]


def test_symbols_stay_strings(tmp_path):
    path = tmp_path / "symbols.toml"
    path.write_text('[[sensors]]\ntype = "depth"\nname = "d1"\nposition = ["px1", 0.2, "pz1"]\n'
                    '[[sensors]]\ntype = "accelerometer"\nname = "acc"\nposition = "generic"\n'
                    'rotation = [0, 0, 90]\n')  # fmt: skip
    data = json.loads(resolve(path, "--json"))
    assert [s["position"] for s in data["sensors"]] == [["px1", 0.2, "pz1"], ["px_acc", "py_acc", "pz_acc"]]
    assert data["sensors"][1]["rotation"] == [0.0, 0.0, 90.0] and data["urdf"] is None
    text = resolve(path)
    assert 'position = ["px1", 0.2, "pz1"]\n' in text and 'position = ["px_acc", "py_acc", "pz_acc"]\n' in text
    assert "rotation = [0, 0, 90]\n" in text  # a key the layout gave is written as it was


def test_other_keys_and_tables_are_kept(tmp_path):
    path = tmp_path / "full.toml"
    path.write_text('name = "a \\"quoted\\" name"\ngravity = 9.81\n[model]\ncentripetal = "diagonal"\n'
                    '[[sensors]]\ntype = "magnetometer"\nfield = [0.0, 2e-05, -4.5e-05]\naxes = ["x", "y"]\n'
                    '[requirements]\nview = "emission"\nobservable = ["yaw"]\nmax_sigma = { yaw = 0.01 }\n'
                    '[mounting]\nbox = { min = [-0.5, -0.3, -0.2], max = [0.5, 0.3, 0.2] }\n')  # fmt: skip
    printed = tmp_path / "printed.toml"
    printed.write_text(resolve(path))
    import tomllib

    assert tomllib.loads(printed.read_text()) == tomllib.loads(path.read_text())
