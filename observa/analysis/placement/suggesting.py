"""``suggest``: what to add (kind, count, where) and what to take off,
in the three steps the package's docstring lists."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from observa.analysis.placement.candidates import article
from observa.analysis.placement.common import PlacementInputError, Snapshot, operating_points, snapshot
from observa.analysis.placement.criteria import CRITERIA
from observa.analysis.placement.feasibility import buyable, generic_sensors, reach
from observa.analysis.placement.placing import candidates_of, place
from observa.analysis.placement.removal import Setting, rank_removals, without
from observa.analysis.placement.rows import matrix, sensors_of, table_of, with_sensors
from observa.errors import InputError
from observa.sensors import REGISTRY
from observa.vocabulary import did_you_mean

#: Keys of an added sensor the search sets itself (an option may not override them).
OWN_KEYS = ("type", "name", "position", "rotation")
#: An angle σ after the additions above this (radians; 10°) is flagged as of little use.
USELESS_ANGLE = np.radians(10.0)


@dataclass(frozen=True)
class Suggestion:
    """The answer of :func:`suggest`.

    ``bound_gap`` is the n-th root (n the number of targets) of the ratio of
    the chosen candidates' ``det S`` to the relaxation's upper bound: they
    reach at least this fraction of the best set of the candidates, in
    Joshi and Boyd's measure; 1 when every set was tried (``bound_method``
    ``"exhaustive"``, at most :data:`EXACT_SETS` sets).  ``refined``: what the continuous refinement
    inside the box then gained (the criterion's units; ``None``: not run or
    no gain); the bound says nothing about points off the candidates.
    ``reason``: why the placement does not reach the targets though the
    kind does in general position (``feasible`` is then false).
    ``warnings``: sentences about the answer's limits.
    """

    layout: str
    view: str
    criterion: str
    targets: tuple
    target_rule: str
    asked: str | None
    count: int | None
    feasible: bool
    before: Snapshot
    over: str  # what the σ are: "snapshot", "window", "duration"
    units: dict
    seconds: float = 0.0
    reaches: tuple = ()  # Reach per kind tried, registry order
    pairs: tuple = ()  # ((kind a, count a, kind b, count b), ...) that reach the targets together
    helpful_types: tuple = ()
    added: tuple = ()
    after: Snapshot | None = None
    criterion_before: float | None = None
    criterion_after: float | None = None
    bound_gap: float | None = None
    candidates: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # (C, 3) points tried, metres
    rotations_tried: int = 0
    candidate_count: int = 0  # placements tried (points × directions, option sets), finite rows only
    affine: bool | None = None
    refined: float | None = None
    removals: tuple = ()
    removable: tuple = ()
    drop: tuple = ()
    box: tuple | None = None
    bound_method: str | None = None  # "exhaustive" (every set tried), "relaxation" or None
    #: The kinds that reach the targets all need a position and the layout has no [mounting]: none placed.
    needs_mounting: bool = False
    reason: str | None = None
    warnings: tuple = ()
    #: With a duration the search reads the Jacobians along the motion (a
    #: proxy); the σ are the bound over time.
    proxy: bool = False



def check_targets(targets, states: tuple) -> tuple:
    """Targets that are states of the view; did-you-mean otherwise."""
    out = []
    for t in targets:
        if t not in states:
            from observa.model.physical import FEATURES, KINEMATIC

            extra = did_you_mean(t, states)
            if t in KINEMATIC and t not in FEATURES:
                extra = "; it is a state of the local and dynamic views"
            elif t in FEATURES and t not in KINEMATIC:
                extra = "; it is a state of the emission view"
            raise PlacementInputError(f"target {t!r}: not a state of this view{extra}", "targets")
        if t not in out:
            out.append(t)
    return tuple(out)


def required_targets(layout, view, states: tuple) -> tuple:
    """``[requirements].observable`` as targets; every state that is not one
    of the view's, all at once, with the file and key (as ``observa check``
    says them)."""
    from observa.analysis.check.names import near_state

    wanted = layout.requirements.observable
    bad = [t for t in wanted if t not in states]
    if bad:
        raise InputError("\n".join(f"{layout.source}: requirements.observable: {t!r} is not a state of the {view.name} "
                                   f"view{near_state(t, states)}" for t in bad))  # fmt: skip
    return tuple(dict.fromkeys(wanted))


def _check_inputs(layout, view, add, count, options, criterion, duration) -> None:
    if criterion not in CRITERIA:
        raise InputError(f"criterion {criterion!r}: one of {', '.join(CRITERIA)}")
    if add is not None and add not in REGISTRY:
        raise PlacementInputError(f"unknown sensor type {add!r}{did_you_mean(add, REGISTRY, 0.5)}", "kind")
    if add is not None and add not in buyable():
        raise PlacementInputError(f"{add}: an assertion, not a part one can add", "kind")
    if count is not None and count < 1:
        raise PlacementInputError(f"{count} sensors to add: at least 1", "kind")
    own = sorted(set(options or {}) & set(OWN_KEYS))
    if own:
        raise PlacementInputError(f"{', '.join(own)}: set by the search for each added sensor, not an option",
                                  "options")  # fmt: skip
    if options and options.get("bias"):
        raise PlacementInputError("bias = true: suggested parts carry no bias state (each would bring a nuisance "
                                  "of its own); set it in the written layout", "options")  # fmt: skip
    if duration is not None and not view.physical:
        raise PlacementInputError("a bound over time follows the physical model: not in the emission view; "
                                  "judge it in the local or dynamic view", "duration")  # fmt: skip
    if duration is not None and not (np.isfinite(duration) and duration > 0):
        raise PlacementInputError(f"duration {duration}: a positive number of seconds", "duration")
    if add is not None and not view.physical and not REGISTRY[add].linear:
        raise PlacementInputError(f"{article(add)} sensor is not polynomial in the emission view's feature states; "
                                  "judge it in the local view", "kind")  # fmt: skip


def suggest(layout, view, *, targets=None, add: str | None = None, count: int | None = None,
            options: dict | None = None, criterion: str = "d", step: float | None = None,
            remove: int | None = None, duration: float | None = None, motion: str = "excite",
            rate: float | None = None, seed: int = 0, progress=None) -> Suggestion:  # fmt: skip
    """What to add (kind, count, where) and what to take off.

    ``view``: an object of :data:`observa.analysis.views.VIEWS`.  ``add``:
    a sensor type, ``count`` how many (``None``: as many as the targets
    need); without ``add`` the cheapest kind (fewest sensors, ties by
    registry order).  ``remove``: ``0`` ranks the sensors, ``N`` also drops
    the best ``N``; the sensors to drop are chosen first, on the layout as
    it is, and the additions are placed on the layout without them.
    ``duration``: the σ are the bound over time along ``motion`` instead of
    the view's.  ``progress(stage, fraction)``, when given, is called as
    the search goes (``fraction`` from 0 to 1, never decreasing; ``stage``
    a few words).

    >>> from observa.layout import layout_from_dict
    >>> from observa.analysis.views import VIEWS
    >>> depths = [{"type": "depth", "position": p} for p in ([0.5, 0.1, -0.1], [-0.5, 0.15, 0], [0.1, -0.2, 0.1])]
    >>> lay = layout_from_dict({"sensors": [{"type": "gyroscope"}, *depths]})
    >>> s = suggest(lay, VIEWS["local"], targets=("yaw",))
    >>> s.feasible, s.added[0].type
    (True, 'magnetometer')
    """
    started = time.perf_counter()
    tell = progress or (lambda stage, fraction: None)
    _check_inputs(layout, view, add, count, options, criterion, duration)
    states = view.states(layout)
    rule = "given"
    report = view.analyze(layout, seed=seed, compare=False, condition_seconds=0)[0]
    undetermined = tuple(s for s in states if s not in report.observable and not s.startswith("b_"))
    if targets:
        targets = check_targets(targets, states)
    elif layout.requirements is not None and layout.requirements.observable:
        targets, rule = required_targets(layout, view, states), "requirements"
    elif add is None and remove is not None:
        targets, rule = tuple(s for s in report.observable if not s.startswith("b_")), "determined"
        if not targets:
            raise PlacementInputError("this layout determines no state in this view, so no sensor can be "
                                      "removed without loss and none is worth keeping for it: name the "
                                      "states that matter as targets", "remove")  # fmt: skip
    else:
        targets, rule = undetermined, "undetermined"
    m = layout.mounting
    common = {"layout": layout.name or layout.source, "view": view.name, "criterion": criterion,
              "over": "duration" if duration is not None else ("window" if view.over_time else "snapshot"),
              "units": _units(layout, states), "box": m.box if m is not None else None,
              "proxy": duration is not None}  # fmt: skip
    kinds = (add,) if add else buyable(view.physical)

    def reaches_of(kinds, opts, lo, hi) -> tuple:
        out = []
        for i, k in enumerate(kinds):
            tell(f"what {k} sensors reach", lo + (hi - lo) * i / max(1, len(kinds)))
            out.append(reach(layout, view, k, targets, opts if k == add else None, seed))
        return tuple(out)

    nothing_to_reach = add is None and targets and all(s in report.observable for s in targets)
    reaches = ()
    if add and rule == "undetermined":
        reaches = reaches_of(kinds, options, 0.0, 0.1)
        reachable = tuple(t for t in targets if reaches[0].per_target[t] is not None)
        if reachable:
            targets = reachable
        else:  # nothing new: sharpen what the layout with the additions determines and they read
            n = count or 1
            targets, rule = _sharpened(layout, view, add, n, options, seed, duration, motion, rate), "sharpen"
            count = n
            if not targets:
                before = snapshot(layout, view, (), seed, duration, motion, rate)
                return Suggestion(**common, targets=(), target_rule=rule, asked=add, count=count, feasible=False,
                                  before=before, reason=f"{article(add)}'s readings touch no state this "
                                  "layout determines or could determine with it: it cannot help",
                                  seconds=time.perf_counter() - started)  # fmt: skip
    if not targets:
        raise PlacementInputError("no targets: the layout determines every state of this view; name some states "
                                  "to sharpen", "targets")  # fmt: skip
    # [requirements] whole: a dynamic tier is what a removal must keep, as observa check judges it
    tier = layout.requirements.tier if layout.requirements is not None and view.over_time else "any_motion"
    setting = Setting(view, targets, criterion, seed, duration, motion, rate, tier)
    if add and (layout.mounting is not None or not REGISTRY[add].position_required):
        candidates_of(layout, setting, add, count or 1, options, step)  # a grid too fine is said before the search
    removals, removable, drop = (), (), ()
    if remove is not None:
        tell("what losing each sensor costs", 0.1)
        removals, removable, drop = rank_removals(layout, setting, drop=remove,
                                                  progress=lambda f: tell("what losing each sensor costs",
                                                                          0.1 + 0.1 * f))  # fmt: skip
    before = snapshot(layout, view, targets, seed, duration, motion, rate)
    warnings = _bias_warnings(layout, view, duration, removable) if remove is not None else ()
    if add is None and (remove is not None or nothing_to_reach):
        after = None
        if drop:
            after = snapshot(without(layout, set(drop)), view, targets, seed, duration, motion, rate)
        return Suggestion(**common, targets=targets, target_rule="determined" if nothing_to_reach else rule,
                          asked=None, count=None, feasible=True, before=before, after=after, removals=removals,
                          removable=removable, drop=drop, warnings=warnings,
                          seconds=time.perf_counter() - started)  # fmt: skip
    base = without(layout, set(drop)) if drop else layout
    reaches = reaches_of(kinds, options, 0.2, 0.3 if add else 0.5)
    asked = reaches[0] if add else None
    if add:
        others = reaches_of(tuple(k for k in buyable(view.physical) if k != add), None, 0.35, 0.5)
        feasible = asked.count is not None and (count is None or count >= asked.count)
        all_reaches = reaches + others
    else:
        all_reaches = reaches
        feasible = any(r.count is not None for r in reaches)
    helpful = sorted((r for r in all_reaches if r.count is not None and r.kind != add),
                     key=lambda r: (r.count, list(REGISTRY).index(r.kind)))  # fmt: skip
    pairs = ()
    if not feasible or (add is None and not helpful):
        tell("pairs of kinds", 0.5)
        pairs = _pairs(layout, view, targets, all_reaches, seed)
    # without a [mounting], a kind that needs no position is placed first;
    # when every kind that helps needs one, the answer is which kinds, unplaced
    placeable = [r for r in helpful if layout.mounting is not None or not REGISTRY[r.kind].position_required]
    unplaced = feasible and not add and not placeable
    answer = dict(common, targets=targets, target_rule=rule, asked=add, feasible=feasible, before=before,
                  reaches=tuple(all_reaches), pairs=tuple(pairs), helpful_types=tuple(r.kind for r in helpful),
                  removals=removals, removable=removable, drop=drop, needs_mounting=unplaced)  # fmt: skip
    if not feasible or unplaced:
        tell("done", 1.0)
        return Suggestion(**answer, count=count, warnings=warnings, seconds=time.perf_counter() - started)
    first = placeable[0] if not add else None
    kind = add or first.kind
    n = count or (asked.count if add else first.count)
    placed = place(base, setting, kind, n, options if add else None, step, tell)
    tell("the layout with them", 0.95)
    after = snapshot(with_sensors(base, sensors_of(base, [a.table() for a in placed.added])), view, targets,
                     seed, duration, motion, rate)  # fmt: skip
    reason, short = None, ()
    missed = [t for t in targets if t not in after.observable]
    if len(placed.added) < n:
        short = (f"only {len(placed.added)} of the {n} sensors could be placed: there are only "
                 f"{placed.candidate_count} candidates; give more points or a finer step")  # fmt: skip
        short = (short,)
    if missed:
        plural = "s" if n > 1 else ""
        reason = (f"no set of the candidates makes {', '.join(missed)} observable though {n} such sensor{plural} "
                  "in general position would: the candidate points or directions are too few or lie in a "
                  "plane; give more of them")  # fmt: skip
    warnings += short + _useless(targets, after) + ((reason,) if reason else ())
    tell("done", 1.0)
    return Suggestion(**{**answer, "feasible": reason is None}, count=len(placed.added), added=placed.added,
                      after=after,
                      criterion_before=placed.criterion_before, criterion_after=placed.criterion_after,
                      bound_gap=placed.bound_gap if reason is None else None, candidates=placed.points,
                      rotations_tried=placed.directions, candidate_count=placed.candidate_count,
                      affine=placed.affine, refined=placed.refined,
                      bound_method=placed.bound_method if reason is None else None, reason=reason,
                      warnings=warnings, seconds=time.perf_counter() - started)  # fmt: skip


def _sharpened(layout, view, kind, n, options, seed, duration, motion, rate) -> tuple:
    """The states the layout with ``n`` generic sensors of ``kind`` determines
    that their readings touch (bias states left out)."""
    added = generic_sensors(layout, kind, n, options, seed)
    lay = with_sensors(layout, added)
    got = view.rank_and_observable(lay, seed)[1]
    # what a reading touches at one point (over a window the motion spreads it to every state)
    points = operating_points(lay, view, seed)
    states, names, H, _ = matrix(lay, "points" if view.physical else "emission", points)
    mine = {a.name for a in added}
    rows = H[[i for i, m in enumerate(names) if m.split(".", 1)[0] in mine]]
    touched = {s for j, s in enumerate(states) if np.any(rows[:, j] != 0)}
    return tuple(s for s in got if not s.startswith("b_") and s in touched)


def _bias_warnings(layout, view, duration, removable) -> tuple:
    """A biased sensor whose one set of readings its own bias states absorb
    looks removable in a snapshot; over time it is not."""
    if view.over_time or duration is not None:
        return ()
    biased = [s.name for s in layout.sensors if s.bias and s.name in removable]
    if not biased:
        return ()
    text = (f"{', '.join(biased)}: in one set of readings its own bias states absorb what it reads, so it looks "
            "removable; over time (the dynamic view) the bias is learnt and it may not be")  # fmt: skip
    return (text,)


def _useless(targets, after) -> tuple:
    from observa.model.units import ANGLES

    bad = [t for t in targets if t in ANGLES and after.sigma.get(t) is not None and after.sigma[t] > USELESS_ANGLE]
    if not bad:
        return ()
    return (f"{', '.join(bad)}: σ after above 10°, observable in name only: the readings hardly pin it down",)


def _units(layout, states) -> dict:
    from observa.model.units import state_units

    return state_units(states, layout)


def _pairs(layout, view, targets, reaches, seed) -> tuple:
    """``((kind a, count a, kind b, count b), ...)``: two kinds together that
    reach every target where neither does alone; each tried at the count
    past which it stops raising the rank, then each count lowered while the
    pair still reaches the targets."""
    sat = {r.kind: r.saturated for r in reaches if r.count is None}
    kinds = [k for k in buyable() if k in sat]
    out = []

    def reaches_all(a, na, b, nb) -> bool:
        tables = [{**table_of(s), "name": f"suggest_pair{j}"} for j, s in enumerate(
            generic_sensors(layout, a, na, None, seed) + generic_sensors(layout, b, nb, None, seed + 1))]
        both = with_sensors(layout, sensors_of(layout, tables))
        got = view.rank_and_observable(both, seed)[1]
        return all(t in got for t in targets)

    for i, a in enumerate(kinds):
        for b in kinds[i + 1 :]:
            na, nb = sat[a], sat[b]
            if not reaches_all(a, na, b, nb):
                continue
            while na > 1 and reaches_all(a, na - 1, b, nb):
                na -= 1
            while nb > 1 and reaches_all(a, na, b, nb - 1):
                nb -= 1
            out.append((a, na, b, nb))
    return tuple(sorted(out, key=lambda p: p[1] + p[3]))
