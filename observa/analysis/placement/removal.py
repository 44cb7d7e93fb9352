"""Taking sensors off: what losing each one costs.

Each sensor is removed in turn and the rest read by the view's verdicts
(targets lost) and by the criterion on the targets' information (what the
removal costs); a sensor is removable when its removal loses no target.
The best ``N`` to drop are taken one at a time, each the cheapest removal
that loses no target from what is left.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from observa.analysis.placement.criteria import Problem


def _without(layout, names):
    return replace(layout, sensors=tuple(s for s in layout.sensors if s.name not in names))


def _cost(layout, view, targets, criterion, seed, where):
    """``(criterion, {target: σ})`` of ``layout``; ``where``: (duration, motion, rate)."""
    from observa.analysis.placement import operating_points
    from observa.analysis.placement.rows import matrix

    points = operating_points(layout, view, seed, *where)

    states, _, H, noise = matrix(layout, view.physical, points)
    W = H / np.where(noise > 0, noise, 1e-3 * noise[noise > 0].min(initial=1.0))[:, None]
    present = [t for t in targets if t in states]
    if len(present) < len(targets):
        return -np.inf, {t: None for t in targets}
    problem = Problem.build(states, targets, W, np.zeros((0, 1, len(states))), criterion)
    F = problem.base
    var = problem.variances(F)
    return problem.of([]), {t: float(np.sqrt(max(v, 0.0))) for t, v in zip(targets, var)}


def rank_removals(layout, view, targets, criterion, drop, seed, duration=None, motion="excite", rate=None,
                  progress=None):  # fmt: skip
    """``(removals, removable names, names to drop)``; removals sorted by
    cost, the cheapest first.  ``progress(fraction)``: called per sensor."""
    from observa.analysis.placement import Removal

    points = (duration, motion, rate)
    full, _ = _cost(layout, view, targets, criterion, seed, points)
    out = []
    for i, s in enumerate(layout.sensors):
        if progress:
            progress(i / (len(layout.sensors) + (drop or 0)))
        if len(layout.sensors) == 1:
            break
        rest = _without(layout, {s.name})
        got = view.analyze(rest, seed=seed, compare=False)[0].observable
        loses = tuple(t for t in targets if t not in got)
        value, sigma = _cost(rest, view, targets, criterion, seed, points)
        loss = float("inf") if loses else float(full - value)
        out.append(Removal(s.name, s.type, loses, loss, {t: (None if t in loses else sigma[t]) for t in targets}))
    out.sort(key=lambda r: (r.criterion_loss, [x.name for x in layout.sensors].index(r.name)))
    removable = tuple(r.name for r in out if not r.loses)
    dropped: list = []
    current = layout
    for j in range(drop or 0):
        if progress:
            progress((len(layout.sensors) + j) / (len(layout.sensors) + drop))
        best = None
        for s in current.sensors:
            if len(current.sensors) == 1:
                break
            rest = _without(current, {s.name})
            got = view.analyze(rest, seed=seed, compare=False)[0].observable
            if any(t not in got for t in targets):
                continue
            value, _ = _cost(rest, view, targets, criterion, seed, points)
            if best is None or value > best[0]:
                best = (value, s.name)
        if best is None:
            break
        dropped.append(best[1])
        current = _without(current, {best[1]})
    return tuple(out), removable, tuple(dropped)
