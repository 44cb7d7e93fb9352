"""``observa report``: what a design review of one layout looks at, gathered.

Each piece is the answer of the analysis that owns it, unchanged, so that
the report's tables are those commands' answers by construction:

- the verdicts of every view (``observa rank --view V --sigma``, at the
  layout's numbers and the seeded generic operating point);
- the ``[requirements]`` judged (``observa check``), when the layout has
  them;
- what each sensor brings: the states the instant views (emission, local)
  call observable with every sensor and not once that ``[[sensors]]``
  table is gone (a DVL with all its beams), judged at the same operating
  point, as ``check``'s redundancy does;
- the spare sensors of each type (``observa minimum LAYOUT``) and the
  co-dependent columns of the emission matrix (``observa deps``);
- with a duration: the bound over time (``observa sigma``) and a filter
  run on simulated data (``observa verify``), along the same motion;
- with a sensor type: where ``observa suggest --add TYPE`` would put it.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from observa.analysis.geometry import Geometry, geometry_of, part_of
from observa.errors import InputError
from observa.layout import Layout


class ReviewInputError(InputError):
    """An input of :func:`review` that does not make sense; ``about`` says
    which: ``"run"`` (the motion, duration and rate of the simulation) or
    ``"suggest"`` (the sensor type to place)."""

    def __init__(self, message: str, about: str):
        super().__init__(message)
        self.about = about


@dataclass(frozen=True)
class Brought:
    """One ``[[sensors]]`` table and what the layout loses without it."""

    name: str
    type: str
    sensors: tuple  # the layout's sensor names it became (a DVL's beams)
    lost: dict  # {view: (state, ...)}: observable with it, not without


@dataclass(frozen=True)
class Review:
    """Everything ``observa report`` shows of one layout."""

    layout: Layout
    views: dict  # {view name: its rank report, with σ}
    geometry: Geometry
    brought: tuple = ()  # Brought, in the file's order
    check: object = None  # observa.analysis.check.LayoutCheck, with [requirements]
    spare: object = None  # observa.analysis.minimum.SpareReport
    deps: object = None  # observa.analysis.deps.DepsReport
    bound: object = None  # observa.filter.bound.BoundOverTime, with a duration
    verify: object = None  # observa.filter.verify.VerifyReport, with a duration
    suggestion: object = None  # observa.analysis.placement.Suggestion, with a kind
    added: tuple = ()  # geometry.Part of each suggested sensor
    motion: str = "excite"


def default_motion(layout: Layout) -> str:
    """The motion a layout is reviewed along: its ``[requirements].motion``,
    else ``still`` when a sensor holds only at rest (a zero-rate
    pseudo-sensor), else ``excite``.

    >>> from observa.layout import layout_from_dict
    >>> default_motion(layout_from_dict({"sensors": [{"type": "zero_rate"}]}))
    'still'
    """
    from observa.sensors import REGISTRY

    if layout.requirements is not None and layout.requirements.motion:
        return layout.requirements.motion
    return "still" if any(REGISTRY[s.type].needs_rest for s in layout.sensors) else "excite"


def check_run(layout: Layout, motion: str, duration: float, rate: float) -> None:
    """Refuse a simulation that cannot run, before any analysis: an unknown
    motion, fewer than 10 samples, more than a run holds, a sensor that
    holds only at rest on a moving body."""
    from observa.filter.verify import check_size
    from observa.model.physical import PhysicalModel
    from observa.sensors import REGISTRY
    from observa.vocabulary import MOTIONS

    if motion not in MOTIONS:
        raise InputError(f"motion {motion!r}: one of {', '.join(MOTIONS)}")
    if not (np.isfinite(duration) and np.isfinite(rate)) or duration * rate < 10:
        raise InputError(f"{duration:g} s at {rate:g} Hz is {duration * rate:g} samples; a run needs at least 10")
    resting = [s.name for s in layout.sensors if REGISTRY[s.type].needs_rest]
    if motion != "still" and resting:
        raise InputError(f"sensor {resting[0]} holds only at rest (w = 0): review it along the still motion")
    check_size(len(PhysicalModel.of(layout).states), duration, rate)


def brought_by(layout: Layout, reports: dict, seed: int = 0) -> tuple:
    """What each ``[[sensors]]`` table brings in each view of ``reports``
    (``{view name: report}``): the states observable with it and not
    without, the physical views read at the same generic operating point."""
    from observa.analysis.check import instruments
    from observa.analysis.views import VIEWS
    from observa.model.physical import PhysicalModel, random_state

    model = PhysicalModel.of(layout)
    x, index = random_state(model, seed), {s: j for j, s in enumerate(model.states)}
    out = []
    for unit in instruments(layout):
        rest = tuple(s for s in layout.sensors if s.name not in unit.sensors)
        types = tuple(dict.fromkeys(s.type for s in layout.sensors if s.name in unit.sensors))
        lost = {}
        for name, report in reports.items():
            if not rest:
                lost[name] = tuple(report.observable)
                continue
            view, reduced = VIEWS[name], replace(layout, sensors=rest, warnings=())
            at = {}
            if view.physical:
                at["x"] = np.array([x[index[s]] for s in PhysicalModel.of(reduced).states])
            after = set(view.analyze(reduced, seed=seed, compare=False, condition_seconds=0, **at)[0].observable)
            lost[name] = tuple(s for s in report.observable if s not in after)
        out.append(Brought(unit.name, "/".join(types), unit.sensors, lost))
    return tuple(out)


def review(layout: Layout, *, duration: float = 60.0, motion: str | None = None, rate: float | None = None,
           seed: int = 0, suggest: str | None = None, simulate: bool = True) -> Review:  # fmt: skip
    """Gather the review of ``layout``.

    ``duration`` seconds of ``motion`` (default :func:`default_motion`) at
    ``rate`` Hz (default the layout's) for the bound over time and the
    filter run (``0``: neither); ``suggest``: a sensor type to place
    (``observa suggest --add TYPE``, local view).  ``simulate`` false leaves
    out everything but the geometry, the check and the suggestion (a
    picture).  Refuses a run that cannot be made before any analysis.

    A gyroscope reads the rates; one field direction fixes two of the three
    angles, none on its own:

    >>> from observa.layout import layout_from_dict
    >>> lay = layout_from_dict({"sensors": [{"type": "gyroscope", "name": "g"}, {"type": "magnetometer", "name": "m"}]})
    >>> r = review(lay, duration=0)
    >>> r.views["local"].observable
    ('w_x', 'w_y', 'w_z')
    >>> [(b.name, b.lost["local"]) for b in r.brought]
    [('g', ('w_x', 'w_y', 'w_z')), ('m', ())]
    """
    from observa.analysis.views import VIEWS

    motion = motion or default_motion(layout)
    rate = rate or layout.rate
    timed = simulate and duration > 0
    if timed:
        try:
            check_run(layout, motion, duration, rate)
        except InputError as exc:
            raise ReviewInputError(str(exc), "run") from None
    suggestion, added = None, ()
    if suggest is not None:
        from observa.analysis.placement import suggest as place
        from observa.layout import layout_from_dict

        try:
            suggestion = place(layout, VIEWS["local"], add=suggest, seed=seed)
        except InputError as exc:
            raise ReviewInputError(str(exc), "suggest") from None
        if suggestion.added:
            new = layout_from_dict({"frame": layout.frame, "sensors": [a.table() for a in suggestion.added]},
                                   layout.source)  # fmt: skip
            added = tuple(part_of(s) for s in new.sensors)
    check = None
    if layout.requirements is not None:
        from observa.analysis.check import check_layout

        check = check_layout(layout)
    reports, extra = {}, {}
    if simulate:
        from observa.analysis.deps import analyze_deps
        from observa.analysis.minimum import minimum_for_layout

        for name, view in VIEWS.items():
            reports[name] = view.analyze(layout, seed=seed, sigma=True)[0]
        # the window's verdicts cost a tenth of a second per layout: once per sensor would be most of the run
        instant = {name: r for name, r in reports.items() if not VIEWS[name].over_time}
        extra = {"brought": brought_by(layout, instant, seed), "spare": minimum_for_layout(layout),
                 "deps": analyze_deps(layout)}  # fmt: skip
    if timed:
        from observa.filter.bound import bound_over_time
        from observa.filter.verify import verify

        extra["bound"] = bound_over_time(layout, motion, duration, rate, seed)
        extra["verify"] = verify(layout, motion, duration, rate, seed)
    return Review(layout, reports, geometry_of(layout), check=check,
                  suggestion=suggestion, added=added, motion=motion, **extra)  # fmt: skip
