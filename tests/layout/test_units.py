"""Unit slips: a valid layout whose numbers read like another unit warns, once per slip."""

from __future__ import annotations

import pytest

from observa.errors import LayoutError

from helpers import layout

SILENCE = "(units_checked = true at the top of the file silences this)"


@pytest.mark.parametrize("sensor, expected", [
    ({"type": "magnetometer", "field": [0, 20, -45]},
     "sensors[0].field: magnitude 49.2 looks like microtesla; field is in tesla: [0, 2e-05, -4.5e-05]"),
    ({"type": "magnetometer", "field": [0, 0.2, -0.45]},
     "sensors[0].field: magnitude 0.492 looks like gauss; field is in tesla: [0, 2e-05, -4.5e-05]"),
    ({"type": "gyroscope", "rotation": [0, 0, 1.5708]},
     "sensors[0].rotation: [0, 0, 1.5708] looks like radians; rotation is in degrees: [0, 0, 90]"),
    ({"type": "gyroscope", "rotation": [180, 0, 3.1416]},
     "sensors[0].rotation: [180, 0, 3.1416]: 3.1416 (180 degrees) looks like radians; rotation is in degrees"),
])  # fmt: skip
def test_each_slip_warns_with_the_value_in_the_right_unit(sensor, expected):
    assert layout(sensor).warnings == (f"test.toml: {expected} {SILENCE}",)


def test_positions_in_millimetres_warn_once_for_the_layout():
    lay = layout(*({"type": "depth", "position": [p, 0.05, -0.02]} for p in (450, -400, 30, 25, 0.1)))
    assert lay.warnings == (
        "test.toml: sensors[0].position, sensors[1].position, sensors[2].position and 1 more: coordinates up to "
        f"450 look like millimetres; positions are in metres (450 mm = 0.45 m) {SILENCE}",
    )


@pytest.mark.parametrize("sensors", [
    [{"type": "magnetometer"}],  # the default field, tesla
    [{"type": "magnetometer", "field": [0, 2e-5, -4.5e-5]}],
    [{"type": "gyroscope", "rotation": [0, 0, 90]}, {"type": "gyroscope", "rotation": [180, 0, 45.5]}],
    [{"type": "depth", "position": [12, 0, 0]}, {"type": "depth", "position": [0.1, 0, 0]}],  # one far mast
    [{"type": "depth", "position": ["px", 0, 0]}],
])  # fmt: skip
def test_plausible_values_do_not_warn(sensors):
    assert layout(*sensors).warnings == ()


def test_a_fraction_of_a_degree_within_a_turn_reads_like_radians():
    """Half a degree of tilt is possible, hence a warning (units_checked silences it), not an error."""
    assert layout({"type": "gyroscope", "rotation": [0.5, 0, 0]}).warnings == (
        f"test.toml: sensors[0].rotation: [0.5, 0, 0] looks like radians; rotation is in degrees: [28.65, 0, 0] "
        f"{SILENCE}",
    )


def test_units_checked_silences_every_warning():
    sensors = [{"type": "magnetometer", "field": [0, 20, -45], "rotation": [0, 0, 1.5708]},
               {"type": "depth", "position": [450, 0, 0]}, {"type": "depth", "position": [-400, 0, 0]}]  # fmt: skip
    assert len(layout(*sensors).warnings) == 3
    assert layout(*sensors, units_checked=True).warnings == ()
    assert len(layout(*sensors, units_checked=False).warnings) == 3
    with pytest.raises(LayoutError, match="units_checked: expected true or false, got a number"):
        layout(*sensors, units_checked=1)


def test_warnings_do_not_change_what_a_layout_is():
    slip = layout({"type": "magnetometer", "field": [0, 20, -45]})
    checked = layout({"type": "magnetometer", "field": [0, 20, -45]}, units_checked=True)
    assert slip == checked and slip.warnings != checked.warnings
