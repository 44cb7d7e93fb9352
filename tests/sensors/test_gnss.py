"""GNSS: the world position of its antenna, p + R p_i."""

from __future__ import annotations

import numpy as np
import pytest

from observa.analysis.views import analyze
from observa.errors import LayoutError
from observa.filter.simulate import Motion, record
from observa.model.physical import PhysicalModel

from helpers import layout


def test_two_antennas_along_the_body_x_axis_give_position_pitch_and_yaw_not_roll():
    lay = layout({"type": "gnss", "name": "bow", "position": [0.8, 0.0, 0.0]},
                 {"type": "gnss", "name": "stern", "position": [-0.6, 0.0, 0.0]})  # fmt: skip
    r = analyze(lay, "local")
    assert set(r.observable) == {"p_x", "p_y", "p_z", "pitch", "yaw"}
    assert "roll" in r.unseen
    # a third antenna off that line brings roll
    mast = {"type": "gnss", "name": "mast", "position": [0.0, 0.5, 0.4]}
    lay3 = layout(*[{"type": "gnss", "name": n, "position": p} for n, p in (("bow", [0.8, 0, 0]), ("stern", [-0.6, 0, 0]))],
                  mast)  # fmt: skip
    assert {"p_x", "p_y", "p_z", "roll", "pitch", "yaw"} == set(analyze(lay3, "local").observable)


def test_the_emission_view_brings_the_world_position():
    r = analyze(layout({"type": "gnss", "position": [0.0, 0.0, 0.0]}), "emission")
    assert r.states[-3:] == ("p_x", "p_y", "p_z") and set(r.observable) == {"p_x", "p_y", "p_z"}


def test_horizontal_and_vertical_noise():
    def sigma(**keys):
        lay = layout({"type": "gnss", "position": [0.1, 0.0, 0.0], **keys})
        return PhysicalModel.of(lay).noise.tolist()

    assert sigma() == [1.5, 1.5, 3.0]
    assert sigma(noise=0.02) == [0.02, 0.02, 0.02]
    assert sigma(noise=0.02, noise_vertical=0.05) == [0.02, 0.02, 0.05]
    assert sigma(noise_horizontal=0.5, axes=["z", "y"]) == [3.0, 0.5]
    lay = layout({"type": "gnss", "position": [0.1, 0.0, 0.0], "noise_horizontal": 0.5, "noise_vertical": 0.0})
    rec = record(lay, Motion.named("cruise", 1), 1.0, 50.0, seed=3)
    truth = np.array([PhysicalModel.of(lay).h(x) for x in rec.truth])
    assert np.abs(rec.readings[:, 2] - truth[:, 2]).max() <= 1e-9  # vertical: no noise
    assert 0.3 < np.std(rec.readings[:, :2] - truth[:, :2]) < 0.7
    with pytest.raises(LayoutError, match=r"sensors\[0\]\.noise_vertical: must be at least 0"):
        layout({"type": "gnss", "position": [0, 0, 0], "noise_vertical": -1.0})
    with pytest.raises(LayoutError, match=r"sensors\[0\]\.rotation: unknown key for a gnss"):
        layout({"type": "gnss", "position": [0, 0, 0], "rotation": [0, 0, 90]})
