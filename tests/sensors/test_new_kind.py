"""The recipe of docs/architecture.md, followed once: a sensor kind written in
this file with its example, registered with one line, tested by the
conformance suite and used by every part of observa.

The kind is a range to a beacon at a known world position: not polynomial
in the emission view's feature states, so it gives ``h(x)`` itself.
"""

from __future__ import annotations

import numpy as np
import pytest

from observa.analysis.views import analyze
from observa.errors import LayoutError
from observa.layout import layout_from_dict
from observa.model.kinematics import rotation_zyx_array
from observa.model.physical import PhysicalModel
from observa.sensors import REGISTRY
from observa.sensors.keys import POSITION, Key
from observa.sensors.kind import SensorKind


def _point(sensor, x):
    R = rotation_zyx_array(x[9], x[10], x[11])
    return x[0:3] + R @ np.array(sensor.position, float)


def reading(sensor, layout, x):
    """Distance from the sensor's point to its beacon (numpy, complex-safe)."""
    d = _point(sensor, x) - np.array(sensor.option("beacon"), float)
    return np.array([np.sqrt(d @ d)])


def simulate(sensor, traj):
    """The distance from the simulated point's track to the beacon."""
    d = traj.point_position(traj.body_point(sensor)) - np.array(sensor.option("beacon"), float)
    return np.linalg.norm(d, axis=1)[:, None]


BEACON_RANGE = SensorKind(
    name="beacon_range",
    measures="distance from its point to a beacon at a known world position",
    keys=(POSITION, Key("beacon", "triple", "the beacon's world position, metres", required=True, limit=(1e6, "m"))),
    reading=reading,
    rows=("",),
    simulate=simulate,
    noise=0.05,
    # what the conformance suite runs: ranges from two points, and an accelerometer beside them
    example={"sensors": [
        {"type": "beacon_range", "name": "r0", "position": [0.3, -0.2, 0.1], "beacon": [10.0, 0.0, -2.0]},
        {"type": "beacon_range", "name": "r1", "position": [-0.4, 0.1, 0.2], "beacon": [1.0, -2.0, -30.0]},
        {"type": "accelerometer", "position": [0.1, 0.0, 0.0]}]},  # fmt: skip
)

BEACONS = ([10.0, 0.0, -2.0], [0.0, 12.0, -3.0], [-9.0, -8.0, -1.0], [1.0, -2.0, -30.0])


@pytest.fixture
def beacon_kind(monkeypatch):
    monkeypatch.setitem(REGISTRY, "beacon_range", BEACON_RANGE)  # the one registry line


def ranges(at=(0.0, 0.0, 0.0), *extra, points=((0.0, 0.0, 0.0),), noise=0.05):
    """Ranges to every beacon from each of ``points`` (offsets from ``at``)."""
    tables = [{"type": "beacon_range", "name": f"r{i}" + (f"_{k}" if k else ""),
               "position": list(np.add(at, point)), "beacon": b, "noise": noise}
              for k, point in enumerate(points) for i, b in enumerate(BEACONS)]  # fmt: skip
    return layout_from_dict({"sensors": tables + list(extra)}, source="ranges.toml")


def test_the_layout_reader_takes_the_kinds_keys(beacon_kind):
    lay = ranges()
    assert lay.sensors[0].option("beacon") == (10.0, 0.0, -2.0)
    with pytest.raises(LayoutError) as info:
        layout_from_dict({"sensors": [{"type": "beacon_range", "position": [0, 0, 0], "becon": [1, 2, 3]}]}, "b.toml")
    assert info.value.problems == [
        "b.toml: sensors[0].becon: unknown key for a beacon_range; did you mean 'beacon'?",
        "b.toml: sensors[0]: missing key 'beacon'",
    ]


def test_ranges_from_the_body_origin_give_position_not_attitude(beacon_kind):
    r = analyze(ranges(), "local")
    assert set(r.observable) == {"p_x", "p_y", "p_z"}
    assert {"roll", "pitch", "yaw"} <= set(r.unseen)
    # one point off the origin: only where that point is
    one_point = analyze(ranges((0.5, 0.2, 0.1)), "local")
    assert one_point.rank == 3 and not {"roll", "pitch", "yaw"} & set(one_point.observable)
    # two more points, apart: the whole attitude
    apart = ranges((0.5, 0.2, 0.1), points=((0, 0, 0), (0.3, 0, 0), (0, 0.3, 0)))
    assert {"p_x", "p_y", "p_z", "roll", "pitch", "yaw"} <= set(analyze(apart, "local").observable)


def test_the_emission_view_names_and_leaves_out_a_nonlinear_kind(beacon_kind):
    lay = ranges((0.0, 0.0, 0.0), {"type": "depth", "position": [0.1, 0.0, 0.0]})
    r = analyze(lay, "emission")
    assert r.left_out == ("r0", "r1", "r2", "r3")
    assert r.measurements == ("depth1",)
    model = PhysicalModel.of(lay)
    assert model.measurements == ("depth1", "r0", "r1", "r2", "r3")


def test_the_conformance_suite_passes_on_the_registered_kind(beacon_kind, tmp_path):
    """The model against the simulator and finite differences, the rank
    schema and 80 columns: what tests/sensors/test_conformance.py runs on
    every registered kind."""
    import conformance

    conformance.check_all("beacon_range", tmp_path)


@pytest.mark.slow
def test_verify_runs_the_kind_through_the_filter(beacon_kind):
    from observa.filter.verify import verify

    lay = ranges((0.0, 0.0, 0.0), {"type": "gyroscope"}, noise=1e-3)
    report = verify(lay, "excite", duration=4.0, rate=25.0, seed=1)
    checks = {c.state: c for c in report.checks}
    assert checks["p_x"].predicted == "observable" and checks["p_x"].converged
    assert checks["yaw"].predicted != "observable"
    assert report.passed, [(c.state, c.predicted, c.converged) for c in report.checks if not c.agrees]
