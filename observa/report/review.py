"""``observa report --json``: the review of one layout as data, the page's
only input.

Each part is the ``--json`` of the command that owns it, built by that
command's own builder (:mod:`observa.report`): ``views.V`` is
``observa rank --view V --sigma --json``, ``check`` one layout of
``observa check --json``, ``spare`` ``observa minimum LAYOUT --json``,
``deps`` ``observa deps --json``, ``suggestion`` ``observa suggest --add
TYPE --json``, ``verify`` ``observa verify --json``; ``sigma`` is
``observa sigma --json`` at at most :data:`SIGMA_SAMPLES` of its times
(log-spaced: the page draws it on log axes), and ``verify_series`` the
filter's error and σ per state at at most :data:`VERIFY_SAMPLES` times.
"""

from __future__ import annotations

from observa.numbers import finite

#: Times of the bound over time kept for the page (log-spaced, the last among them), at most.
SIGMA_SAMPLES = 100
#: Times of the filter run kept per state (every k-th sample: evenly spaced), at most.
VERIFY_SAMPLES = 120
#: Numbers the two series may hold together, over all states: past about 40 states each keeps
#: fewer times (at least 20), so that a large layout's page stays near the size of a small one's.
SERIES_BUDGET = 9000


def samples(limit: int, states: int) -> int:
    """Times per state for ``states`` states: ``limit``, fewer past the budget.

    >>> samples(100, 21), samples(100, 300)
    (100, 20)
    """
    return max(20, min(limit, SERIES_BUDGET // (2 * max(states, 1))))


def log_spaced(count: int, limit: int) -> np.ndarray:
    """At most ``limit`` indices of ``count`` samples, log-spaced from the
    second (a log time axis has no t = 0), the last always kept.

    >>> log_spaced(5, 10).tolist(), log_spaced(1000, 4).tolist()
    ([1, 2, 3, 4], [1, 10, 100, 999])
    """
    import numpy as np

    if count <= 2:
        return np.arange(count)
    return np.unique(np.round(np.geomspace(1, count - 1, min(limit, count - 1))).astype(int))


def evenly_spaced(count: int, limit: int) -> np.ndarray:
    """At most ``limit`` of ``count`` indices, every k-th from the first (a
    plot then needs only the first time and the step).

    >>> evenly_spaced(1001, 5).tolist(), evenly_spaced(3, 5).tolist()
    ([0, 201, 402, 603, 804], [0, 1, 2])
    """
    import numpy as np

    return np.arange(0, count, -(-count // limit))


_number = finite


def _part(p) -> dict:
    return {
        "name": p.name,
        "type": p.type,
        "position": list(p.position),
        "placed": p.placed,
        "mounted": p.mounted,
        "table": p.table,
        "axes": [{"axis": a, "direction": list(d)} for a, d in p.axes],
        "world": [{"key": k, "point": list(x)} for k, x in p.world],
    }


def geometry_json(g, added: tuple = ()) -> dict:
    """Where each sensor sits and reads (:mod:`observa.analysis.geometry`)."""
    return {
        "frame": g.frame,
        "extent": g.extent,
        "sensors": [_part(p) for p in g.parts],
        "added": [_part(p) for p in added],
        "box": None if g.box is None else {"min": list(g.box[0]), "max": list(g.box[1])},
        "points": [list(p) for p in g.points],
    }


def sampled_sigma(b) -> dict:
    """``observa sigma --json`` of the bound ``b`` at :func:`log_spaced` times."""
    from dataclasses import replace

    from observa.report import sigma_json

    keep = log_spaced(len(b.times), samples(SIGMA_SAMPLES, len(b.states)))
    return sigma_json(replace(b, times=b.times[keep], sigma=b.sigma[keep]))


def verify_series(v) -> dict:
    """The filter's error and σ per state at :func:`evenly_spaced` times (SI;
    the filter's samples are evenly spaced, so are these)."""
    keep = evenly_spaced(len(v.times), samples(VERIFY_SAMPLES, len(v.checks)))
    states = [c.state for c in v.checks]
    return {
        "times": [float(t) for t in v.times[keep]],
        "error": {s: [_number(e) for e in v.errors[keep, j]] for j, s in enumerate(states)},
        "sigma": {s: [_number(e) for e in v.sigmas[keep, j]] for j, s in enumerate(states)},
    }


def _summary(view, report) -> str:
    """What the view is, with its window's numbers (as ``observa rank`` says it)."""
    window = getattr(report, "window", None)
    return view.summary.format(**window) if window else view.summary


def review_json(r, invocation: str = "", date: str = "", sha256: str = "") -> dict:
    """The review ``r`` (:class:`observa.analysis.review.Review`) as data;
    ``invocation`` (the command line), ``date`` (ISO 8601) and ``sha256``
    (of the layout file) say how the page was made."""
    from observa import __version__
    from observa.analysis.views import VIEWS
    from observa.report import deps_json, minimum_or_spare_json, rank_or_view_json, suggest_json, verify_json
    from observa.report.check import layout_json
    from observa.report.units import state_units

    lay = r.layout
    req = lay.requirements
    return {
        "layout": lay.name or lay.source,
        "source": lay.source,
        "frame": lay.frame,
        "made": {"command": invocation, "date": date, "sha256": sha256, "version": __version__},
        # the units as rank --sigma gives them: its own states', biases in their sensor's unit
        "views": {name: rank_or_view_json(report, state_units(report.states, lay))
                  for name, report in r.views.items()},
        "about": {name: {"summary": _summary(VIEWS[name], report), "assumption": VIEWS[name].assumption}
                  for name, report in r.views.items()},
        "geometry": geometry_json(r.geometry, r.added),
        "requirements": None if req is None else {
            "view": req.view, "observable": list(req.observable), "redundancy": req.redundancy,
            "max_sigma": dict(req.max_sigma), "duration": req.duration, "motion": req.motion},
        "check": None if r.check is None else layout_json(r.check),
        "brought": [{"name": b.name, "type": b.type, "sensors": list(b.sensors),
                     "lost": {v: list(s) for v, s in b.lost.items()}} for b in r.brought],  # fmt: skip
        "spare": None if r.spare is None else minimum_or_spare_json(r.spare),
        "deps": None if r.deps is None else deps_json(r.deps),
        "motion": r.motion,
        "sigma": None if r.bound is None else sampled_sigma(r.bound),
        "verify": None if r.verify is None else verify_json(r.verify, state_units([c.state for c in r.verify.checks], lay)),
        "verify_series": None if r.verify is None else verify_series(r.verify),
        "suggestion": None if r.suggestion is None else suggest_json(r.suggestion),
    }
