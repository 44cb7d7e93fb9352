"""Placement: which sensors to add, where, and which to take off.

:func:`suggest` answers in three steps.

1. **Feasibility** (:mod:`.feasibility`): in general position, can ``N``
   sensors of the asked kind make the targets observable in the view?  If
   not, which kinds can, and how many of each (or which pair of kinds, one
   sensor each).
2. **Placement** (:mod:`.candidates`, :mod:`.criteria`, :mod:`.search`):
   candidate points from ``[mounting]``, the criterion on the targets'
   information with every other state a nuisance, greedy selection with
   lazy evaluation, swaps, continuous refinement inside a box, and for
   ``d`` the convex relaxation's upper bound.
3. **Removal** (:mod:`.removal`): what losing each sensor costs.

Default targets: ``[requirements].observable`` when the layout has it;
else the view's states the layout does not determine yet, bias states left
out; with a kind asked for, those of them that kind can determine, and when
it can determine none, the states the layout with the additions determines
(the placement then sharpens them).  For removal alone the default is every
state the layout determines, bias states left out.
"""

from __future__ import annotations

import difflib
import time
from dataclasses import dataclass, field, replace
from math import comb

import numpy as np

from observa.analysis.placement.candidates import DIRECTIONS, grid, rotation_for, sensor_table, usual_options
from observa.analysis.placement.criteria import CRITERIA, Problem
from observa.analysis.placement.feasibility import MAX_COUNT, Reach, buyable, generic_sensors, reach
from observa.analysis.placement.rows import candidate_rows, sensors_of, with_sensors
from observa.analysis.placement.search import exhaustive, greedy, refine, relaxation, swaps
from observa.errors import InputError
from observa.sensors import REGISTRY

#: Names given to added sensors: ``<type>_new<k>``.
NEW_NAME = "{kind}_new{k}"
#: Operating points along the motion the search's information is summed over.
TRACK_POINTS = 10
#: With at most this many sets of candidates, every set is tried: the answer
#: is the best of them and no bound is needed.
EXACT_SETS = 5000


@dataclass(frozen=True)
class Snapshot:
    """Rank and the targets' σ (SI; radians) of one layout."""

    rank: int
    sigma: dict
    observable: tuple


@dataclass(frozen=True)
class Added:
    type: str
    name: str
    position: tuple  # metres, body frame
    rotation: tuple  # degrees, sensor to body
    options: dict = field(default_factory=dict)

    def table(self) -> dict:
        """The ``[[sensors]]`` table of this sensor."""
        return sensor_table(self.type, self.name, self.position, self.rotation, self.options)


@dataclass(frozen=True)
class Removal:
    """What taking one sensor off costs."""

    name: str
    type: str
    loses: tuple  # targets no longer observable
    criterion_loss: float  # criterion before minus after (inf when a target is lost)
    sigma: dict  # the targets' σ without it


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
    """

    layout: str
    view: str
    criterion: str
    targets: tuple
    target_rule: str
    asked: str | None
    count: int | None
    feasible: bool
    reaches: tuple  # Reach per kind tried, registry order
    pairs: tuple  # ((kind a, kind b), ...) one sensor each that reach the targets
    helpful_types: tuple
    added: tuple
    before: Snapshot
    after: Snapshot | None
    criterion_before: float | None
    criterion_after: float | None
    bound_gap: float | None
    relaxed_bound: float | None
    candidates: np.ndarray  # (C, 3) points tried, metres
    rotations_tried: int
    affine: bool | None
    refined: float | None
    removals: tuple
    removable: tuple
    drop: tuple
    box: tuple | None
    seconds: float
    over: str  # what the σ are: "snapshot", "window", "duration"
    units: dict
    bound_method: str | None = None  # "exhaustive" (every set tried), "relaxation" or None
    #: The kinds that reach the targets all need a position and the layout has no [mounting]: none placed.
    needs_mounting: bool = False


def check_targets(targets, states: tuple) -> tuple:
    """Targets that are states of the view; did-you-mean otherwise."""
    out = []
    for t in targets:
        if t not in states:
            hint = difflib.get_close_matches(t, list(states), n=1, cutoff=0.6)
            extra = f"; did you mean {hint[0]!r}?" if hint else f"; states: {' '.join(states)}"
            raise InputError(f"target {t!r}: not a state of this view{extra}")
        if t not in out:
            out.append(t)
    return tuple(out)


def snapshot(layout, view, targets, seed, duration=None, motion="excite", rate=None) -> Snapshot:
    report = view.analyze(layout, seed=seed, compare=False, sigma=duration is None)[0]
    if duration is None:
        sigma = {t: report.sigma.get(t) for t in targets}
    else:
        from observa.filter.bound import bound_over_time

        b = bound_over_time(layout, motion, duration, rate or layout.rate, seed)
        sigma = {t: float(b.sigma[-1, b.states.index(t)]) for t in targets}
    return Snapshot(report.rank, sigma, tuple(t for t in targets if t in report.observable))


def operating_points(layout, view, seed, duration=None, motion="excite", rate=None) -> list:
    """Where the search reads the rows: the view's point, points along its
    window, or points along the motion (none for the emission view)."""
    if not view.physical:
        return []
    from observa.model.physical import PhysicalModel, motion_step, random_state

    model = PhysicalModel.of(layout)
    if duration is not None:
        from observa.filter.simulate import Motion, record

        rec = record(layout, Motion.named(motion, seed), duration, rate or layout.rate, seed)
        picks = np.linspace(0, len(rec.times) - 1, TRACK_POINTS).astype(int)
        return [rec.truth[k] for k in picks]
    x = random_state(model, seed)
    if not view.over_time:
        return [x]
    from observa.analysis.views.physical import WINDOW_DT, WINDOW_STEPS

    points = [x]
    for k in range(1, WINDOW_STEPS):
        x = motion_step(x, WINDOW_DT)[0]
        if k % (WINDOW_STEPS // TRACK_POINTS) == 0:
            points.append(x)
    return points


def suggest(layout, view, *, targets=None, add: str | None = None, count: int | None = None,
            options: dict | None = None, criterion: str = "d", step: float | None = None,
            remove: int | None = None, duration: float | None = None, motion: str = "excite",
            rate: float | None = None, seed: int = 0, progress=None) -> Suggestion:  # fmt: skip
    """What to add (kind, count, where) and what to take off.

    ``view``: an object of :data:`observa.analysis.views.VIEWS`.  ``add``:
    a sensor type, ``count`` how many (``None``: as many as the targets
    need); without ``add`` the cheapest kind (fewest sensors, ties by
    registry order).  ``remove``: ``0`` ranks the sensors, ``N`` also drops
    the best ``N``.  ``duration``: the σ are the bound over time along
    ``motion`` instead of the view's.  ``progress(stage, fraction)``, when
    given, is called as the search goes (``fraction`` from 0 to 1, never
    decreasing; ``stage`` a few words).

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
    if criterion not in CRITERIA:
        raise InputError(f"criterion {criterion!r}: one of {', '.join(CRITERIA)}")
    if add is not None and add not in REGISTRY:
        hint = difflib.get_close_matches(add, list(REGISTRY), n=1, cutoff=0.5)
        extra = f"; did you mean {hint[0]!r}?" if hint else f"; types: {', '.join(REGISTRY)}"
        raise InputError(f"unknown sensor type {add!r}{extra}")
    if count is not None and count < 1:
        raise InputError(f"{count} sensors to add: at least 1")
    if options and options.get("bias"):
        raise InputError("bias = true: suggested parts carry no bias state (each would bring a nuisance of "
                         "its own); set it in the written layout")  # fmt: skip
    states = view.states(layout)
    rule = "given"
    report = view.analyze(layout, seed=seed, compare=False)[0]
    undetermined = tuple(s for s in states if s not in report.observable and not s.startswith("b_"))
    if targets:
        targets = check_targets(targets, states)
    elif layout.requirements is not None and layout.requirements.observable:
        targets, rule = check_targets(layout.requirements.observable, states), "requirements"
    elif add is None and remove is not None:
        targets, rule = tuple(s for s in report.observable if not s.startswith("b_")), "determined"
    else:
        targets, rule = undetermined, "undetermined"
    units = _units(layout, states)
    before = snapshot(layout, view, targets, seed, duration, motion, rate)
    removals, removable, drop = (), (), ()
    if remove is not None:
        from observa.analysis.placement.removal import rank_removals

        tell("what losing each sensor costs", 0.0)
        removals, removable, drop = rank_removals(layout, view, targets, criterion, remove, seed, duration, motion,
                                                  rate, lambda f: tell("what losing each sensor costs", 0.2 * f))  # fmt: skip
        if add is None:
            return _answer(layout, view, criterion, targets, rule, None, None, True, (), (), (), (), before,
                           None, None, None, None, None, np.zeros((0, 3)), 0, None, None, removals, removable,
                           drop, started, duration, units)  # fmt: skip
    if add is None and targets and all(s in report.observable for s in targets):
        # nothing to reach: --add TYPE places more to sharpen them
        return _answer(layout, view, criterion, targets, "determined", None, None, True, (), (), (), (), before,
                       None, None, None, None, None, np.zeros((0, 3)), 0, None, None, removals, removable, drop,
                       started, duration, units)  # fmt: skip
    kinds = (add,) if add else buyable()

    def reaches_of(kinds, opts, lo, hi) -> tuple:
        out = []
        for i, k in enumerate(kinds):
            tell(f"what {k} sensors reach", lo + (hi - lo) * i / max(1, len(kinds)))
            out.append(reach(layout, view, k, targets, opts if k == add else None, seed))
        return tuple(out)

    reaches = reaches_of(kinds, options, 0.2, 0.3 if add else 0.5)
    if add and rule == "undetermined":
        reachable = tuple(t for t in targets if reaches[0].per_target[t] is not None)
        if reachable:
            targets = reachable
        else:  # nothing new: sharpen what the layout with the additions determines
            n = count or 1
            lay = with_sensors(layout, generic_sensors(layout, add, n, options, seed))
            got = view.analyze(lay, seed=seed, compare=False)[0].observable
            targets, rule = tuple(s for s in got if not s.startswith("b_") and s in states), "sharpen"
            count = n
        before = snapshot(layout, view, targets, seed, duration, motion, rate)
        reaches = reaches_of((add,), options, 0.3, 0.35)
    if not targets:
        raise InputError("no targets: the layout determines every state of this view; name some with a target")
    asked = reaches[0] if add else None
    if add:
        others = reaches_of(tuple(k for k in buyable() if k != add), None, 0.35, 0.5)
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
    after = crit_before = crit_after = gap = bound = method = None
    added, cands_xyz, rotations_tried, affine, refined = (), np.zeros((0, 3)), 0, None, None
    # without a [mounting], a kind that needs no position is placed first;
    # when every kind that helps needs one, the answer is which kinds, unplaced
    placeable = [r for r in helpful if layout.mounting is not None or not REGISTRY[r.kind].position_required]
    unplaced = feasible and not add and not placeable
    if feasible and not unplaced:
        first = placeable[0] if not add else None
        kind = add or first.kind
        n = count or (asked.count if add else first.count)
        placed = _place(layout, view, kind, n, options if add else None, targets, criterion, step, seed,
                        duration, motion, rate, tell)  # fmt: skip
        added, crit_before, crit_after, gap, bound, cands_xyz, rotations_tried, affine, refined, method = placed
        tell("the layout with them", 0.95)
        after = snapshot(with_sensors(layout, sensors_of(layout, [a.table() for a in added])), view, targets,
                         seed, duration, motion, rate)  # fmt: skip
        count = n
    tell("done", 1.0)
    answer = _answer(layout, view, criterion, targets, rule, add, count, feasible, all_reaches, pairs,
                     tuple(r.kind for r in helpful), added, before, after, crit_before, crit_after, gap, bound,
                     cands_xyz, rotations_tried, affine, refined, removals, removable, drop, started, duration,
                     units)  # fmt: skip
    return replace(answer, bound_method=method, needs_mounting=unplaced)


def _answer(layout, view, criterion, targets, rule, add, count, feasible, reaches, pairs, helpful, added, before,
            after, crit_before, crit_after, gap, bound, cands, rotations, affine, refined, removals, removable,
            drop, started, duration, units) -> Suggestion:  # fmt: skip
    m = layout.mounting
    over = "duration" if duration is not None else ("window" if view.over_time else "snapshot")
    return Suggestion(layout.name or layout.source, view.name, criterion, tuple(targets), rule, add, count,
                      feasible, tuple(reaches), tuple(pairs), tuple(helpful), tuple(added), before, after,
                      crit_before, crit_after, gap, bound, cands, rotations, affine, refined, tuple(removals),
                      tuple(removable), tuple(drop), m.box if m is not None else None,
                      time.perf_counter() - started, over, units)  # fmt: skip


def _units(layout, states) -> dict:
    from observa.report.units import state_units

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
        tables = [{**_table_of(s), "name": f"suggest_pair{j}"} for j, s in enumerate(
            generic_sensors(layout, a, na, None, seed) + generic_sensors(layout, b, nb, None, seed + 1))]
        got = view.analyze(with_sensors(layout, sensors_of(layout, tables)), seed=seed, compare=False)[0].observable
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


def _plain(value):
    """A sensor option as the reader takes it (lists, not tuples)."""
    return [_plain(v) for v in value] if isinstance(value, (list, tuple)) else value


def _table_of(sensor) -> dict:
    table = {"type": sensor.type, **{k: _plain(v) for k, v in sensor.options}}
    if REGISTRY[sensor.type].position_required:
        table["position"] = list(sensor.position)
    if any(k.name == "rotation" for k in REGISTRY[sensor.type].keys):
        table["rotation"] = list(sensor.rotation)
    if REGISTRY[sensor.type].selectable_axes:
        table["axes"] = list(sensor.axes)
    return table


def _place(layout, view, kind, n, options, targets, criterion, step, seed, duration, motion, rate, tell):
    k = REGISTRY[kind]
    rng = np.random.default_rng([seed, 7])
    opts = usual_options(kind, rng) | dict(options or {})
    if k.position_required:
        m = layout.mounting
        if m is None:
            raise InputError(f"{layout.source}: [mounting]: placing a {kind} needs a box or points to put it at, "
                             "e.g. [mounting] box = { min = [-0.5, -0.3, -0.2], max = [0.5, 0.3, 0.2] }")
        points = grid(m.box, step) if m.box is not None else np.array(m.points, float)
    else:
        points = np.zeros((1, 3))
    axes = opts.get("axes")
    partial = k.selectable_axes and axes is not None and len(axes) < len(k.rows)
    takes_rotation = any(key.name == "rotation" for key in k.keys)
    directions = [rotation_for(d) for d in DIRECTIONS] if partial and takes_rotation else [(0.0, 0.0, 0.0)]
    positions = np.repeat(points, len(directions), axis=0)
    rotations = tuple(directions[i % len(directions)] for i in range(len(positions)))
    tell(f"the rows of {len(positions):,} candidates", 0.6)
    pts = operating_points(layout, view, seed, duration, motion, rate)
    states, base, _, cands = candidate_rows(layout, kind, opts, positions, rotations, view.physical, pts, rng)
    problem = Problem.build(states, targets, base, cands.rows, criterion)
    repeat = not k.position_required
    tell("greedy choice and swaps", 0.7)
    chosen = swaps(problem, greedy(problem, n, repeat), repeat)
    if criterion != "d":
        # while a target is still unseen every variance is the prior's, so the
        # a and e greedy steps cannot tell candidates apart: swaps also start
        # from the d choice, and the better end is kept
        d_start = greedy(replace(problem, criterion="d"), n, repeat)
        other = swaps(problem, d_start, repeat)
        if problem.of(other) > problem.of(chosen):
            chosen = other
    exact = not repeat and comb(len(cands), n) <= EXACT_SETS
    if exact:
        tell(f"every one of {comb(len(cands), n):,} sets", 0.75)
        best, best_value = exhaustive(problem, n)
        if best_value > problem.of(chosen):
            chosen = list(best)
    value = picked = problem.of(chosen)
    chosen_pos = positions[chosen]
    refined = False
    if cands.affine and layout.mounting is not None and layout.mounting.box is not None:
        keep = [states.index(s) for s in problem.states]
        rows_at = lambda p, r: cands.rows_at(p, r)[:, keep] / problem.scale  # noqa: E731
        rots = [rotations[i] for i in chosen]
        tell("refinement inside the box", 0.8)
        new_pos, new_value = _refine(problem, chosen_pos, rots, rows_at, layout.mounting.box)
        if new_value > value:
            chosen_pos, value, refined = new_pos, new_value, True
    gap = bound = method = None
    if exact:
        bound, method = picked, "exhaustive"
        gap = 1.0 if criterion == "d" else None
    elif criterion == "d":
        # the relaxation bounds sets of these candidates: the gap is the
        # candidates' choice against it, before the refinement moves them
        tell("the relaxation's bound", 0.9)
        relaxed = relaxation(problem, n, upper=float(n) if repeat else 1.0, start=chosen)
        bound, method = relaxed.bound, "relaxation"
        gap = float(np.exp(min(0.0, picked - bound) / len(targets))) if np.isfinite(picked) else 0.0
    base_value = problem.of([])
    taken = {s.name for s in layout.sensors}
    added, j = [], 1
    for i, p in zip(chosen, chosen_pos):
        while NEW_NAME.format(kind=kind, k=j) in taken:
            j += 1
        name = NEW_NAME.format(kind=kind, k=j)
        taken.add(name)
        pos = tuple(float(np.round(v, 6)) for v in p) if k.position_required else (0.0, 0.0, 0.0)
        added.append(Added(kind, name, pos, tuple(rotations[i]), dict(opts)))
    return (tuple(added), base_value, value, gap, bound, points, len(directions), cands.affine,
            value - picked if refined else None, method)


def _refine(problem, positions, rotations, rows_at, box):
    """The continuous refinement, each sensor's mounting rotation held."""

    def information(P):
        F = problem.base.copy()
        for p, r in zip(P, rotations):
            G = rows_at(p, r)
            F += G.T @ G
        return F

    return refine(problem, positions, information, box)


__all__ = ["CRITERIA", "MAX_COUNT", "Added", "Reach", "Removal", "Snapshot", "Suggestion", "check_targets",
           "suggest"]
