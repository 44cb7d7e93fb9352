"""``observa rank``: rank, per-state verdicts, groups, directions, combinations.

Two ranks are reported, and they answer different questions:

- ``rank``: at the layout's numbers, read from the singular values of the
  equilibrated matrix (rows, then columns, at unit norm) with relative tolerance :data:`observa.analysis.linalg.RTOL`.
  Position symbols take seeded values (:func:`observa.layout.symbol_value`).
  The verdicts are read at these numbers.
- ``generic_rank``: what the same sensor mix reaches with every placement
  parameter (positions, mounting rotations, field direction) in general
  position: exact rank over GF(p) at seeded random integer points, the
  largest of two draws with two different primes.  By Schwartz-Zippel a
  draw falls short only if a nonzero minor of degree ``<= r*d`` vanishes
  there, with probability ``<= r*d/p``; the report carries the bound for
  both draws.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field

import numpy as np

from observa.model.emission import EmissionModel, build_emission
from observa.seeds import SEED
from observa.layout import Layout
from observa.analysis.linalg import RTOL, rank_mod_p, structure
from observa.analysis.verdicts import GroupedVerdicts, verdicts
from observa.sensors import REGISTRY
from observa.model.symbols import CENTRIPETAL_MODELS, PARAMS
from observa.vocabulary import CONDITION_SECONDS

PRIMES = (2_147_483_647, 2_147_483_629)  # 2**31 - 1 and the prime below it
#: Degree of each parameter in the random draw: a rotation entry is
#: quadratic in its integer quaternion, gravity is fixed.
_DRAW_DEGREE = {**{p: 1 for p in PARAMS["position"] + PARAMS["field"]},
                **{p: 2 for p in PARAMS["rotation"]}, "G": 0}  # fmt: skip


@dataclass(frozen=True)
class GenericRank:
    rank: int
    draws: int
    failure_bound: float  # probability that every draw fell short


@dataclass(frozen=True)
class RankReport(GroupedVerdicts):
    """The result of :func:`analyze_rank`; render it, do not recompute it."""

    view: str
    layout: str
    source: str
    centripetal: str
    states: tuple
    measurements: tuple
    rank: int
    rtol: float
    generic: GenericRank
    observable: tuple
    unseen: tuple
    groups: tuple
    directions: tuple
    symbol_values: dict = field(default_factory=dict)
    other_model: dict | None = None
    lost: tuple = ()  # states with a worse verdict here than in general position
    geometry: tuple = ()  # named geometric causes (when degenerate)
    condition: object = None  # degeneracy.Condition (when degenerate)
    left_out: tuple = ()  # sensors not linear in the feature states: no row in this view
    sigma: dict | None = None  # with the snapshot bound: {state: σ or None}
    combination_sigma: tuple = ()
    fixed: tuple = ()  # states the [motion] envelope holds at zero (in observable too: they are known)

    @property
    def generic_rank(self) -> int:
        return self.generic.rank

    @property
    def degenerate(self) -> bool:
        return self.rank < self.generic.rank


def generic_rank(model: EmissionModel, draws: int = 2) -> GenericRank:
    """Exact generic rank of ``model``'s sensor mix (see module docstring)."""
    m, n = model.shape
    bound = min(m, n)
    rng = random.Random(SEED)
    best, used = 0, 0
    for prime in PRIMES[:draws]:
        used += 1
        best = max(best, rank_mod_p(model.modular(prime, rng), prime))
        if best == bound:  # a draw never overshoots: nothing left to find
            break
    d = max((_draw_degree(b.template) for b in model.blocks), default=0)
    failure = 1.0
    for prime in PRIMES[:used]:
        failure *= min(1.0, best * d / prime)
    if best == bound:
        failure = 0.0
    return GenericRank(best, used, failure)


def _draw_degree(tpl) -> int:
    exps, _ = tpl.monomials
    if exps.size == 0:
        return 0
    weights = np.array([_DRAW_DEGREE[p] for p in tpl.params])
    return int((exps @ weights).max())


def emission_structure(layout: Layout, centripetal: str | None = None):
    """``(model, H, structure)`` of a layout's emission view: the one
    factorization that ``rank`` and ``deps`` both read."""
    model = build_emission(layout, centripetal or layout.centripetal)
    H = model.numeric()
    return model, H, structure(H)


def analyze_rank(
    layout: Layout, centripetal: str | None = None, condition_seconds: float = CONDITION_SECONDS
) -> RankReport:
    """Rank and verdicts of a layout in the emission view.

    When the rank at the layout's numbers is below the generic rank, the
    report also names the states lost, the geometric causes found, and (for
    small layouts, within ``condition_seconds``) the exact condition.

    >>> from observa.layout import layout_from_dict
    >>> lay = layout_from_dict({"sensors": [
    ...     {"type": "gyroscope", "bias": True}, {"type": "zero_rate"}]})
    >>> r = analyze_rank(lay)
    >>> r.rank, r.observable
    (6, ('w_x', 'w_y', 'w_z', 'b_gyroscope1_x', 'b_gyroscope1_y', 'b_gyroscope1_z'))
    """
    model, H, st = emission_structure(layout, centripetal)
    return rank_report(layout, model, st, condition_seconds)


def rank_report(layout: Layout, model: EmissionModel, st, condition_seconds: float = CONDITION_SECONDS) -> RankReport:
    """Read verdicts, groups and combinations off a computed structure."""
    from observa.analysis import degeneracy
    from observa.layout import symbol_value
    from observa.model.envelope import fixed_states

    centripetal = model.centripetal
    states = model.states
    observable, unseen, groups, directions = verdicts(states, st)
    other = None
    if any("products" in REGISTRY[s.type].brings for s in layout.sensors):  # the centripetal model matters
        alt = next(c for c in CENTRIPETAL_MODELS if c != centripetal)
        alt_model = build_emission(layout, alt)
        other = {
            "centripetal": alt,
            "states": len(alt_model.states),
            "rank": structure(alt_model.numeric()).rank,
            "generic_rank": generic_rank(alt_model).rank,
        }
    generic = generic_rank(model)
    extra = {}
    if st.rank < generic.rank:
        extra = {
            "lost": degeneracy.lost_states(model, observable, unseen),
            "geometry": degeneracy.geometry_findings(layout),
            "condition": degeneracy.exact_condition(layout, centripetal, condition_seconds)
            if condition_seconds > 0
            else degeneracy.Condition("skipped", note="not asked for"),
        }
    return RankReport(
        view="emission",
        layout=layout.name or layout.source,
        source=layout.source,
        centripetal=centripetal,
        states=states,
        measurements=model.measurements,
        rank=st.rank,
        rtol=RTOL,
        generic=generic,
        observable=observable,
        unseen=unseen,
        groups=groups,
        directions=directions,
        symbol_values={name: symbol_value(name) for name in model.symbols},
        left_out=model.left_out,
        other_model=other,
        fixed=fixed_states(layout.envelope, states),
        **extra,
    )
