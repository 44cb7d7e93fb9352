"""One design's row: its layout built from the spec, analysed, its σ read.

A function of the spec and the design's index alone (the operating point
and the motion are the spec's seeded ones, the same for every design, so
that designs differ only by their sensors): the row is the same on any
worker, in any chunk, in any order.
"""

from __future__ import annotations

import math

from observa.analysis.sweep.spec import SweepSpec
from observa.errors import InputError, LayoutError


def design_layout(spec: SweepSpec, design: int):
    from observa.layout.reading import layout_from_dict

    try:
        return layout_from_dict(spec.table(design), spec.base_source, spec.urdf)
    except LayoutError as exc:  # values that pass alone may clash together
        values = ", ".join(f"{v.column} = {value!r}" for v, value in zip(spec.vary, spec.values(design)))
        raise InputError(f"design {design} ({values}) is not a layout:\n" + "\n".join(exc.problems)) from None


def sigmas(spec: SweepSpec, layout) -> tuple[dict, dict]:
    """``({target: σ or None}, {target: observable})`` of one layout (SI, radians)."""
    if spec.analysis == "sigma":
        from observa.filter.bound import bound_over_time, learnt

        b = bound_over_time(layout, spec.motion, spec.duration, spec.rate or layout.rate, spec.seed)
        out, seen = {}, {}
        for t in spec.targets:
            j = b.states.index(t)
            value = float(b.sigma[-1, j])
            out[t] = value if math.isfinite(value) else None
            seen[t] = out[t] is not None and learnt(value, float(b.prior[j]))
        return out, seen
    from observa.analysis.views import VIEWS

    report, _ = VIEWS[spec.view].analyze(layout, seed=spec.seed, condition_seconds=0, compare=False, sigma=True)
    sigma = report.sigma or {}
    out = {t: (float(sigma[t]) if sigma.get(t) is not None else None) for t in spec.targets}
    return out, {t: t in report.observable for t in spec.targets}


def row(spec: SweepSpec, design: int) -> list:
    """``[design, values..., cost, σ..., observable...]`` (the pareto column
    is the whole sweep's, added when the results are written)."""
    sigma, seen = sigmas(spec, design_layout(spec, design))
    values = [_plain(v) for v in spec.values(design)]
    return ([design, *values, spec.cost(design)] + [sigma[t] for t in spec.targets]
            + [bool(seen[t]) for t in spec.targets])  # fmt: skip


def rows(spec: SweepSpec, designs) -> list:
    """The rows of a chunk of designs (what a worker computes)."""
    return [row(spec, d) for d in designs]


def needs(spec: SweepSpec) -> tuple:
    """What a worker calls before its first chunk: the compiled kernels its designs use, loaded."""
    from functools import partial

    from observa.filter import loop
    from observa.model import kernels

    if spec.analysis == "sigma":
        return (partial(loop.ready, "filter"),)
    return (kernels.ready,) if spec.view != "emission" else ()


def _plain(value):
    return [_plain(v) for v in value] if isinstance(value, tuple) else value
