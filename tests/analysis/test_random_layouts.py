"""The tiers on layouts nobody designed (tests/random_layouts.py: every
kind's example tables, varied): every never state named, and the bound
over time in agreement.  bench/tiers_sweep.py runs the same over more."""

from __future__ import annotations

import numpy as np
import pytest

from observa.analysis.jets import generic_inputs, hidden, jet_matrix
from observa.analysis.symmetries import hidings
from observa.analysis.views.physical import tiers_at
from observa.filter.ekf import prior_only_covariance, run_filter
from observa.filter.simulate import Motion, record
from observa.filter.stochastic import prior_sigma, process_model
from observa.filter.verify import Judged
from observa.model.physical import PhysicalModel, random_state
from observa.sensors import REGISTRY
from random_layouts import random_layout

RANDOM = [random_layout(np.random.default_rng([11, k])) for k in range(40)]


def test_the_random_layouts_draw_every_kind():
    drawn = {s.type for lay in RANDOM for s in lay.sensors}
    assert drawn == {name for name, kind in REGISTRY.items() if not kind.needs_rest}


def test_no_random_layout_leaves_a_hidden_direction_unnamed():
    """The named symmetries' hidden parts span the smooth-motion test's
    whole hidden subspace, on each of 40 random layouts."""
    for lay in RANDOM:
        model = PhysicalModel.of(lay)
        x = random_state(model, 0)
        Q, scale = hidden(*jet_matrix(model, x, generic_inputs(0)))
        assert hidings(model, x, Q, scale)[1] == (), lay.name


def judged(lay, duration=10.0, rate=20.0) -> dict:
    """``{state: (tier, learnt-or-revealed)}`` by the bound along excite: a
    never state judged along its hidden direction (as verify judges it), a
    loose motion model (random walks 100x as intense) telling learning from
    the readings apart from learning from the motion model; an observable
    one revealed (σ below 0.9 of the prior's and of a filter that reads
    nothing) at the layout's noise or, where weak, at a hundredth of it."""
    model = PhysicalModel.of(lay)
    rec = record(lay, Motion.named("excite", 0), duration, rate, 0)
    s0 = prior_sigma(model)
    P0 = np.diag(s0**2)
    absent = np.where(np.isnan(rec.readings), np.nan, 0.0)

    def runs(process, noise):
        go = lambda P: run_filter(model, rec.times, absent, noise, rec.truth, rec.truth[0], P, process,  # noqa: E731
                                  ideal=True).covariance  # fmt: skip
        return go(P0), go(P0 * 100), prior_only_covariance(model, rec.times, rec.truth, P0, process)

    process = process_model(lay)
    loose = {**process, "a": process["a"] * 100, "alpha": process["alpha"] * 100}
    tier = tiers_at(model, rec.truth[-1], 0)
    Q, scale = hidden(*jet_matrix(model, rec.truth[-1], generic_inputs(0)))
    B = np.linalg.qr((Q / scale[:, None]) / s0[:, None])[0] if Q.shape[1] else np.zeros((len(s0), 0))
    cases = {"nominal": runs(process, rec.noise)}
    out = {}
    for j, s in enumerate(model.states):
        d = np.eye(len(s0))[j]
        if tier[s] == "never" and B.shape[1]:
            d = s0 * (B @ (B.T @ (d / s0)))
            d = d / d[j] if abs(d[j]) > 1e-9 * np.abs(d).max() else np.eye(len(s0))[j]

        def along(key):
            if key not in cases:
                cases[key] = runs(loose, rec.noise) if key == "loose" else runs(process, rec.noise / 100)
            C = cases[key]
            return Judged(*(float(np.sqrt(max(d @ M @ d, 0.0))) for M in (C[0], C[1], P0, C[2])))

        if tier[s] == "never":
            out[s] = (tier[s], along("nominal").learnt and along("loose").learnt)
        else:
            revealed = lambda J: J.sigma <= 0.9 * min(J.prior, J.uninformed)  # noqa: E731
            out[s] = (tier[s], revealed(along("nominal")) or revealed(along("quiet")))
    return out


@pytest.mark.parametrize("k", range(6))
def test_the_bound_learns_no_never_state_and_reveals_every_observable_one(k):
    for state, (tier, seen) in judged(RANDOM[k]).items():
        assert seen == (tier != "never"), (RANDOM[k].name, state, tier)
