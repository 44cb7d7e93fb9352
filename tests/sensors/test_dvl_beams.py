"""A Janus DVL (`beams = { count = 4, janus = 30 }`): one reading per beam."""

from __future__ import annotations

import numpy as np
import pytest

from helpers import layout
from observa.analysis.views import analyze
from observa.errors import LayoutError
from observa.filter.simulate import Motion, record
from observa.model.kinematics import rotation_zyx

OTHERS = ({"type": "gyroscope"}, {"type": "depth", "position": [0.0, 0.0, 0.0]})


def dvl(**keys):
    return {"type": "dvl", "name": "dvl", "position": [0.3, 0.05, 0.2], "rotation": [180, 0, 10], "noise": 0.0, **keys}


def test_four_beams_know_what_a_three_axis_instrument_knows():
    janus, three = layout(dvl(beams={"count": 4, "janus": 30}), *OTHERS), layout(dvl(), *OTHERS)
    assert [s.name for s in janus.sensors[:4]] == ["dvl_b1", "dvl_b2", "dvl_b3", "dvl_b4"]
    for view in ("local", "dynamic"):
        assert analyze(janus, view).observable == analyze(three, view).observable


def test_each_beam_reads_the_instruments_velocity_along_its_beam():
    janus, three = layout(dvl(beams={"count": 4, "janus": 30})), layout(dvl())
    a = record(janus, Motion.named("tumble", 1), 2.0, 20.0, seed=1).readings  # the simulator, never the model
    b = record(three, Motion.named("tumble", 1), 2.0, 20.0, seed=1).readings
    for k in range(4):
        azimuth = np.radians(45 + 90 * k)
        beam = np.array([np.sin(np.radians(30)) * np.cos(azimuth), np.sin(np.radians(30)) * np.sin(azimuth),
                         np.cos(np.radians(30))])  # fmt: skip
        np.testing.assert_allclose(a[:, k], b @ beam, atol=1e-9)
    # the beams are unit directions in the body, 30 degrees from the instrument's z
    axis = rotation_zyx(180, 0, 10)[:, 2]
    for s in janus.sensors:
        assert np.degrees(np.arccos(rotation_zyx(*s.rotation)[:, 0] @ axis)) == pytest.approx(30)


@pytest.mark.parametrize("beams, message", [
    ({"count": 2, "janus": 30}, "sensors[0].beams: count must be a whole number from 3 to 8, got 2"),
    ({"count": 4}, "sensors[0].beams: missing key 'janus'"),
    ({"count": 4, "janus": 95}, "between 0 and 90 degrees, got 95"),
    (4, "sensors[0].beams: expected a table such as { count = ..., janus = ... }, got"),
])  # fmt: skip
def test_bad_beams_are_layout_errors(beams, message):
    with pytest.raises(LayoutError) as info:
        layout(dvl(beams=beams))
    assert message in info.value.problems[0]


def test_beams_replace_axes():
    with pytest.raises(LayoutError, match="beams replace axes"):
        layout(dvl(beams={"count": 4, "janus": 30}, axes=["x"]))
