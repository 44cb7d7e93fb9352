"""One conformance suite over the whole sensor registry (tests/conformance.py):
each kind's example against the independent simulator, finite differences,
the emission view, the rank schema and an 80-column terminal.  A kind is
tested by being registered: nothing here names one."""

from __future__ import annotations

import pytest

import conformance
from observa.sensors import REGISTRY

RUNS = [(kind, frame) for kind in REGISTRY for frame in conformance.frames(kind)]


def test_every_kind_has_an_example():
    assert [k for k, kind in REGISTRY.items() if not kind.example] == []


@pytest.mark.parametrize(("kind", "frame"), RUNS)
def test_the_model_agrees_with_the_simulator(kind, frame):
    conformance.check_simulator(kind, frame)


@pytest.mark.parametrize(("kind", "frame"), RUNS)
def test_the_jacobian_agrees_with_finite_differences(kind, frame):
    conformance.check_jacobian(kind, frame)


@pytest.mark.parametrize(("kind", "frame"), [(k, f) for k, f in RUNS if REGISTRY[k].linear])
def test_the_emission_rows_agree_with_the_simulator(kind, frame):
    conformance.check_emission(kind, frame)


@pytest.mark.parametrize("kind", list(REGISTRY))
def test_rank_json_follows_the_schema_and_text_fits_80_columns(kind, tmp_path):
    conformance.check_cli(kind, tmp_path)


def test_a_wrong_model_fails_the_suite(monkeypatch):
    """The suite can fail: a depth sensor whose simulator forgot its lever arm."""
    import dataclasses

    import numpy as np

    def at_the_origin(sensor, traj):
        return traj.positions[4][:, 2:3] + 0.0 * np.zeros((1, 1))

    wrong = dataclasses.replace(REGISTRY["depth"], simulate=at_the_origin)
    monkeypatch.setitem(REGISTRY, "depth", wrong)
    conformance._run.cache_clear()
    with pytest.raises(AssertionError, match="model and simulator differ"):
        conformance.check_simulator("depth", "FLU")
    conformance._run.cache_clear()


def test_a_reading_where_valid_says_none_fails_the_suite(monkeypatch):
    """Both directions of ``valid``: a landmark camera whose simulator still
    reads a landmark behind it (the point reflected through the camera
    centre, as the formula does) fails where ``valid`` says there is no
    reading; the kind's own simulator, which gives NaN there, passes."""
    import dataclasses

    import numpy as np

    def reflected(sensor, traj):
        camera = traj.point_position(traj.body_point(sensor))
        out = []
        for landmark in sensor.option("landmarks"):
            c = traj.to_sensor(sensor, np.asarray(landmark, float) - camera)
            out += [c[:, 1] / c[:, 0], c[:, 2] / c[:, 0]]
        return np.stack(out, axis=1)

    kind = REGISTRY["landmark"]
    behind = {"sensors": [{"type": "landmark", "name": "cam", "position": [0.2, 0.1, -0.1], "field_of_view": 170,
                           "landmarks": [[8.0, 1.0, 0.0], [9.0, -2.0, 1.0], [-7.0, 0.5, -2.0]]}]}  # fmt: skip
    monkeypatch.setitem(REGISTRY, "landmark", dataclasses.replace(kind, example=behind, simulate=reflected))
    conformance._run.cache_clear()
    try:
        with pytest.raises(AssertionError, match="the simulator reads where valid"):
            conformance.check_simulator("landmark", "FLU")
        monkeypatch.setitem(REGISTRY, "landmark", dataclasses.replace(kind, example=behind))
        conformance._run.cache_clear()
        conformance.check_simulator("landmark", "FLU")
    finally:
        conformance._run.cache_clear()
