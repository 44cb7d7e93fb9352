"""A physical view's report is made once per process for what it is made
of: asked again it is not made again; any difference (the layout, a kind
defined anew, the point, the seed) makes it again; each caller is handed
its own copy, so what one changes the next is not given."""

from __future__ import annotations

import gc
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
    """The matrices factorized while the test runs (a fresh store of reports)."""
    monkeypatch.setattr(physical, "_SEEN", {})
    built = []
    real = physical.structure
    monkeypatch.setattr(physical, "structure", lambda A: built.append(1) or real(A))
    return built


def test_the_same_question_is_answered_once(made):
    lay, local = load_layout(LAYOUTS / "depth4.toml"), VIEWS["local"]
    first, _ = local.analyze(lay)
    once = len(made)
    again, _ = local.analyze(load_layout(LAYOUTS / "depth4.toml"))  # read again: the same layout
    assert once > 0 and len(made) == once
    assert (again.rank, again.observable, again.tier, again.operating_point) == \
           (first.rank, first.observable, first.tier, first.operating_point)  # fmt: skip
    moved = replace(lay, sensors=(replace(lay.sensors[0], position=(0.3, 0.0, 0.0)), *lay.sensors[1:]))
    for other in (dict(layout=moved), dict(layout=lay, seed=1), dict(layout=lay, at={"roll": 10.0})):
        before = len(made)
        report, _ = local.analyze(other.pop("layout"), **other)
        assert len(made) > before and report.states == first.states


def test_each_caller_gets_its_own_copy(made):
    lay, dynamic = load_layout(LAYOUTS / "depth4_coplanar.toml"), VIEWS["dynamic"]
    first, st = dynamic.analyze(lay)
    first.tier[first.states[0]] = "changed"
    first.operating_point.clear()
    st.directions[...] = 0.0
    again, st_again = dynamic.analyze(lay)
    assert again.tier[again.states[0]] != "changed" and again.operating_point
    assert st_again.directions.size and np.abs(st_again.directions).max() > 0


def test_a_kind_defined_anew_is_asked_again(made, monkeypatch):
    lay, local = load_layout(LAYOUTS / "depth4.toml"), VIEWS["local"]
    local.analyze(lay)
    before = len(made)
    for _ in range(20):  # each new kind freed after use: its id may be a freed one's, the entry keeps the old
        monkeypatch.setitem(REGISTRY, "depth", replace(REGISTRY["depth"]))
        local.analyze(lay)
        gc.collect()
    assert len(made) >= before + 20
