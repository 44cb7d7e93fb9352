"""The range kind: distance from a body point to a beacon at a known world position."""

from __future__ import annotations

import numpy as np
import pytest

from observa.analysis.views import analyze
from observa.errors import LayoutError
from observa.model.physical import KINEMATIC, PhysicalModel

from helpers import layout

BEACONS = ([10.0, 0.0, -2.0], [0.0, 12.0, -3.0], [-9.0, -8.0, -1.0], [1.0, -2.0, -30.0])


def ranges(position=(0.0, 0.0, 0.0), beacons=BEACONS, **top):
    return layout(*({"type": "range", "name": f"r{i}", "position": list(position), "beacon": b}
                    for i, b in enumerate(beacons)), **top)  # fmt: skip


def state(**values):
    x = np.zeros(len(KINEMATIC))
    for name, v in values.items():
        x[KINEMATIC.index(name)] = np.radians(v) if name in ("roll", "pitch", "yaw") else v
    return x


def test_a_range_by_hand():
    lay = layout({"type": "range", "position": [1.0, 0.0, 0.0], "beacon": [4.0, 6.0, 3.0]})
    # the point (1, 0, 0) turned by yaw 90 is at (0, 1, 0); from p = (1, 2, 3) it is at (1, 3, 3)
    assert PhysicalModel.of(lay).h(state(p_x=1, p_y=2, p_z=3, yaw=90)) == pytest.approx([np.sqrt(9 + 9)])


def test_a_missing_or_malformed_beacon_is_a_layout_error():
    with pytest.raises(LayoutError) as info:
        layout({"type": "range", "position": [0, 0, 0]},
               {"type": "range", "position": [0, 0, 0], "beacon": [1, 2]},
               {"type": "range", "position": [0, 0, 0], "beacon": [0, 0, 2e6]})  # fmt: skip
    assert info.value.problems == [
        "test.toml: sensors[0]: missing key 'beacon'",
        "test.toml: sensors[1].beacon: expected 3 numbers, got 2",
        "test.toml: sensors[2].beacon[2]: 2e+06 is beyond 10000 m; is the unit right?",
    ]


def test_ranges_to_four_beacons_from_the_body_origin_give_position_not_attitude():
    r = analyze(ranges(), "local")
    assert set(r.observable) == {"p_x", "p_y", "p_z"}
    assert {"roll", "pitch", "yaw"} <= set(r.unseen)
    # from a point off the origin: where that point is, one turn about the line to it stays free
    off = analyze(ranges((0.5, 0.2, 0.1)), "local")
    assert off.rank == 3 and not {"roll", "pitch", "yaw"} & set(off.observable)


def test_the_emission_view_names_and_leaves_out_ranges():
    r = analyze(ranges(), "emission")
    assert r.left_out == ("r0", "r1", "r2", "r3")
