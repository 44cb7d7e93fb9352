"""``observa check``: judging a layout against its ``[requirements]``.

Each requirement becomes one outcome (passed, failed or skipped), with the
key path of the file that states it, so that a CI annotation can point at
the line:

- ``observable``: every listed state observable in the requirement's view,
  read by the view's own matrices at the seeded generic operating point
  (seed 0, as ``observa rank``), the same rank tolerance; in the dynamic
  view at least at the required tier (``any_motion`` by default, or
  ``smooth_motion``).
- ``redundancy = k``: the ``observable`` list still holds after losing any
  ``j <= k`` sensors.  Every *minimal* set whose loss breaks it is
  reported (a set no smaller breaking set is part of; every larger set
  that contains one breaks too, since losing readings never makes a state
  observable).  Sets of one are the single points of failure.  A reduced
  layout is the Layout without those sensors, judged at the same operating
  point (the remaining states keep their values).
- ``max_sigma``: each bound against the Cramér–Rao σ: the view's bound of
  one set of readings (emission, local), the bound the dynamic view's window
  reaches from the filter's prior, or, with ``duration``, the posterior
  bound at the end of that many seconds of ``motion``
  (:func:`observa.filter.bound.bound_over_time`, seed 0).  Angles are
  compared in degrees, as the file writes them.

A run also keeps each layout's verdicts and σ, so that two runs compare
(:func:`compare`): a stored baseline, or the layout's version at a git ref.
"""

from __future__ import annotations

import functools
import itertools
import math
import os
from dataclasses import dataclass, field, replace

import numpy as np

from observa.errors import InputError
from observa.layout import Layout, Requirements
from observa.layout.reading import did_you_mean
from observa.vocabulary import CHECK_TOLERANCE

#: What a layout without an earlier result is told.
NEW = "new: no earlier result to compare with"
#: A σ worse than the baseline's by more than this fraction is a regression.
TOLERANCE = CHECK_TOLERANCE
#: Reduced layouts a redundancy requirement may ask for, per layout.
MAX_SUBSETS = 20_000
#: Estimated seconds of work below which a batch stays in this process:
#: starting worker processes costs more than it saves on a few layouts.
PARALLEL_SECONDS = 2.0
#: Rough seconds per judgement of one (reduced) layout, by view, measured on
#: the bundled layouts; the bound over time costs per sample.
_COST = {"emission": 0.004, "local": 0.002, "dynamic": 0.02}
_COST_PER_SAMPLE = 5e-5


@dataclass(frozen=True)
class Failure:
    """One reason a requirement fails, and the key of the file to blame."""

    text: str
    where: tuple  # key path: ("requirements", "observable") or ("sensors", 3, "name")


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
        return _held(self.states, self.verdicts, self.tier, self.requirements.tier)


# --------------------------------------------------------------------------
# What a layout's view sees


@dataclass(frozen=True)
class _Seen:
    states: tuple
    verdicts: dict
    groups: tuple
    tier: dict
    matrix: object  # the matrix the verdicts were read from (for the snapshot bound)
    noise: object
    rank: int
    model: object
    point: object  # operating point of a physical view


def _seen(view, layout: Layout, x: np.ndarray | None = None, full_states: tuple | None = None) -> _Seen:
    """The verdicts of ``layout`` in ``view``: the matrices ``observa rank``
    reads, at the seeded generic point or at ``x`` (given over
    ``full_states``: a reduced layout takes the values of its remaining
    states)."""
    from observa.analysis.linalg import structure
    from observa.analysis.verdicts import verdicts

    if not view.physical:
        from observa.analysis.rank import emission_structure

        model, H, st = emission_structure(layout)
        states, tier, point, M = model.states, {}, None, H
    else:
        from observa.analysis.views.physical import dynamic_matrices, tiers
        from observa.model.physical import PhysicalModel, random_state

        model = PhysicalModel.of(layout)
        states = model.states
        if x is None:
            point = random_state(model, 0)
        else:
            index = {s: j for j, s in enumerate(full_states)}
            point = np.array([x[index[s]] for s in states])
        tier, held = {}, None
        if view.over_time:  # the window with the inputs projected out, and held (the tiers)
            M, held = dynamic_matrices(model, point)
        else:
            M = view.matrix_at(model, point)
        st = structure(M)
    observable, unseen, groups, _ = verdicts(states, st)
    found = {s: "observable" if s in observable else "unseen" if s in unseen else "confounded" for s in states}
    if view.physical and view.over_time:
        tier = tiers(states, observable, held)
    return _Seen(states, found, groups, tier, M, model.noise, st.rank, model, point)


def _held(states, verdicts, tier, required_tier) -> tuple:
    if tier and required_tier == "smooth_motion":
        return tuple(s for s in states if tier.get(s) in ("any_motion", "smooth_motion"))
    return tuple(s for s in states if verdicts.get(s) == "observable")


def _why_not(state: str, seen: _Seen) -> str:
    """Why ``state`` falls short, in a few words."""
    if state not in seen.verdicts:
        return f"{state} unseen: no sensor brings it"
    if seen.tier and seen.tier[state] != "any_motion":
        return (f"{state} only with smooth motion" if seen.tier[state] == "smooth_motion"
                else f"{state} never observable")  # fmt: skip
    verdict = seen.verdicts[state]
    if verdict == "confounded":
        group = next((g.states for g in seen.groups if state in g.states), ())
        others = [s for s in group if s != state][:3]
        return f"{state} confounded with {' '.join(others)}" + (" ..." if len(group) > 4 else "")
    return f"{state} {verdict}"


# --------------------------------------------------------------------------
# Requirement names


@functools.lru_cache(maxsize=8)
def _every_kind_states(view, centripetal: str) -> tuple:
    from observa.layout.reading import Sensor
    from observa.sensors import REGISTRY

    sensors = tuple(Sensor(name, name, axes=kind.row_labels({})) for name, kind in REGISTRY.items())
    return tuple(view.states(Layout(sensors=sensors, centripetal=centripetal), centripetal))


def view_vocabulary(view, layout: Layout) -> tuple:
    """Every state name ``view`` can have: those of a layout with a sensor of
    every kind, and ``layout``'s own (its biases).  A name outside it is a
    typo; a name in it that ``layout`` lacks is a state no sensor brings."""
    own = view.states(layout)
    if view.physical:  # the physical views' states are the same for every sensor mix, but for biases
        return own
    return own + tuple(s for s in _every_kind_states(view, layout.centripetal) if s not in own)


def state_problems(layout: Layout, requirements: Requirements, stated_in: str = "") -> list:
    """Every requirement state that is not a state of its view, each with
    the file, the key (or ``stated_in``) and the near miss."""
    from observa.analysis.views import VIEWS

    view = VIEWS[requirements.view]
    states = view_vocabulary(view, layout)
    problems = []
    where = stated_in or "requirements.observable"
    for s in requirements.observable:
        if s not in states:
            problems.append(f"{layout.source}: {where}: {s!r} is not a state of the {view.name} view"
                            f"{did_you_mean(s, states)}")  # fmt: skip
    if requirements.duration is not None:  # the bound over time's own limits, found here with the file's name
        from observa.errors import ObservaError
        from observa.filter.verify import check_size
        from observa.model.physical import PhysicalModel

        samples = requirements.duration * layout.rate
        if samples < 10:
            problems.append(f"{layout.source}: requirements.duration: {requirements.duration:g} s at "
                            f"{layout.rate:g} Hz is {samples:g} samples; the bound over time needs at least 10")
        else:
            try:
                check_size(len(PhysicalModel.of(layout).states), requirements.duration, layout.rate)
            except ObservaError as exc:
                problems.append(f"{layout.source}: requirements.duration: {exc}")
    if requirements.max_sigma:
        if requirements.duration is not None:
            from observa.model.physical import PhysicalModel

            sigma_states, what = PhysicalModel.of(layout).states, "the bound over time"
        else:
            sigma_states, what = states, f"the {view.name} view"
        for s, _ in requirements.max_sigma:
            if s not in sigma_states:
                problems.append(f"{layout.source}: requirements.max_sigma.{s}: not a state of {what}"
                                f"{did_you_mean(s, sigma_states)}")  # fmt: skip
    return problems


def sensor_paths(layout: Layout, tables: list | None) -> dict:
    """``{sensor name: key path}`` of the table each sensor was written in
    (its ``name`` line when it has one).  A table the reader expanded into
    several sensors (a DVL's beams, ``<name>_b<k>``) is the table of each."""
    out = {}
    if not tables:
        return {s.name: ("sensors",) for s in layout.sensors}
    counts: dict = {}
    parts = list(layout.sensors)
    k = 0
    for i, table in enumerate(tables):
        kind = table.get("type") if isinstance(table, dict) else None
        counts[kind] = counts.get(kind, 0) + 1
        name = table.get("name", f"{kind}{counts[kind]}") if isinstance(table, dict) else None
        path = ("sensors", i, "name") if isinstance(table, dict) and "name" in table else ("sensors", i)
        if k < len(parts) and parts[k].name == name:
            out[parts[k].name] = path
            k += 1
            continue
        beam = 1
        while k < len(parts) and parts[k].name == f"{name}_b{beam}":
            out[parts[k].name] = path
            k, beam = k + 1, beam + 1
    for s in parts[k:]:
        out.setdefault(s.name, ("sensors",))
    return out


@dataclass(frozen=True)
class Instrument:
    """One ``[[sensors]]`` table: what fails as a unit (a DVL and all its beams)."""

    name: str
    where: tuple  # key path of the table (its name line when it has one)
    sensors: tuple  # the layout's sensor names it became


def instruments(layout: Layout, tables: list | None = None) -> tuple:
    """The layout's sensors grouped by the ``[[sensors]]`` table each was
    written in (:func:`sensor_paths`), in order.  Without the tables, a
    DVL's beams (consecutive ``<name>_b1``, ``<name>_b2``, ...) are one."""
    paths = sensor_paths(layout, tables)
    out: list = []
    for s in layout.sensors:
        where = paths[s.name]
        if len(where) > 1:  # a table of the file: its name, even for a beam
            if out and out[-1].where == where:
                out[-1] = replace(out[-1], sensors=out[-1].sensors + (s.name,))
            else:
                out.append(Instrument(_table_name(tables, where), where, (s.name,)))
            continue
        stem, _, k = s.name.rpartition("_b")
        if stem and k.isdigit() and out and out[-1].name == stem and out[-1].sensors[-1] == f"{stem}_b{int(k) - 1}":
            out[-1] = replace(out[-1], sensors=out[-1].sensors + (s.name,))
        else:
            out.append(Instrument(stem if stem and k == "1" and s.type == "dvl" else s.name, where, (s.name,)))
    return tuple(out)


def _table_name(tables: list, key: tuple) -> str:
    table = tables[key[1]]
    kind = table.get("type")
    count = sum(1 for t in tables[: key[1] + 1] if isinstance(t, dict) and t.get("type") == kind)
    return table.get("name", f"{kind}{count}")


def judgeable(layout: Layout, requirements: Requirements) -> tuple:
    """``(requirements, missing)``: ``requirements`` restricted to the states
    ``layout`` has in their view (an earlier version of a layout, before a
    sensor brought a state), and the states left out, in order."""
    from observa.analysis.views import VIEWS

    states = set(VIEWS[requirements.view].states(layout))
    if requirements.duration is not None:
        from observa.model.physical import PhysicalModel

        sigma_states = set(PhysicalModel.of(layout).states)
    else:
        sigma_states = states
    observable = tuple(s for s in requirements.observable if s in states)
    bounds = tuple((s, b) for s, b in requirements.max_sigma if s in sigma_states)
    missing = [s for s in requirements.observable if s not in states]
    missing += [s for s, _ in requirements.max_sigma if s not in sigma_states and s not in missing]
    kept = replace(requirements, observable=observable, max_sigma=bounds,
                   redundancy=requirements.redundancy if observable else 0)  # fmt: skip
    return kept, tuple(missing)


# --------------------------------------------------------------------------
# Judging one layout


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
    seen = _seen(view, layout)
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
    from observa.report.units import bias_units, shown_unit, state_units

    # a σ from the prior is the view's only when the state is observable there (at the tier asked)
    held = set(_held(seen.states, seen.verdicts, seen.tier, req.tier))
    biases = bias_units(layout)
    for state, bound in req.max_sigma:
        unseen = ""
        if seen.tier and req.duration is None and state not in held:
            unseen = f"{_why_not(state, seen)} in the {view.name} view"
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


def _observable_outcome(req: Requirements, seen: _Seen, view, stated: tuple) -> Outcome:
    held = set(_held(seen.states, seen.verdicts, seen.tier, req.tier))
    missing = [s for s in req.observable if s not in held]
    where = stated + ("observable",) if stated else ()
    level = f" ({req.tier})" if seen.tier else ""
    if not missing:
        n = len(req.observable)
        return Outcome("observable", "passed", f"{n} state{'s' if n > 1 else ''} observable{level} in the "
                                               f"{view.name} view", where)  # fmt: skip
    failures = tuple(Failure(f"{_why_not(s, seen)} in the {view.name} view"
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


def _broken_by(layout, req, view, seen: _Seen, lost: set) -> tuple:
    """The required states that no longer hold once ``lost`` sensors are gone
    (``why`` in words for each), or ``()``."""
    remaining = tuple(s for s in layout.sensors if s.name not in lost)
    if not remaining:
        return tuple(f"{s} unseen" for s in req.observable)
    reduced = replace(layout, sensors=remaining, warnings=())
    after = _seen(view, reduced, seen.point, seen.states)
    held = set(_held(after.states, after.verdicts, after.tier, req.tier))
    return tuple(_why_not(s, after) for s in req.observable if s not in held)


def _bound(layout, req, view, seen: _Seen) -> tuple[dict, str, dict]:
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
    from observa.report.units import shown_value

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


# --------------------------------------------------------------------------
# Many layouts


@dataclass(frozen=True)
class Job:
    """One layout to judge: what :func:`check_layout` takes."""

    layout: Layout
    requirements: Requirements
    tables: list | None = None
    stated_in: str = ""
    with_sigma: bool = False


def _cost(job: Job) -> float:
    req = job.requirements
    n = len(instruments(job.layout, job.tables))
    judged = 1 + sum(math.comb(n, j) for j in range(1, min(req.redundancy, n) + 1))
    seconds = judged * _COST.get(req.view, 0.01)
    if req.duration is not None and (req.max_sigma or job.with_sigma):
        seconds += req.duration * job.layout.rate * _COST_PER_SAMPLE
    return seconds


def _run(job: Job) -> LayoutCheck:
    return check_layout(job.layout, job.requirements, job.tables, job.stated_in, job.with_sigma)


def check_all(jobs: list, processes: int | None = None) -> list:
    """Judge every job, in order.  In this process (the models' caches and
    compiled kernels are shared), or in a pool of forked processes when the
    estimated work passes :data:`PARALLEL_SECONDS` and ``processes`` allows
    more than one (``None``: one per core)."""
    jobs = list(jobs)
    workers = min(processes or os.cpu_count() or 1, len(jobs))
    import multiprocessing

    fork = "fork" in multiprocessing.get_all_start_methods()
    if workers < 2 or not fork or sum(_cost(j) for j in jobs) < PARALLEL_SECONDS:
        return [_run(j) for j in jobs]
    with multiprocessing.get_context("fork").Pool(workers) as pool:
        return pool.map(_run, jobs, chunksize=max(1, len(jobs) // (4 * workers)))


# --------------------------------------------------------------------------
# Comparing two runs: a baseline, or the layout at a git ref


def snapshot(c: LayoutCheck) -> dict:
    """What a baseline keeps of a layout's check (plain data, JSON)."""
    return {
        "view": c.view,
        "passed": c.passed,
        "requirements": {o.requirement: o.status for o in c.outcomes},
        "observable": list(c.held),
        "tier": dict(c.tier),
        "sigma": {s: v for s, v in c.sigma.items() if v is not None},
        "sigma_basis": c.sigma_basis,
        "sigma_kind": dict(c.sigma_kind),
        "single_points_of_failure": list(c.single_points_of_failure),
    }


@dataclass(frozen=True)
class Change:
    """One difference between a layout's earlier run and this one."""

    kind: str  # lost | gained | worse | better | failing | fixed | spof | new
    text: str
    regression: bool
    where: tuple = ()


def compare(before: dict | None, c: LayoutCheck, tolerance: float = TOLERANCE, all_states: bool = False) -> tuple:
    """The changes from ``before`` (a :func:`snapshot`, or None when the
    layout is new) to ``c``: a state that was observable and is not, a σ worse
    by more than ``tolerance`` (relative), a requirement that passed and
    fails (when nothing above explains it), a new single point of failure,
    and their improvements.  Only the states the requirements name
    (``observable`` and ``max_sigma``) count, unless ``all_states``.

    >>> from observa.layout import layout_from_dict
    >>> lay = layout_from_dict({"sensors": [{"type": "gyroscope"}],
    ...                         "requirements": {"observable": ["w_x", "w_y"]}})
    >>> c = check_layout(lay)
    >>> old = snapshot(c)
    >>> old["observable"] = ["w_x"]  # as if w_y had not been observable
    >>> [(x.kind, x.regression) for x in compare(old, c)]
    [('gained', False)]
    """
    from observa.report.units import shown_value

    if before is None:
        return (Change("new", NEW, False),)
    if before.get("view") != c.view:
        return (Change("new", f"judged in the {c.view} view, before in the {before.get('view')} view", False),)
    req = c.requirements
    named = set(req.observable) | {s for s, _ in req.max_sigma}

    def counted(s):
        return all_states or s in named

    out = []
    stated = ("requirements",) if not c.stated_in else ()
    now, then = set(c.held), before.get("observable", [])
    for s in then:
        if s not in now and counted(s):
            out.append(Change("lost", f"{s} was observable and is not ({_verdict_word(c, s)})", True,
                              stated + ("observable",) if stated and s in req.observable else stated))  # fmt: skip
    lost = {x.text.split()[0] for x in out}
    out += [Change("gained", f"{s} is observable, and was not", False) for s in c.held if s not in then and counted(s)]
    if "sigma_kind" in before:
        same_bound = before["sigma_kind"] == c.sigma_kind
    else:  # a baseline written before the kind was kept: its words
        same_bound = before.get("sigma_basis") == c.sigma_basis
    if same_bound:
        old_sigma = before.get("sigma", {})
    else:
        old_sigma = {}
        if before.get("sigma") and c.sigma:
            out.append(Change("new", f"σ not compared: before, the {before.get('sigma_basis', 'another bound')}", False))
    for s, old in sorted(old_sigma.items()):
        new = c.sigma.get(s)
        if s not in c.sigma or not counted(s):
            continue
        unit = f" {c.shown_units.get(s, '')}".rstrip()
        where = stated + ("max_sigma", s) if stated and s in dict(req.max_sigma) else stated
        was = f"{shown_value(s, old):.3g}"
        if new is None:
            if s not in lost:  # else said once, as lost
                out.append(Change("worse", f"σ {s} had a bound ({was}{unit}) and has none", True, where))
        elif new > old * (1 + tolerance):
            out.append(Change("worse", f"σ {s} worse: {was} -> {shown_value(s, new):.3g}{unit} "
                                       f"(+{100 * (new / old - 1):.0f} %, tolerance {100 * tolerance:g} %)", True,
                              where))  # fmt: skip
        elif new < old * (1 - tolerance):
            out.append(Change("better", f"σ {s} better: {was} -> {shown_value(s, new):.3g}{unit}", False))
    old_spofs = set(before.get("single_points_of_failure", []))
    redundancy = next((o for o in c.outcomes if o.requirement == "redundancy"), None)
    spof_where = {names[0]: f.where for (names, _), f in zip(c.breaking_sets, redundancy.failures if redundancy
                                                               else ()) if len(names) == 1}  # fmt: skip
    for name in c.single_points_of_failure:
        if name not in old_spofs:
            out.append(Change("spof", f"{name} is a new single point of failure", True, spof_where.get(name, ())))
    # a requirement that now fails is a regression of its own only when no change above is its cause
    explained = {"observable": any(x.kind == "lost" for x in out), "redundancy": any(x.kind == "spof" for x in out)}
    explained |= {f"max_sigma.{x.text.split()[1]}": True for x in out if x.kind == "worse"}
    explained |= {f"max_sigma.{s}": True for s in lost}
    statuses = before.get("requirements", {})
    for o in c.outcomes:
        was = statuses.get(o.requirement)
        if was == "passed" and o.status == "failed" and not explained.get(o.requirement):
            out.append(Change("failing", f"{o.requirement} passed and now fails", True, o.where))
        elif was == "failed" and o.status == "passed":
            out.append(Change("fixed", f"{o.requirement} failed and now passes", False, o.where))
    return tuple(out)


def _verdict_word(c: LayoutCheck, s: str) -> str:
    if s not in c.verdicts:
        return "gone with its sensor"
    if c.tier:
        return c.tier[s].replace("_", " ")
    return c.verdicts[s]


def with_changes(c: LayoutCheck, changes: tuple, against: str) -> LayoutCheck:
    """``c`` with one more outcome: ``regression`` against ``against``
    (failed when a change is a regression)."""
    bad = tuple(x for x in changes if x.regression)
    if bad:
        o = Outcome("regression", "failed", f"{len(bad)} regression{'s' if len(bad) > 1 else ''} against {against}",
                    (), tuple(Failure(x.text, x.where) for x in bad))  # fmt: skip
    else:
        o = Outcome("regression", "passed", f"no regression against {against}", ())
    return replace(c, outcomes=c.outcomes + (o,))


@dataclass(frozen=True)
class CheckRun:
    """Every layout of one ``observa check``, judged, and what they were
    compared with."""

    checks: tuple  # LayoutCheck, in the order the layouts were given
    changes: dict = field(default_factory=dict)  # {source: (Change, ...)} against a baseline or a ref
    against: str = ""  # what the changes are against ("baseline.json", "git ref main")
    unchanged: tuple = ()  # sources the comparison skipped: the same text at the ref
    tolerance: float = TOLERANCE
    deleted: tuple = ()  # layouts the ref has and the working tree does not

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    @property
    def failed(self) -> tuple:
        return tuple(c for c in self.checks if not c.passed)
