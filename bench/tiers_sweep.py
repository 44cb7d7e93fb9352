"""The tiers against the bound over time, over random layouts of every kind.

Run from the repository root:  python bench/tiers_sweep.py [seed] [count] [duration] [rate]

Not a timing: how often the dynamic view's tiers and the posterior
Cramér–Rao bound (observa.filter.bound's recursion, the ideal filter along
the simulator's excite motion) agree.  For each state:

- ``never``: the bound must not learn it, judged along the hidden
  direction through the state (as verify judges, in prior-scaled units):
  learnt is σ at most 0.3 of the prior's and of a filter that reads
  nothing, and not following a 10x wider prior.  Where it does learn it,
  the run is repeated with the motion model's random walks (a, alpha)
  100 times as intense: a state learnt only from the motion model (the
  other motion's inputs unlikely) is then not learnt, and counted apart.
- ``any_motion`` / ``smooth_motion``: the bound must reveal it: σ below
  0.9 of the prior's and of the reading-free filter's; where it does not,
  the run is repeated with every reading's noise a hundredth: a state
  revealed then is there but weak at the layout's noises (counted apart),
  one still not revealed is a disagreement.

Random layouts: tests/random_layouts.py (every kind's example tables,
varied).  Prints each disagreement and the counts.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

import observa  # noqa: E402,F401
from observa.analysis.jets import generic_inputs, hidden, jet_matrix  # noqa: E402
from observa.analysis.views.physical import tiers_at  # noqa: E402
from observa.filter.ekf import prior_only_covariance, run_filter  # noqa: E402
from observa.filter.simulate import Motion, record  # noqa: E402
from observa.filter.stochastic import prior_sigma, process_model  # noqa: E402
from observa.filter.verify import Judged  # noqa: E402
from observa.model.physical import PhysicalModel  # noqa: E402
from random_layouts import random_layout  # noqa: E402

REVEALED = 0.9


def judge(lay, duration: float, rate: float, seed: int = 0) -> dict:
    """``{state: (tier, verdict)}``, verdict one of agree, learnt_by_motion_model, disagree."""
    model = PhysicalModel.of(lay)
    rec = record(lay, Motion.named("excite", seed), duration, rate, seed)
    s0 = prior_sigma(model)
    P0 = np.diag(s0**2)
    absent = np.where(np.isnan(rec.readings), np.nan, 0.0)

    def runs(process, noise=rec.noise):
        narrow = run_filter(model, rec.times, absent, noise, rec.truth, rec.truth[0], P0, process, ideal=True)
        wide = run_filter(model, rec.times, absent, noise, rec.truth, rec.truth[0], P0 * 100, process, ideal=True)
        free = prior_only_covariance(model, rec.times, rec.truth, P0, process)
        return narrow.covariance, wide.covariance, free

    process = process_model(lay)
    nominal = runs(process)
    loose = quiet = None
    tier = tiers_at(model, rec.truth[-1], seed)
    Q, scale = hidden(*jet_matrix(model, rec.truth[-1], generic_inputs(seed)))
    B = np.linalg.qr((Q / scale[:, None]) / s0[:, None])[0] if Q.shape[1] else np.zeros((len(s0), 0))
    out = {}
    for j, s in enumerate(model.states):
        d = np.eye(len(s0))[j]
        if tier[s] == "never" and B.shape[1]:
            d = s0 * (B @ (B.T @ (d / s0)))
            d = d / d[j] if abs(d[j]) > 1e-9 * np.abs(d).max() else np.eye(len(s0))[j]

        def along(C):
            return Judged(*(float(np.sqrt(max(d @ M @ d, 0.0))) for M in (C[0], C[1], P0, C[2])))

        J = along(nominal)
        if tier[s] == "never":
            verdict = "agree"
            if J.learnt:
                if loose is None:
                    loose = runs({**process, "a": process["a"] * 100, "alpha": process["alpha"] * 100})
                verdict = "learnt_by_motion_model" if not along(loose).learnt else "disagree"
        else:
            verdict = "agree" if J.sigma <= REVEALED * min(J.prior, J.uninformed) else None
            if verdict is None:  # not revealed at these noises: is it weak, or not there at all?
                if quiet is None:
                    quiet = runs(process, rec.noise / 100)
                weak = along(quiet)
                verdict = "weak" if weak.sigma <= REVEALED * min(weak.prior, weak.uninformed) else "disagree"
        out[s] = (tier[s], verdict)
    return out


def main(seed: int = 0, count: int = 100, duration: float = 20.0, rate: float = 20.0) -> None:
    rng = np.random.default_rng(seed)
    counts = {"agree": 0, "learnt_by_motion_model": 0, "weak": 0, "disagree": 0}
    layouts_bad = 0
    for _ in range(count):
        lay = random_layout(rng)
        result = judge(lay, duration, rate)
        for tier, verdict in result.values():
            counts[verdict] += 1
        bad = [f"{s} ({t})" for s, (t, v) in result.items() if v == "disagree"]
        by_model = [s for s, (t, v) in result.items() if v == "learnt_by_motion_model"]
        weak = [s for s, (t, v) in result.items() if v == "weak"]
        if bad or by_model or weak:
            layouts_bad += bool(bad)
            print(f"{lay.name}: disagree {' '.join(bad) or '-'}; never, learnt from the motion model: "
                  f"{' '.join(by_model) or '-'}; observable, revealed only at 1/100 of the noise: "
                  f"{' '.join(weak) or '-'}")  # fmt: skip
    print(f"{count} layouts ({duration:g} s at {rate:g} Hz, excite): states {counts}; "
          f"layouts with a disagreement: {layouts_bad}")  # fmt: skip


if __name__ == "__main__":
    args = sys.argv[1:]
    main(*(int(a) for a in args[:2]), *(float(a) for a in args[2:4]))
