"""A physical view's report is made once per process for what it is made
of: asked again it is the same object; any difference (the layout, a kind
defined anew, the point, the seed) makes it again; what is kept cannot be
changed in place."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from observa.analysis.views import VIEWS
from observa.analysis.views import physical
from observa.layout import load_layout
from observa.sensors import REGISTRY

LAYOUTS = Path(__file__).parents[2] / "layouts"


@pytest.fixture
def made(monkeypatch):
    """The reports this test makes (a fresh store), counted by the structures built."""
    monkeypatch.setattr(physical, "_SEEN", {})
    built = []
    real = physical.structure
    monkeypatch.setattr(physical, "structure", lambda A: built.append(1) or real(A))
    return built


def test_the_same_question_is_answered_once(made):
    lay, local = load_layout(LAYOUTS / "depth4.toml"), VIEWS["local"]
    first, _ = local.analyze(lay)
    once = len(made)
    assert once > 0 and local.analyze(lay)[0] is first and len(made) == once
    assert local.analyze(load_layout(LAYOUTS / "depth4.toml"))[0] is first  # read again: the same layout
    moved = replace(lay, sensors=(replace(lay.sensors[0], position=(0.3, 0.0, 0.0)), *lay.sensors[1:]))
    for other in (dict(layout=moved), dict(layout=lay, seed=1), dict(layout=lay, at={"roll": 10.0})):
        report, _ = local.analyze(other.pop("layout"), **other)
        assert report is not first and report.states == first.states
    assert VIEWS["dynamic"].analyze(lay)[0].view == "dynamic"


def test_a_kind_defined_anew_is_asked_again(made, monkeypatch):
    lay, local = load_layout(LAYOUTS / "depth4.toml"), VIEWS["local"]
    first, _ = local.analyze(lay)
    monkeypatch.setitem(REGISTRY, "depth", replace(REGISTRY["depth"]))
    assert local.analyze(lay)[0] is not first


def test_what_is_kept_is_read_only(made):
    report, st = VIEWS["local"].analyze(load_layout(LAYOUTS / "depth4_coplanar.toml"))
    arrays = [v for v in (*vars(st).values(), *vars(report).values()) if isinstance(v, np.ndarray) and v.size]
    assert arrays and st.directions.size
    for a in arrays:
        with pytest.raises(ValueError, match="read-only"):
            a.flat[0] = 1.0
