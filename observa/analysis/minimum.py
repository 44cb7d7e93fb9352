"""``observa minimum``: how many sensors of a kind, and placed how.

For a sensor type, generic sensors of that type are added one at a time;
the generic rank and the state count are recorded until the deficiency
(states minus rank) stops changing.  In general position each added sensor
contributes no more than the one before it (the span it is measured against
only grows), so the first step that changes nothing is the last that could.
The minimum is the first count that reaches the final deficiency; the
residual directions are what no number of this sensor resolves; the
condition is the weakest placement that still reaches the generic rank,
found by evaluating the rank on sensors forced onto a plane, a line, one
point, or one mounting direction.

For a layout, each type is thinned greedily: a sensor is spare when
removing it (keeping the others) leaves the generic deficiency unchanged.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from observa.analysis.verdicts import coefficients
from observa.analysis.views import View, as_view
from observa.layout import Layout, layout_from_dict
from observa.seeds import SEED
from observa.sensors import REGISTRY

MAX_COUNT = 12


@dataclass(frozen=True)
class MinimumReport:
    sensor: str
    centripetal: str
    options: dict
    counts: tuple  # ({"n", "rank", "states"}, ...)
    minimum: int
    max_rank: int
    residual: tuple  # ({state: coefficient}, ...) unresolved at any count
    residual_states: tuple  # states those directions involve
    condition: str
    view: str = "emission"


def type_layout(kind: str, n: int, options: dict, centripetal: str, source: str = "the sensor keys") -> Layout:
    """``n`` generic sensors of one type with the given layout keys (not
    ``type`` or ``name``: the analysis sets those)."""
    from observa.errors import InputError

    fixed = sorted(set(options) & {"type", "name"})
    if fixed:
        raise InputError(f"{', '.join(fixed)}: set by the analysis for each sensor, not a key to give")
    sensors = []
    for i in range(1, n + 1):
        table = {"type": kind, "name": f"{kind}{i}", **options}
        if REGISTRY[kind].position_required:
            table["position"] = "generic"
        sensors.append(table)
    return layout_from_dict({"model": {"centripetal": centripetal}, "sensors": sensors}, source)


def minimum_for_type(kind: str, options: dict, centripetal: str = "full", max_count: int = MAX_COUNT,
                     view: View | str | None = None) -> MinimumReport:  # fmt: skip
    """Rank and state counts for 1, 2, ... generic sensors of ``kind``.

    The sensors get seeded random positions and mountings (unless
    ``options`` fix them).  In the emission view the rank is exact in
    general position and the placement condition is derived; the physical
    views read the rank numerically at a generic operating point.

    >>> r = minimum_for_type("depth", {})
    >>> r.minimum, r.max_rank, r.condition
    (4, 4, 'non-coplanar positions')
    """
    view = as_view(view)
    counts, trials = [], []
    for n in range(1, max_count + 1):
        lay = _generic_mountings(type_layout(kind, n, options, centripetal), options)
        rank, states = view.generic_rank(lay, centripetal), view.states(lay, centripetal)
        trials.append(lay)
        counts.append({"n": n, "rank": rank, "states": len(states)})
        if n > 1 and counts[-1]["states"] - rank == counts[-2]["states"] - counts[-2]["rank"]:
            break
    final = counts[-1]["states"] - counts[-1]["rank"]
    k = next(i for i, c in enumerate(counts) if c["states"] - c["rank"] == final)
    states, st = view.general_structure(trials[k], centripetal)
    residual = tuple(coefficients(d, states) for d in st.directions)
    involved = {s for d in residual for s in d}
    return MinimumReport(
        sensor=kind,
        centripetal=centripetal,
        options=dict(options),
        counts=tuple(counts),
        minimum=counts[k]["n"],
        max_rank=counts[k]["rank"],
        residual=residual,
        residual_states=tuple(s for s in states if s in involved),
        condition=view.placement_condition(trials[k], centripetal, counts[k]["rank"]),
        view=view.name,
    )


def _generic_mountings(layout: Layout, options: dict) -> Layout:
    """Seeded random mounting rotations, unless the options fix one."""
    from dataclasses import replace

    if "rotation" in options or not REGISTRY[layout.sensors[0].type].selectable_axes:
        return layout
    rng = random.Random(SEED + 3)
    sensors = tuple(
        replace(s, rotation=(rng.uniform(-180, 180), rng.uniform(-80, 80), rng.uniform(-180, 180)))
        for s in layout.sensors
    )
    return replace(layout, sensors=sensors)


@dataclass(frozen=True)
class SpareReport:
    layout: str
    centripetal: str
    generic_rank: int
    deficiency: int
    types: tuple  # ({"sensor", "count", "minimum", "spare": [names]}, ...)
    view: str = "emission"


def minimum_for_layout(layout: Layout, centripetal: str | None = None, view: View | str | None = None) -> SpareReport:
    """Which sensors of each type are spare for the layout's generic rank
    (in the physical views: the rank at the seeded generic operating point,
    at the layout's placement).  An instrument counts, and is spare, whole:
    a DVL with all its beams (:attr:`observa.layout.Sensor.unit`)."""
    from dataclasses import replace

    view = as_view(view)
    centripetal = view.centripetal(layout, centripetal)

    def deficiency(sensors) -> int:
        return view.deficiency(replace(layout, sensors=tuple(sensors)), centripetal)

    target = deficiency(layout.sensors)
    kept = list(layout.sensors)
    units = list(dict.fromkeys((s.type, s.unit) for s in layout.sensors))  # (kind, instrument), in order
    types = []
    for kind in dict.fromkeys(s.type for s in layout.sensors):
        spare = []
        for _, unit in reversed([u for u in units if u[0] == kind]):
            trial = [t for t in kept if t.unit != unit]
            if trial and len(trial) < len(kept) and deficiency(trial) == target:
                kept = trial
                spare.append(unit)
        count = sum(1 for k, _ in units if k == kind)
        types.append({"sensor": kind, "count": count, "minimum": count - len(spare), "spare": spare[::-1]})
    generic = len(view.states(layout, centripetal)) - target
    return SpareReport(layout.name or layout.source, centripetal, generic, target, tuple(types), view.name)
