"""The barometer: the height of its point, with a bias for the weather."""

from __future__ import annotations

import numpy as np

from observa.analysis.views import analyze
from observa.model.physical import PhysicalModel

from helpers import layout


def test_it_reads_the_height_of_its_point():
    # level, the body origin 2 m up (ENU): a barometer 0.5 m above the origin reads 2.5 m
    lay = layout({"type": "barometer", "position": [0.0, 0.0, 0.5]})
    x = np.zeros(18)
    x[2] = 2.0
    np.testing.assert_allclose(PhysicalModel.of(lay).h(x), [2.5])


def test_a_weather_bias_hides_the_height_but_not_its_changes():
    biased = layout({"type": "barometer", "position": [0.0, 0.0, 0.0], "bias": True})
    r = analyze(biased, "dynamic")
    assert r.tier["p_z"] == "never" and r.tier["b_barometer1"] == "never"
    assert "v_z" in r.observable
    assert analyze(biased, "emission").confounded == (("p_z", "b_barometer1"),)
    plain = layout({"type": "barometer", "position": [0.0, 0.0, 0.0]})
    assert analyze(plain, "local").observable == ("p_z",)
