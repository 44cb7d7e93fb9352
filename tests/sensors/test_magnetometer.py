"""The magnetometer's hard-iron bias: three bias states, tesla."""

from __future__ import annotations


from observa.analysis.views import analyze
from observa.model.physical import PhysicalModel

from helpers import layout


def test_hard_iron_is_confounded_at_an_instant_and_seen_by_turning():
    """At one instant an unknown offset can stand in for any field direction;
    turned by a gyroscope's measured rates, the offset (which turns with the
    body) and the field (which does not) come apart: the hard-iron
    calibration by turning the vehicle around."""
    lay = layout({"type": "magnetometer", "bias": True}, {"type": "gyroscope"})
    biases = ("b_magnetometer1_x", "b_magnetometer1_y", "b_magnetometer1_z")
    assert PhysicalModel.of(lay).biases == biases  # three, tesla: one per axis it reads
    local = analyze(lay, "local")
    assert local.confounded == (("roll", "pitch", "yaw") + biases,)
    r = analyze(lay, "dynamic")
    assert all(r.tier[b] == "any_motion" for b in biases)
    # what stays hidden is the turn about the field itself, as without a bias
    assert "turning about the magnetic field" in {s["name"] for s in r.symmetries}
    assert analyze(layout({"type": "magnetometer"}), "local").rank == 2
