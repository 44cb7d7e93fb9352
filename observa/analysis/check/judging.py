"""Judging one layout against its requirements: an :class:`Outcome` per
requirement, with the key path that states it."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field, replace

import numpy as np

from observa.analysis.check.names import instruments, state_problems
from observa.analysis.check.seen import Seen, held_states, seen_in, why_not
from observa.errors import InputError
from observa.layout import Layout, Requirements

#: Reduced layouts a redundancy requirement may ask for, per layout.
MAX_SUBSETS = 20_000


@dataclass(frozen=True)
class Failure:
    """One reason a requirement fails, and the key of the file to blame."""

    text: str
    where: tuple  # key path: ("requirements", "observable") or ("sensors", 3, "name")
    line: int = 0  # the file's line when the key path does not give it (a robot_localization flag's)


@dataclass(frozen=True)
class Outcome:
    """One requirement of one layout, judged."""

    requirement: str  # observable | redundancy | max_sigma.<state> | regression
    status: str  # passed | failed | skipped
    summary: str  # one line: what holds, or what fails
    where: tuple  # the key path that states the requirement
    failures: tuple = ()  # Failure, ...
    # max_sigma: the bound as written, the σ judged in the same unit (None: no bound), that unit ("" for none)
    bound: float | None = None
    value: float | None = None
    unit: str = ""


@dataclass(frozen=True)
class LayoutCheck:
    """Every requirement of one layout, judged, with what they were read from."""

    source: str
    name: str
    view: str
    requirements: Requirements
    outcomes: tuple
    states: tuple
    verdicts: dict  # {state: observable | confounded | unseen} in the view
    tier: dict  # dynamic view: {state: any_motion | smooth_motion | never}
    breaking_sets: tuple = ()  # ((sensor, ...), (lost state, ...)), smallest sets first
    sigma: dict = field(default_factory=dict)  # {state: σ (SI, radians) or None}
    sigma_basis: str = ""  # which bound sigma is, in words
    sigma_kind: dict = field(default_factory=dict)  # which bound sigma is, as data: {"view"} or {"duration", "motion", "rate"}
    units: dict = field(default_factory=dict)  # SI, as the JSON gives σ
    shown_units: dict = field(default_factory=dict)  # as the file writes bounds (angles in degrees)
    stated_in: str = ""  # where the requirements came from, when not the file's [requirements]

    @property
    def passed(self) -> bool:
        return all(o.status != "failed" for o in self.outcomes)

    @property
    def failures(self) -> tuple:
        return tuple(f.text for o in self.outcomes if o.status == "failed" for f in o.failures)

    @property
    def single_points_of_failure(self) -> tuple:
        return tuple(names[0] for names, _ in self.breaking_sets if len(names) == 1)

    @property
    def held(self) -> tuple:
        """States that meet the requirement's level (at the tier asked in the dynamic view)."""
        return held_states(self.states, self.verdicts, self.tier, self.requirements.tier)


def check_layout(layout: Layout, requirements: Requirements | None = None, tables: list | None = None,
                 stated_in: str = "", with_sigma: bool = False) -> LayoutCheck:  # fmt: skip
    """Judge ``layout`` against ``requirements`` (default: its own).

    ``tables``: the file's ``[[sensors]]`` tables, to blame a sensor at its
    line; ``stated_in``: where the requirements came from when not the
    file; ``with_sigma``: compute the bound even without ``max_sigma`` (to
    compare with a baseline).

    >>> from observa.layout import layout_from_dict
    >>> lay = layout_from_dict({"sensors": [
    ...     {"type": "depth", "name": "d1", "position": [1, 0, 0]},
    ...     {"type": "depth", "name": "d2", "position": [-1, 0, 0]}],
    ...     "requirements": {"observable": ["p_z"], "redundancy": 1}})
    >>> c = check_layout(lay)
    >>> c.passed, [o.status for o in c.outcomes], c.single_points_of_failure
    (False, ['passed', 'failed'], ('d1', 'd2'))

    One depth sensor left cannot tell ``p_z`` from a tilt: each is a
    single point of failure.
    """
    from observa.analysis.views import VIEWS

    req = requirements if requirements is not None else layout.requirements
    if req is None:
        raise InputError(f"{layout.source}: no [requirements] to check")
    problems = state_problems(layout, req, stated_in)
    if req.redundancy and not req.observable:
        problems.append(f"{layout.source}: {stated_in or 'requirements.redundancy'}: says how many sensor losses "
                        "observable must survive, and observable names no state")  # fmt: skip
    if problems:
        raise InputError("\n".join(problems))
    view = VIEWS[req.view]
    seen = seen_in(view, layout)
    stated = ("requirements",) if not stated_in else ()
    outcomes = []
    if req.observable:
        outcomes.append(_observable_outcome(req, seen, view, stated))
    breaking = ()
    if req.redundancy:
        outcome, breaking = _redundancy(layout, req, view, seen, outcomes[0], instruments(layout, tables), stated)
        outcomes.append(outcome)
    sigma, basis, prior = {}, "", {}
    if req.max_sigma or with_sigma:
        sigma, basis, prior = _bound(layout, req, view, seen)
    from observa.model.units import bias_units, shown_unit, state_units

    # a σ from the prior is the view's only when the state is observable there (at the tier asked)
    held = set(held_states(seen.states, seen.verdicts, seen.tier, req.tier))
    biases = bias_units(layout)
    for state, bound in req.max_sigma:
        unseen = ""
        if seen.tier and req.duration is None and state not in held:
            unseen = f"{why_not(state, seen)} in the {view.name} view"
        outcomes.append(_sigma_outcome(state, bound, sigma, basis, stated, shown_unit(state, biases),
                                       prior, unseen))  # fmt: skip
    return LayoutCheck(
        source=layout.source,
        name=layout.name,
        view=view.name,
        requirements=req,
        outcomes=tuple(outcomes),
        states=seen.states,
        verdicts=seen.verdicts,
        tier=seen.tier,
        breaking_sets=breaking,
        sigma=sigma,
        sigma_basis=basis,
        sigma_kind=_sigma_kind(req, view, layout) if sigma else {},
        units=state_units(tuple(sigma) or seen.states, layout),
        shown_units={s: shown_unit(s, biases) for s in tuple(sigma) or seen.states},
        stated_in=stated_in,
    )


def _observable_outcome(req: Requirements, seen: Seen, view, stated: tuple) -> Outcome:
    held = set(held_states(seen.states, seen.verdicts, seen.tier, req.tier))
    missing = [s for s in req.observable if s not in held]
    where = stated + ("observable",) if stated else ()
    level = f" ({req.tier})" if seen.tier else ""
    if not missing:
        n = len(req.observable)
        return Outcome("observable", "passed", f"{n} state{'s' if n > 1 else ''} observable{level} in the "
                                               f"{view.name} view", where)  # fmt: skip
    failures = tuple(Failure(f"{why_not(s, seen)} in the {view.name} view"
                             + (f" ({req.tier} required)" if seen.tier else ""), where) for s in missing)  # fmt: skip
    return Outcome("observable", "failed", f"{len(missing)} of {len(req.observable)} states not observable"
                                           f"{level}: {' '.join(missing)}", where, failures)  # fmt: skip


def _redundancy(layout, req, view, seen, observable: Outcome, units: tuple, stated: tuple):
    """Losing whole ``[[sensors]]`` tables (``units``, :func:`instruments`):
    an instrument fails as a unit, a DVL with all its beams."""
    k = req.redundancy
    where = stated + ("redundancy",) if stated else ()
    if observable.status == "failed":
        return Outcome("redundancy", "skipped", "not judged: observable already fails with every sensor",
                       where), ()  # fmt: skip
    names = [u.name for u in units]
    members = {u.name: set(u.sensors) for u in units}
    paths = {u.name: u.where for u in units}
    k_eff = min(k, len(names))
    total = sum(math.comb(len(names), j) for j in range(1, k_eff + 1))
    if total > MAX_SUBSETS:
        raise InputError(f"{layout.source}: requirements.redundancy: {k} of {len(names)} sensors is {total:,} "
                         f"reduced layouts to judge; at most {MAX_SUBSETS:,}")  # fmt: skip
    breaking = []
    for j in range(1, k_eff + 1):
        for lost in itertools.combinations(names, j):
            if any(set(b) <= set(lost) for b, _ in breaking):
                continue  # it contains a smaller breaking set: not minimal
            broken = _broken_by(layout, req, view, seen, set().union(*(members[n] for n in lost)))
            if broken:
                breaking.append((lost, broken))
    if not breaking:
        return Outcome("redundancy", "passed", f"observable holds after losing any {k} sensor"
                                               f"{'s' if k > 1 else ''}", where), ()  # fmt: skip
    failures = []
    for lost, broken in breaking:
        what = ", ".join(broken[:4]) + (" ..." if len(broken) > 4 else "")
        if len(lost) == 1:
            text = f"single point of failure: losing {lost[0]} breaks observable ({what})"
        else:
            text = f"losing {' and '.join(lost)} together breaks observable ({what})"
        failures.append(Failure(text, paths.get(lost[0], where)))
    spofs = sum(1 for lost, _ in breaking if len(lost) == 1)
    summary = f"{len(breaking)} sensor set{'s' if len(breaking) > 1 else ''} whose loss breaks observable"
    if spofs:
        summary += f" ({spofs} single point{'s' if spofs > 1 else ''} of failure)"
    return Outcome("redundancy", "failed", summary, where, tuple(failures)), tuple(breaking)


def _broken_by(layout, req, view, seen: Seen, lost: set) -> tuple:
    """The required states that no longer hold once ``lost`` sensors are gone
    (``why`` in words for each), or ``()``."""
    remaining = tuple(s for s in layout.sensors if s.name not in lost)
    if not remaining:
        return tuple(f"{s} unseen" for s in req.observable)
    reduced = replace(layout, sensors=remaining, warnings=())
    after = seen_in(view, reduced, seen.point, seen.states)
    held = set(held_states(after.states, after.verdicts, after.tier, req.tier))
    return tuple(why_not(s, after) for s in req.observable if s not in held)


def _bound(layout, req, view, seen: Seen) -> tuple[dict, str, dict]:
    """``({state: σ}, basis, {state: prior σ})``: the bound ``max_sigma`` is
    judged on, and the filter's prior it started from (empty for the bound
    of one set of readings, which has no prior)."""
    if req.duration is not None:
        from observa.filter.bound import bound_over_time

        b = bound_over_time(layout, req.motion, req.duration, layout.rate, 0)
        sigma = {s: float(b.sigma[-1, j]) if np.isfinite(b.sigma[-1, j]) else None for j, s in enumerate(b.states)}
        prior = {s: float(b.prior[j]) for j, s in enumerate(b.states)}
        return sigma, f"bound after {req.duration:g} s of {req.motion} motion at {layout.rate:g} Hz", prior
    if view.physical and view.over_time:
        from observa.analysis.views.physical import WINDOW_DT, WINDOW_STEPS
        from observa.filter.bound import bound_over_window
        from observa.filter.stochastic import prior_sigma

        b = bound_over_window(seen.model, seen.point, (), WINDOW_STEPS, WINDOW_DT)
        prior = dict(zip(seen.model.states, map(float, prior_sigma(seen.model))))
        return (dict(b.sigma), f"bound after the window ({WINDOW_STEPS} samples {WINDOW_DT:g} s apart) from the prior",
                prior)  # fmt: skip
    from observa.analysis.bounds import snapshot_bound

    observable = tuple(s for s in seen.states if seen.verdicts[s] == "observable")
    b = snapshot_bound(seen.matrix, seen.noise, seen.states, observable, (), seen.rank)
    return dict(b.sigma), f"bound of one set of readings, {view.name} view", {}


def _sigma_kind(req, view, layout) -> dict:
    """What makes two bounds comparable, as plain data: the view, or the
    duration, motion and rate of the bound over time."""
    if req.duration is not None:
        return {"duration": req.duration, "motion": req.motion, "rate": layout.rate}
    return {"view": view.name}


def _sigma_outcome(state: str, bound: float, sigma: dict, basis: str, stated: tuple, unit: str,
                   prior: dict, unseen: str = "") -> Outcome:  # fmt: skip
    """``unseen``: why ``state`` falls short in the view when the bound came
    from the prior without it being observable there ("" when it is)."""
    from observa.filter.bound import HELD_AT_PRIOR, learnt
    from observa.model.units import shown_value

    where = stated + ("max_sigma", state) if stated else ()
    value = sigma.get(state)
    si_value = value
    shown_unit_ = "" if unit == "1" else unit
    unit = f" {shown_unit_}" if shown_unit_ else ""
    name = f"max_sigma.{state}"
    data = {"bound": bound, "value": None if value is None else shown_value(state, value), "unit": shown_unit_}

    def failed(text):
        return Outcome(name, "failed", text, where, (Failure(text, where),), **data)

    if value is None:
        return failed(f"{state} has no bound (not observable); at most {bound:g}{unit} required")
    got = shown_value(state, si_value)
    if unseen:
        return failed(f"{unseen}: σ {state} = {got:.3g}{unit} is the filter's prior, held, not learnt; at most "
                      f"{bound:g}{unit} required")  # fmt: skip
    if state in prior and not learnt(si_value, prior[state]):
        return failed(f"σ {state} = {got:.3g}{unit} is not below {HELD_AT_PRIOR:g}x its prior "
                      f"{shown_value(state, prior[state]):.3g}{unit}: held, not learnt; {basis}")  # fmt: skip
    if got <= bound:
        return Outcome(name, "passed", f"σ {state} = {got:.3g}{unit} <= {bound:g}{unit}; {basis}", where, **data)
    return failed(f"σ {state} = {got:.3g}{unit} exceeds {bound:g}{unit}; {basis}")
