"""Bad input: every mistake is exit code 2 with the file, the key and what is wrong."""

from __future__ import annotations

import random
import subprocess
import sys
from pathlib import Path

import pytest

from observa.errors import LayoutError
from observa.layout import load_layout

from helpers import layout, run_cli

BAD = Path(__file__).parents[1] / "bad_layouts"

# file -> the exact problem line(s) after "<file>: "
EXPECTED = {
    "unknown_top_key.toml": ["nmae: unknown key; did you mean 'name'?"],
    "unknown_sensor_key.toml": ["sensors[0].rotaton: unknown key for an accelerometer; did you mean 'rotation'?"],
    "unknown_type.toml": ["sensors[0].type: unknown sensor type 'accelerometr'; did you mean 'accelerometer'?"],
    "wrong_type.toml": ["sensors[0].noise: expected a number, got a string ('small')"],
    "wrong_length.toml": ["sensors[1].position: expected 3 numbers or symbol names, got 2"],
    "nan.toml": ["sensors[0].position[1]: expected a finite number, got nan"],
    "inf.toml": ["gravity: expected a finite number, got inf"],
    "negative_noise.toml": ["sensors[0].noise: must be at least 0, got -0.1"],
    "duplicate_name.toml": ["sensors[1].name: duplicate sensor name 'imu' (also sensors[0])"],
    "empty.toml": ["sensors: no sensors: add at least one [[sensors]] table"],
    "syntax.toml": ["TOML syntax error: Unclosed array (at end of document)"],
    "syntax_line.toml": [
        "TOML syntax error: Expected '=' after a key in a key/value pair (at line 2, column 6)"
    ],
    "binary.toml": ["not a text file (NUL byte at offset 8)"],
    "expression.toml": [
        "sensors[0].position[0]: \"__import__('os').system('echo pwned')\" is not a plain identifier "
        "(a symbol is a name such as 'px1'; expressions are never evaluated)"
    ],
    "bool_number.toml": ["sensors[0].position[0]: expected a number, got a boolean (true)"],
    "position_on_gyroscope.toml": [
        "sensors[0].position: a gyroscope reads the same anywhere on a rigid body; remove 'position'"
    ],
    "missing_position.toml": [
        "sensors[0]: missing key 'position' (an accelerometer's reading depends on its point)"
    ],
    "bad_axes.toml": ["sensors[0].axes: unknown axis 'w'; axes are 'x', 'y', 'z'"],
    "bad_frame.toml": [
        "frame: 'NED' names a world frame, and frame is the body frame: a NED world goes with "
        'frame = "FRD" (x forward, y right, z down)'
    ],
    "enu_frame.toml": [
        "frame: 'enu' names a world frame, and frame is the body frame: an ENU world goes with "
        'frame = "FLU" (x forward, y left, z up)'
    ],
    "lowercase_frame.toml": ["frame: 'frd' is not one of 'FLU', 'FRD'; did you mean 'FRD'?"],
    "utf16_bom.toml": ["looks like UTF-16 (it starts with a UTF-16 byte-order mark); save it as UTF-8"],
    "utf16_no_bom.toml": ["looks like UTF-16 (big-endian, without a byte-order mark); save it as UTF-8"],
    "latin1.toml": [
        "not UTF-8 text (byte 0xe0 at line 1, column 20); looks like Latin-1 or Windows-1252 "
        "(or another 8-bit encoding): save it as UTF-8"
    ],
    "windows1252.toml": [
        "not UTF-8 text (byte 0x93 at line 1, column 9); looks like Windows-1252 (or another 8-bit "
        "encoding): save it as UTF-8"
    ],
    "generic_symbol.toml": [
        "sensors[0].position[0]: 'generic' is a keyword: position = \"generic\" (not in a list) makes "
        "fresh symbols; a symbol needs a name of its own, e.g. 'px_acc'"
    ],
    "state_symbol.toml": [
        "sensors[0].position[0]: 'a_x' is the name of a state; a symbol needs a name of its own, e.g. 'px_d1'",
        "sensors[0].position[1]: 'R11' is the name of a state; a symbol needs a name of its own, e.g. 'py_d1'",
        "sensors[0].position[2]: 'P_z' is the name of a model parameter; a symbol needs a name of its own, "
        "e.g. 'pz_d1'",
    ],
    "bias_symbol.toml": [
        "sensors[1].position[0]: 'b_gyro_x' is the name of a bias state; a symbol needs a name of its own, "
        "e.g. 'px_d1'"
    ],
    "bad_units_checked.toml": ["units_checked: expected true or false, got a string ('yes')"],
    "too_many_sensors.toml": ["sensors: 1001 sensors; a layout takes at most 1000 (its matrices grow with every sensor)"],
    "bad_centripetal.toml": [
        "model.centripetal: 'diagnal' is not one of 'full', 'diagonal'; did you mean 'diagonal'?"
    ],
    "zero_field.toml": ["sensors[0].field: the field cannot be zero"],
    "huge_position.toml": ["sensors[0].position[0]: 1e+300 is beyond 10000 m; is the unit right?"],
    "sensors_not_array.toml": [
        "sensors: expected an array of tables ([[sensors]]), got a string ('depth')"
    ],
    "many_problems.toml": [
        "gravty: unknown key; did you mean 'gravity'?",
        "sensors[0].position: expected 3 numbers or symbol names, got 2",
        "sensors[1].type: unknown sensor type 'gyroscop'; did you mean 'gyroscope'?",
        "sensors[2].noise: must be at least 0, got -1",
    ],
}


def test_every_bad_layout_file_has_an_expectation():
    assert sorted(p.name for p in BAD.glob("*.toml")) == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_bad_layout_problems(name):
    path = BAD / name
    with pytest.raises(LayoutError) as info:
        load_layout(path)
    assert info.value.problems == [f"{path}: {line}" for line in EXPECTED[name]]


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_cli_exit_2_for_every_bad_layout(name, capsys):
    from observa.cli import main

    path = str(BAD / name)
    with pytest.raises(SystemExit) as info:
        main(["rank", path])
    err = capsys.readouterr()
    assert info.value.code == 2 and err.out == ""
    assert err.err.startswith("observa: error:")
    assert all(f"{path}: {line}" in err.err for line in EXPECTED[name])


@pytest.mark.parametrize("name", ["many_problems.toml", "binary.toml", "expression.toml", "syntax_line.toml"])
def test_cli_exit_2_with_message_and_no_traceback(name):
    path = str(BAD / name)
    result = run_cli("rank", path)
    assert result.returncode == 2
    assert result.stdout == ""
    assert "Traceback" not in result.stderr
    for line in EXPECTED[name]:
        assert f"{path}: {line}" in result.stderr


def test_expression_is_never_evaluated(tmp_path):
    marker = tmp_path / "pwned"
    bad = tmp_path / "evil.toml"
    bad.write_text(
        '[[sensors]]\ntype = "depth"\n'
        f'position = ["__import__(\'pathlib\').Path(\'{marker}\').touch()", "y", "z"]\n'
    )
    assert run_cli("rank", str(bad)).returncode == 2
    assert not marker.exists()


def test_missing_file_and_directory(tmp_path):
    missing = run_cli("rank", str(tmp_path / "nope.toml"))
    assert (missing.returncode, missing.stderr) == (2, f"observa: error: {tmp_path / 'nope.toml'}: no such file\n")
    folder = run_cli("rank", str(tmp_path))
    assert folder.returncode == 2
    assert f"{tmp_path}: is a directory, not a layout file" in folder.stderr


def test_unreadable_file(tmp_path, monkeypatch):
    """Root reads mode-000 files, so the permission error is raised by hand."""
    path = tmp_path / "secret.toml"
    path.write_text('[[sensors]]\ntype = "zero_rate"\n')

    def refuse(self):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(Path, "read_bytes", refuse)
    with pytest.raises(LayoutError) as info:
        load_layout(path)
    assert info.value.problems == [f"{path}: cannot read: Permission denied"]


def test_not_utf8(tmp_path):
    path = tmp_path / "latin1.toml"
    path.write_bytes('name = "caf\xe9"\n'.encode("latin-1"))
    with pytest.raises(LayoutError, match=r"latin1.toml: not UTF-8 text \(byte 0xe9 at line 1, column 12\)"):
        load_layout(path)


def test_utf8_byte_order_mark_is_read(tmp_path):
    """Windows editors save UTF-8 with a byte-order mark; TOML would call it an invalid statement."""
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbfname = 'sub'\n[[sensors]]\ntype = 'gyroscope'\n")
    assert load_layout(path).name == "sub"


@pytest.mark.parametrize("codec", ["utf-16-le", "utf-32"])
def test_wide_encodings_are_named(tmp_path, codec):
    path = tmp_path / "wide.toml"
    path.write_bytes("[[sensors]]\ntype = 'gyroscope'\n".encode(codec))
    with pytest.raises(LayoutError) as info:
        load_layout(path)
    expected = {
        "utf-16-le": "looks like UTF-16 (little-endian, without a byte-order mark); save it as UTF-8",
        "utf-32": "looks like UTF-32 (it starts with a UTF-32 byte-order mark); save it as UTF-8",
    }[codec]
    assert info.value.problems == [f"{path}: {expected}"]


def test_reserved_names_cover_every_state_and_parameter():
    """The reader's list of taken names is written without importing the
    physical model (numpy); it must not drift from it."""
    from observa.layout.checking.base import reserved as _reserved
    from observa.model.physical import KINEMATIC
    from observa.model.symbols import GROUPS, LOCAL_BIAS, PARAMS

    names = set(KINEMATIC) | {n for g in GROUPS.values() for n in g} | set(LOCAL_BIAS)
    names |= {n for g in PARAMS.values() for n in g}
    assert [n for n in sorted(names) if _reserved(n) is None] == []
    assert _reserved("px1") is None and _reserved("generic")


def test_symbols_from_identifiers_and_generic():
    lay = layout(
        {"type": "depth", "name": "d1", "position": ["px1", "py1", 0.5]},
        {"type": "accelerometer", "name": "acc", "position": "generic"},
    )
    assert lay.sensors[0].position == ("px1", "py1", 0.5)
    assert lay.sensors[1].position == ("px_acc", "py_acc", "pz_acc")


def test_defaults_names_frame_gravity_field():
    lay = layout({"type": "gyroscope"}, {"type": "gyroscope"}, {"type": "magnetometer"}, frame="FRD")
    assert [s.name for s in lay.sensors] == ["gyroscope1", "gyroscope2", "magnetometer1"]
    assert lay.gravity == 9.80665 and lay.gravity_sign == -1
    assert lay.sensors[2].field == (2.0e-5, 0.0, 4.5e-5)  # NED: north and down


def test_requirements_and_mounting_validated():
    lay = layout(
        {"type": "depth", "position": [0, 0, 0]},
        requirements={"view": "local", "observable": ["p_z"], "redundancy": 1, "max_sigma": {"p_z": 0.01}},
        mounting={"box": {"min": [-1, -1, -1], "max": [1, 1, 1]}},
    )
    assert lay.requirements.max_sigma == (("p_z", 0.01),)
    assert lay.mounting.box == ((-1.0, -1.0, -1.0), (1.0, 1.0, 1.0))
    with pytest.raises(LayoutError) as info:
        layout(
            {"type": "depth", "position": [0, 0, 0]},
            requirements={"view": "globl", "redundancy": -1, "max_sigma": {"p_z": 0}},
            mounting={"box": {"min": [1, 0, 0], "max": [0, 1, 1]}},
        )
    assert info.value.problems == [
        "test.toml: requirements.view: 'globl' is not one of 'emission', 'local', 'dynamic'; did you mean 'local'?",
        "test.toml: requirements.redundancy: expected a whole number >= 0, got a number (-1)",
        "test.toml: requirements.max_sigma.p_z: must be positive, got 0",
        "test.toml: mounting.box: each min must be below its max",
    ]


def test_frozen_objects_check_themselves():
    from dataclasses import FrozenInstanceError

    from observa.layout import Layout, Sensor

    lay = layout({"type": "depth", "position": [0, 0, 0]})
    with pytest.raises(FrozenInstanceError):
        lay.sensors[0].noise = 1.0
    with pytest.raises(ValueError, match="at least one sensor"):
        Layout(sensors=())
    with pytest.raises(ValueError, match="unknown sensor type"):
        Sensor(type="sonar", name="s")
    with pytest.raises(ValueError, match="unique"):
        Layout(sensors=(Sensor(type="gyroscope", name="g"), Sensor(type="gyroscope", name="g")))


def test_the_simulator_reads_positions_from_the_layout_not_the_model():
    # The simulator is the independent side of verify's checks: a symbol
    # takes the layout's seeded value there without the emission model.
    code = (
        "import sys\n"
        "from observa.layout import layout_from_dict, symbol_value\n"
        "from observa.filter.simulate import Trajectory\n"
        "s = layout_from_dict({'sensors': [{'type': 'accelerometer', 'position': [0.25, 'y1', 0]}]}).sensors[0]\n"
        "assert Trajectory.body_point(None, s).tolist() == [0.25, symbol_value('y1'), 0.0]\n"
        "assert s.numeric_position({'y1': -0.5}) == [0.25, -0.5, 0.0]\n"
        "print('observa.model.emission' in sys.modules)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout == "False\n"


def test_symbol_values_are_seeded_by_name():
    from observa.layout import symbol_value

    assert symbol_value("px_acc1") == random.Random("20170125:px_acc1").uniform(-1.0, 1.0)
    assert symbol_value("px_acc1") != symbol_value("px_acc2")


def test_a_mistyped_type_key_is_named_with_the_near_miss():
    from observa.errors import LayoutError
    from observa.layout import layout_from_dict

    with pytest.raises(LayoutError) as info:
        layout_from_dict({"sensors": [{"tpye": "depth", "position": [0, 0, 0]}]}, "t.toml")
    assert info.value.problems[0].startswith("t.toml: sensors[0].tpye: unknown key; did you mean 'type'?")
