"""Taking sensors off: what losing each one costs.

Each sensor is removed in turn and the rest read by the view's verdicts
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

    @property
    def how(self) -> str:
        if not self.view.physical:
            return "emission"
        return "window" if self.view.over_time and self.duration is None else "points"


def without(layout, names):
    return replace(layout, sensors=tuple(s for s in layout.sensors if s.name not in names))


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
    seen = set(at.view.rank_and_observable(layout, at.seed)[1])
    out = []
    total = len(layout.sensors) + (drop or 0)
    for i, s in enumerate(layout.sensors):
        if progress:
            progress(i / total)
        if len(layout.sensors) == 1:
            break
        rest = without(layout, {s.name})
        after = snapshot(rest, at.view, targets, at.seed, at.duration, at.motion, at.rate)
        loses = tuple(t for t in targets if t in seen and t not in after.observable)
        loss = float("inf") if loses else float(full - criterion_of(rest, at))
        sigma = {t: (None if t in loses else after.sigma[t]) for t in targets}
        out.append(Removal(s.name, s.type, loses, loss, sigma))
    order = [x.name for x in layout.sensors]
    out.sort(key=lambda r: (r.criterion_loss, order.index(r.name)))
    removable = tuple(r.name for r in out if not r.loses)
    dropped: list = []
    current = layout
    for j in range(drop or 0):
        if progress:
            progress((len(layout.sensors) + j) / total)
        best = None
        for s in current.sensors:
            if len(current.sensors) == 1:
                break
            rest = without(current, {s.name})
            got = at.view.rank_and_observable(rest, at.seed)[1]
            if any(t in seen and t not in got for t in targets):
                continue
            value = criterion_of(rest, at)
            if best is None or value > best[0]:
                best = (value, s.name)
        if best is None:
            break
        dropped.append(best[1])
        current = without(current, {best[1]})
    return tuple(out), removable, tuple(dropped)
