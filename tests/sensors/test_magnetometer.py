"""The magnetometer's hard-iron bias: three bias states, tesla."""

from __future__ import annotations

import numpy as np

from observa.analysis.views import analyze
from observa.filter.simulate import Motion, record
from observa.model.physical import PhysicalModel

from helpers import layout


def test_the_biased_model_agrees_with_the_simulator():
    lay = layout({"type": "magnetometer", "rotation": [20, -35, 110], "bias": True, "noise": 0.0},
                 {"type": "magnetometer", "name": "mast", "axes": ["y", "z"], "bias": True, "noise": 0.0})  # fmt: skip
    rec = record(lay, Motion.named("tumble", 2), 3.0, 20.0, seed=2)
    model = PhysicalModel.of(lay)
    assert model.biases == ("b_magnetometer1_x", "b_magnetometer1_y", "b_magnetometer1_z", "b_mast_y", "b_mast_z")
    predicted = np.array([model.h(x) for x in rec.truth])
    assert np.abs(predicted - rec.readings).max() <= 1e-6 * np.abs(rec.readings).max()


def test_hard_iron_is_confounded_at_an_instant_and_seen_by_turning():
    """At one instant an unknown offset can stand in for any field direction;
    turned by a gyroscope's measured rates, the offset (which turns with the
    body) and the field (which does not) come apart: the hard-iron
    calibration by turning the vehicle around."""
    lay = layout({"type": "magnetometer", "bias": True}, {"type": "gyroscope"})
    biases = ("b_magnetometer1_x", "b_magnetometer1_y", "b_magnetometer1_z")
    local = analyze(lay, "local")
    assert local.confounded == (("roll", "pitch", "yaw") + biases,)
    r = analyze(lay, "dynamic")
    assert all(r.tier[b] == "any_motion" for b in biases)
    # what stays hidden is the turn about the field itself, as without a bias
    assert "turning about the magnetic field" in {s["name"] for s in r.symmetries}
    assert analyze(layout({"type": "magnetometer"}), "local").rank == 2
