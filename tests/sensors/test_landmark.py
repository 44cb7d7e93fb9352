"""The landmark kind: a camera's normalised image coordinates of known world
points, looking along its +x axis."""

from __future__ import annotations

import numpy as np
import pytest

from observa.analysis.ambiguity import find_ambiguities
from observa.analysis.views import analyze
from observa.errors import LayoutError
from observa.model.physical import KINEMATIC, PhysicalModel, random_state
from observa.sensors import REGISTRY

from helpers import layout, run_cli

POINTS = [[8.0, 1.0, 0.0], [9.0, -2.0, 1.0], [7.0, 0.0, -2.0]]  # ahead of the body, not on one line


def state(**values):
    x = np.zeros(len(KINEMATIC))
    for name, v in values.items():
        x[KINEMATIC.index(name)] = np.radians(v) if name in ("roll", "pitch", "yaw") else v
    return x


def test_image_coordinates_by_hand():
    ahead = layout({"type": "landmark", "name": "cam", "position": [0, 0, 0], "landmarks": [[2, 0.5, -0.4], [4, 0, 1]]})
    model = PhysicalModel.of(ahead)
    assert model.measurements == ("cam.u0", "cam.v0", "cam.u1", "cam.v1")
    assert len(model.noise) == 4 and model.noise[0] == REGISTRY["landmark"].noise
    assert model.h(state()) == pytest.approx([0.25, -0.2, 0.0, 0.25])
    # mounted looking left (yaw 90), from 1 m forward of the body origin
    left = layout({"type": "landmark", "position": [1, 0, 0], "rotation": [0, 0, 90], "landmarks": [[1, 2, 0.4]]})
    assert PhysicalModel.of(left).h(state()) == pytest.approx([0.0, 0.2])


def test_bad_keys_are_layout_errors():
    with pytest.raises(LayoutError) as info:
        layout({"type": "landmark", "position": [0, 0, 0]},
               {"type": "landmark", "position": [0, 0, 0], "landmarks": []},
               {"type": "landmark", "position": [0, 0, 0], "landmarks": [[1, 2, 3], [4, 5]]},
               {"type": "landmark", "position": [0, 0, 0], "landmarks": [[1, 2, 3], 4]})  # fmt: skip
    assert info.value.problems == [
        "test.toml: sensors[0]: missing key 'landmarks'",
        "test.toml: sensors[1].landmarks: expected a non-empty list of [x, y, z] points, got a list of 0",
        "test.toml: sensors[2].landmarks[1]: expected 3 numbers, got 2",
        "test.toml: sensors[3].landmarks[1]: expected 3 numbers, got a number (4)",
    ]


def test_a_landmark_behind_the_camera_is_allowed_and_read_as_its_reflection():
    """A real camera cannot see it; the layout may still name it (the body
    moves away from its default state), the formula reads the point reflected
    through the camera centre, and ``valid`` says there is no reading."""
    lay = layout({"type": "landmark", "position": [0, 0, 0], "landmarks": [[-2, 0.5, -0.4]]})
    reflected = layout({"type": "landmark", "position": [0, 0, 0], "landmarks": [[2, -0.5, 0.4]]})
    x = state()
    assert PhysicalModel.of(lay).h(x) == pytest.approx([-0.25, 0.2])
    assert PhysicalModel.of(reflected).h(x) == pytest.approx([-0.25, 0.2])
    assert not REGISTRY["landmark"].valid(lay.sensors[0], lay, x).any()
    assert REGISTRY["landmark"].valid(lay.sensors[0], lay, state(yaw=180)).all()


def test_the_simulator_reads_no_landmark_behind_the_camera():
    """At rest the camera looks along +x: the landmark 2 m behind it gives
    no reading (NaN, which the filter skips), where ``valid`` says none;
    the one 4 m ahead reads (0.5 / 4, -0.4 / 4)."""
    from observa.filter.simulate import Path, record

    lay = layout({"type": "landmark", "name": "cam", "position": [0, 0, 0],
                  "landmarks": [[4, 0.5, -0.4], [-2, 0.5, -0.4]]})  # fmt: skip
    rec = record(lay, Path(lambda t: np.zeros((len(t), 6))), 1.0, 20.0, seed=1, noisy=False)
    assert np.isnan(rec.readings[:, 2:4]).all()
    assert rec.readings[:, 0:2] == pytest.approx(np.tile([0.125, -0.1], (len(rec.readings), 1)), abs=1e-9)
    assert REGISTRY["landmark"].valid(lay.sensors[0], lay, rec.truth[0][:18]).tolist() == [True, True, False, False]


def camera(*points):
    return layout({"type": "landmark", "name": "cam", "position": [0.1, 0.0, 0.05], "landmarks": list(points)})


def test_three_known_points_give_position_and_attitude_locally():
    r = analyze(camera(*POINTS), "local")
    assert set(r.observable) == {"p_x", "p_y", "p_z", "roll", "pitch", "yaw"}
    assert r.rank == 6
    two = analyze(camera(*POINTS[:2]), "local")  # four readings: two directions stay free
    assert two.rank == 4 and not two.observable


def test_three_known_points_leave_other_poses_with_the_same_readings():
    """Perspective-three-point: a second camera pose, every point in front
    of it, sees the three points exactly where the true one does."""
    lay = camera(*POINTS)
    model = PhysicalModel.of(lay)
    truth = random_state(model, 0)
    found = find_ambiguities(lay, analyze(lay, "local").observable, seed=0)
    assert found and all(a.differs_in == ("p_x", "p_y", "p_z", "attitude") for a in found)
    for a in found:
        x = truth.copy()
        x[0:3] = [a.state[s] for s in ("p_x", "p_y", "p_z")]
        x[9:12] = np.radians([a.state[s] for s in ("roll", "pitch", "yaw")])
        np.testing.assert_allclose(model.h(x), model.h(truth), atol=1e-9)
        assert REGISTRY["landmark"].valid(lay.sensors[0], lay, x).all()  # in view: not the reflection
        assert np.linalg.norm(x[0:3] - truth[0:3]) > 1.0


def test_ambiguities_of_a_camera_in_the_cli(tmp_path):
    path = tmp_path / "camera.toml"
    points = ", ".join(f"[{x}, {y}, {z}]" for x, y, z in POINTS)
    path.write_text(f'[[sensors]]\ntype = "landmark"\nposition = [0, 0, 0]\nlandmarks = [{points}]\n', encoding="utf-8")
    out = run_cli("rank", str(path), "--view", "local", "--ambiguities")
    assert out.returncode == 0, out.stderr
    assert "global ambiguity: the same readings with a different p_x, p_y, p_z, attitude" in out.stdout


def test_the_camera_sees_only_its_field_of_view():
    """A landmark 70 degrees off the axis is outside the default 120-degree
    cone and inside a 150-degree one: no reading and ``valid`` false in the
    first, a reading in the second; 0 or 180 degrees is refused, naming the key."""
    from observa.filter.simulate import Path, record

    off = [[1.0, np.tan(np.radians(70.0)), 0.0], [4.0, 0.0, 0.0]]
    still = Path(lambda t: np.zeros((len(t), 6)))
    for fov, seen in ((None, False), (150.0, True)):
        lay = layout({"type": "landmark", "name": "cam", "position": [0, 0, 0], "landmarks": off,
                      **({"field_of_view": fov} if fov else {})})  # fmt: skip
        rec = record(lay, still, 0.5, 20.0, seed=1, noisy=False)
        assert np.isfinite(rec.readings[:, 0:2]).all() == seen and np.isfinite(rec.readings[:, 2:4]).all()
        assert REGISTRY["landmark"].valid(lay.sensors[0], lay, rec.truth[0][:18]).tolist() == [seen, seen, True, True]
    with pytest.raises(LayoutError) as info:
        layout({"type": "landmark", "position": [0, 0, 0], "landmarks": POINTS, "field_of_view": 0},
               {"type": "landmark", "position": [0, 0, 0], "landmarks": POINTS, "field_of_view": 180})  # fmt: skip
    assert [p.split(": ", 1)[1] for p in info.value.problems] == [
        "sensors[0].field_of_view: must be above 0 and below 180 degrees, got 0",
        "sensors[1].field_of_view: must be above 0 and below 180 degrees, got 180"]


def test_a_field_of_view_in_radians_is_warned():
    lay = layout({"type": "landmark", "position": [0, 0, 0], "landmarks": POINTS, "field_of_view": 2.0944})
    assert [w.split(": ", 1)[1] for w in lay.warnings] == [
        "sensors[0].field_of_view: 2.0944 looks like radians; field_of_view is in degrees: 120 "
        "(units_checked = true at the top of the file silences this)"]
    assert not layout({"type": "landmark", "position": [0, 0, 0], "landmarks": POINTS, "field_of_view": 90}).warnings
