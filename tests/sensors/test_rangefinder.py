"""The rangefinder kind: distance along its axis to a flat floor."""

from __future__ import annotations

import numpy as np
import pytest

from observa.analysis.views import analyze
from observa.errors import LayoutError
from observa.filter.simulate import Motion, record
from observa.model.physical import KINEMATIC, PhysicalModel
from observa.sensors import REGISTRY

from helpers import layout

DOWN = {"FLU": [0, 90, 0], "FRD": [0, -90, 0]}  # the sensor's x axis turned to world down
UP = {"FLU": 1, "FRD": -1}  # the sign of up in the world's z (ENU, NED)


def state(**values):
    x = np.zeros(len(KINEMATIC))
    for name, v in values.items():
        x[KINEMATIC.index(name)] = np.radians(v) if name in ("roll", "pitch", "yaw") else v
    return x


@pytest.mark.parametrize("frame", ["FLU", "FRD"])
def test_a_downward_rangefinder_by_hand(frame):
    """2 m over a floor at height 0.5, looking straight down: 1.5 m level,
    3 m rolled by 60 degrees (1.5 / cos 60)."""
    lay = layout({"type": "rangefinder", "position": [0, 0, 0], "rotation": DOWN[frame], "floor": 0.5}, frame=frame)
    model = PhysicalModel.of(lay)
    assert model.h(state(p_z=2.0 * UP[frame], yaw=30)) == pytest.approx([1.5])
    assert model.h(state(p_z=2.0 * UP[frame], roll=60)) == pytest.approx([3.0])
    # a lever arm: a point 0.4 m forward, pitched nose-up by 30 degrees, is 0.2 m higher
    lever = layout({"type": "rangefinder", "position": [0.4, 0, 0], "rotation": DOWN[frame]}, frame=frame)
    nose_up = {"FLU": -30, "FRD": 30}[frame]
    assert PhysicalModel.of(lever).h(state(p_z=2.0 * UP[frame], pitch=nose_up)) == pytest.approx([2.2 / np.cos(np.radians(30))])


def test_bad_keys_are_layout_errors():
    with pytest.raises(LayoutError) as info:
        layout({"type": "rangefinder", "rotation": [0, 90, 0]},
               {"type": "rangefinder", "position": [0, 0, 0], "floor": "seabed"},
               {"type": "rangefinder", "position": [0, 0, 0], "flor": -3})  # fmt: skip
    assert info.value.problems == [
        "test.toml: sensors[0]: missing key 'position' (a rangefinder's reading depends on its point)",
        "test.toml: sensors[1].floor: expected a number, got a string ('seabed')",
        "test.toml: sensors[2].flor: unknown key for a rangefinder; did you mean 'floor'?",
    ]


@pytest.mark.parametrize("frame", ["FLU", "FRD"])
def test_a_ray_that_misses_the_floor_has_no_reading(frame):
    """Tumbling turns the ray up at times, and near level: the simulator has
    no reading there, the model's formula gives a negative distance or one
    beyond the 50 m reach, ``valid`` says so; where the ray meets the floor
    within reach the two agree."""
    lay = layout({"type": "rangefinder", "position": [0.3, -0.2, 0.1], "rotation": [5, DOWN[frame][1], 20],
                  "floor": -10.0, "noise": 0.0}, frame=frame)  # fmt: skip
    rec = record(lay, Motion.named("tumble", 2), 3.0, 20.0, seed=2)
    model = PhysicalModel.of(lay)
    predicted = np.array([model.h(x) for x in rec.truth])[:, 0]
    missed = np.isnan(rec.readings[:, 0])
    assert 0 < missed.sum() < len(missed)
    assert ((predicted[missed] < 0) | (predicted[missed] > 50.0)).all()
    assert (predicted[missed] > 50.0).any()  # a ray near level: thousands of metres, which no altimeter reads
    assert [bool(REGISTRY["rangefinder"].valid(lay.sensors[0], lay, x)[0]) for x in rec.truth] == list(~missed)
    np.testing.assert_allclose(predicted[~missed], rec.readings[~missed, 0], atol=1e-6)


def test_three_rays_from_one_point_give_height_and_tilt_not_heading_or_horizontal_position():
    rays = [[0, 90, 0], [0, 60, 0], [0, 60, 90]]
    lay = layout(*({"type": "rangefinder", "name": f"f{i}", "position": [0, 0, 0], "rotation": r, "floor": -20}
                   for i, r in enumerate(rays)))  # fmt: skip
    r = analyze(lay, "local")
    assert set(r.observable) == {"p_z", "roll", "pitch"}
    assert {"p_x", "p_y", "yaw"} <= set(r.unseen)  # a flat floor has no features
    one = analyze(layout({"type": "rangefinder", "position": [0, 0, 0], "rotation": [0, 90, 0], "floor": -20}), "local")
    assert one.rank == 1 and one.observable == ()


def test_a_floor_beyond_the_reach_has_no_reading():
    """Looking down from 60 m over the floor: past the default 50 m reach,
    no reading; with ``max_range = 80``, 60 m.  A reach of 0 is refused."""
    from observa.filter.simulate import Path, record

    still = Path(lambda t: np.zeros((len(t), 6)))
    for reach, reads in ((None, False), (80.0, True)):
        lay = layout({"type": "rangefinder", "position": [0, 0, 0], "rotation": [0, 90, 0], "floor": -60.0,
                      **({"max_range": reach} if reach else {})})  # fmt: skip
        rec = record(lay, still, 0.5, 20.0, seed=1, noisy=False)
        assert np.isfinite(rec.readings).all() == reads
        assert REGISTRY["rangefinder"].valid(lay.sensors[0], lay, rec.truth[0][:18]).tolist() == [reads]
        assert PhysicalModel.of(lay).h(rec.truth[0][:18]) == pytest.approx([60.0])  # the formula reads on
    with pytest.raises(LayoutError) as info:
        layout({"type": "rangefinder", "position": [0, 0, 0], "max_range": 0})
    assert info.value.problems == ["test.toml: sensors[0].max_range: must be positive, got 0"]
