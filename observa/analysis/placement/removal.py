"""Taking sensors off: what losing each one costs.

Each instrument (a ``[[sensors]]`` table: a DVL with all its beams) is
removed in turn and the rest read by the view's verdicts (in the dynamic
view at the tier ``[requirements]`` asks)
(targets lost: observable with the sensor and not without it), by the
criterion on the targets' information (what the removal costs) and by the
view's σ of the reduced layout (with a duration, the bound over time); a
sensor is removable when its removal loses no target.  The best ``N`` to
drop are taken one at a time, each the cheapest removal that loses no
target from what is left.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from observa.analysis.placement.common import (
    Removal,
    operating_points,
    snapshot,
    whiten,
)
from observa.analysis.placement.criteria import Problem
from observa.analysis.placement.rows import matrix


@dataclass(frozen=True)
class Setting:
    """How one layout is read: the view, the targets, the criterion, the
    seed, and with ``duration`` the motion and rate of the bound over time."""

    view: object
    targets: tuple
    criterion: str
    seed: int = 0
    duration: float | None = None
    motion: str = "excite"
    rate: float | None = None
    #: what a target must reach in the dynamic view (``[requirements].tier``)
    tier: str = "any_motion"

    @property
    def how(self) -> str:
        if not self.view.physical:
            return "emission"
        return "window" if self.view.over_time and self.duration is None else "points"


def without(layout, names):
    """``layout`` without the sensors or instruments (a DVL and its beams) ``names``."""
    return replace(layout, sensors=tuple(s for s in layout.sensors if s.name not in names and s.unit not in names))


def instruments(layout) -> list:
    """``[(name, first sensor)]``: what is removed as a whole, in order."""
    out = {}
    for s in layout.sensors:
        out.setdefault(s.unit, s)
    return list(out.items())


def held(layout, at: Setting) -> set:
    """The states ``layout`` determines in the view, at the tier asked."""
    if at.tier == "smooth_motion" and at.view.over_time:
        report = at.view.analyze(layout, seed=at.seed, compare=False, condition_seconds=0)[0]
        return {s for s, t in report.tier.items() if t in ("any_motion", "smooth_motion")}
    return set(at.view.rank_and_observable(layout, at.seed)[1])


def criterion_of(layout, at: Setting) -> float:
    """The criterion of ``layout``'s own information on the targets."""
    points = operating_points(layout, at.view, at.seed, at.duration, at.motion, at.rate)
    states, _, H, noise = matrix(layout, at.how, points)
    if any(t not in states for t in at.targets):
        return -np.inf
    return Problem.build(states, at.targets, whiten(H, noise), np.zeros((0, 1, len(states))), at.criterion).of([])


def rank_removals(layout, at: Setting, *, drop: int | None = None, progress=None) -> tuple:
    """``(removals, removable names, names to drop)``; removals sorted by
    cost, the cheapest first.  ``progress(fraction)``: called per sensor."""
    targets = at.targets
    full = criterion_of(layout, at)
    seen = held(layout, at)
    units = instruments(layout)
    out = []
    total = len(units) + (drop or 0)
    for i, (name, first) in enumerate(units):
        if progress:
            progress(i / total)
        if len(units) == 1:
            break
        rest = without(layout, {name})
        after = snapshot(rest, at.view, targets, at.seed, at.duration, at.motion, at.rate)
        kept = held(rest, at)
        loses = tuple(t for t in targets if t in seen and t not in kept)
        loss = float("inf") if loses else float(full - criterion_of(rest, at))
        sigma = {t: (None if t in loses else after.sigma[t]) for t in targets}
        out.append(Removal(name, first.type, loses, loss, sigma))
    order = [name for name, _ in units]
    out.sort(key=lambda r: (r.criterion_loss, order.index(r.name)))
    removable = tuple(r.name for r in out if not r.loses)
    dropped: list = []
    current = layout
    for j in range(drop or 0):
        if progress:
            progress((len(units) + j) / total)
        best = None
        left = instruments(current)
        for name, _ in left:
            if len(left) == 1:
                break
            rest = without(current, {name})
            got = held(rest, at)
            if any(t in seen and t not in got for t in targets):
                continue
            value = criterion_of(rest, at)
            if best is None or value > best[0]:
                best = (value, name)
        if best is None:
            break
        dropped.append(best[1])
        current = without(current, {best[1]})
    return tuple(out), removable, tuple(dropped)
