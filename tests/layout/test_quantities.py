"""Noise keys with a datasheet's units, through Pint, and a Kalibr imu.yaml
(noise_from): each conversion by hand, and the refusals."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from observa.errors import LayoutError
from observa.layout import load_layout
from observa.layout.quantities import si_value

from helpers import layout


def test_datasheet_units_by_hand():
    # an angle random walk: 0.15 °/√h = 0.15 · π/180 rad / √3600 s
    assert si_value("0.15 deg/sqrt(h)", "rad/s", "density")[0] == pytest.approx(0.15 * math.pi / 180 / 60)
    # 150 µg/√Hz: micro standard gravity, not micrograms
    assert si_value("150 ug/sqrt(Hz)", "m/s²", "density")[0] == pytest.approx(150e-6 * 9.80665)
    assert si_value("10 deg/h", "rad/s")[0] == pytest.approx(10 * math.pi / 180 / 3600)
    assert si_value("0.5 mG", "T")[0] == pytest.approx(0.5e-3 * 1e-4)  # milligauss as a field
    assert si_value("2 cm", "m")[0] == pytest.approx(0.02)


def test_a_value_of_the_wrong_meaning_says_which_key_takes_it():
    with pytest.raises(ValueError, match="it is a noise density in rad/s/√Hz, which noise_density takes"):
        si_value("0.15 deg/sqrt(h)", "rad/s")
    with pytest.raises(ValueError, match="nothing is computed"):
        si_value("1/50 s", "m")
    with pytest.raises(ValueError, match="is not a unit Pint knows"):
        si_value("3 furlongz", "m")


def test_a_layout_reads_them_and_notes_each_conversion():
    lay = layout({"type": "gyroscope", "noise_density": "0.15 deg/sqrt(h)", "rate": 100, "bias": True,
                  "bias_sigma": "10 deg/h"},
                 {"type": "twist", "position": [0, 0, 0], "noise_angular": "0.5 deg/s"})  # fmt: skip
    gyro, twist = lay.sensors
    assert gyro.noise == pytest.approx(0.15 * math.pi / 180 / 60 * 10)  # the density times √(100 Hz)
    assert gyro.option("bias_sigma") == pytest.approx(10 * math.pi / 180 / 3600)
    assert twist.option("noise_angular") == pytest.approx(math.radians(0.5))
    assert any("sensors[0].noise_density: '0.15 deg/sqrt(h)' read as" in n for n in lay.notes)
    with pytest.raises(LayoutError) as info:
        layout({"type": "gyroscope", "noise": "0.15 deg/sqrt(h)"}, {"type": "depth", "position": [0, 0, 0],
                                                                     "noise": "3 kg"})  # fmt: skip
    assert [p.split(": ", 2)[2] for p in info.value.problems] == [
        "'0.15 deg/sqrt(h)' is not a σ in rad/s: it is a noise density in rad/s/√Hz, which noise_density takes",
        "'3 kg' is not a σ in m (the reading is in m)"]


def test_noise_from_a_kalibr_file(tmp_path):
    (tmp_path / "imu.yaml").write_text("accelerometer_noise_density: 2.0e-3\naccelerometer_random_walk: 3.0e-3\n"
                                       "gyroscope_noise_density: 1.7e-4\ngyroscope_random_walk: 2.0e-5\n"
                                       "rostopic: /imu0\nupdate_rate: 200.0\n")  # fmt: skip
    (tmp_path / "imu.toml").write_text('noise_from = "imu.yaml"\n[[sensors]]\ntype = "accelerometer"\n'
                                       'position = [0, 0, 0]\nbias = true\n[[sensors]]\ntype = "gyroscope"\n'
                                       'noise = 0.01\n')  # fmt: skip
    acc, gyro = load_layout(tmp_path / "imu.toml").sensors
    # continuous-time density to a discrete σ: density · √rate = 2e-3 · √200
    assert acc.noise == pytest.approx(2.0e-3 * math.sqrt(200)) and acc.option("bias_random_walk") == 3.0e-3
    assert gyro.noise == 0.01  # a sensor's own noise stays
    (tmp_path / "imu.yaml").write_text("gyroscope_noise_densty: 1.7e-4\n")
    with pytest.raises(LayoutError, match="noise_from: imu.yaml: gyroscope_noise_densty: not a Kalibr imu.yaml "
                                          "key; did you mean 'gyroscope_noise_density'?"):  # fmt: skip
        load_layout(tmp_path / "imu.toml")


def test_sensors_explain_shows_what_each_key_became():
    import json

    from helpers import run_cli, validator

    ROOT = Path(__file__).resolve().parents[2]

    r = run_cli("sensors", "--explain", str(ROOT / "examples/units/imu.toml"), "--json")
    assert r.returncode == 0
    data = json.loads(r.stdout)
    validator("sensors").validate(data)
    acc, gyro, mag, depth = data["layout"]["sensors"]
    # Kalibr's density 1.86e-3 m/s²/√Hz at its 200 Hz: σ = 1.86e-3 · √200 a reading
    assert acc["noise"]["value"] == pytest.approx(1.86e-3 * math.sqrt(200)) and not acc["noise"]["default"]
    assert acc["keys"]["bias_random_walk"] == {"value": 4.33e-4, "unit": "m/s²/√s"}
    assert gyro["keys"]["bias_sigma"]["value"] == pytest.approx(math.radians(10) / 3600)  # 10 deg/h in rad/s
    assert mag["noise"]["value"] == pytest.approx(5e-7) and depth["noise"] == {"value": 0.02, "unit": "m",
                                                                             "default": False}  # fmt: skip
    assert "sensors[3].noise: '2 cm' read as 0.02 m" in data["layout"]["conversions"]
    assert "layout" not in json.loads(run_cli("sensors", "--json").stdout)
    bad = run_cli("sensors", "--explain", "no_such.toml")
    assert bad.returncode == 2 and "no_such.toml" in bad.stderr
