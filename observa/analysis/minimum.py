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

from observa.model.emission import SEED, EmissionModel, build_emission
from observa.model.kinematics import quaternion_rotation_unnormalized
from observa.layout import Layout, layout_from_dict
from observa.analysis.linalg import rank_mod_p, structure
from observa.analysis.rank import PRIMES, _coefficients, generic_rank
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


def type_layout(kind: str, n: int, options: dict, centripetal: str, source: str = "--with") -> Layout:
    """``n`` generic sensors of one type with the given layout keys."""
    sensors = []
    for i in range(1, n + 1):
        table = {"type": kind, "name": f"{kind}{i}", **options}
        if REGISTRY[kind].position_required:
            table["position"] = "generic"
        sensors.append(table)
    return layout_from_dict({"model": {"centripetal": centripetal}, "sensors": sensors}, source)


def _placement_condition(model: EmissionModel, target: int) -> str:
    """The weakest tested placement that keeps the generic rank ``target``."""
    prime = PRIMES[0]
    kind = REGISTRY[model.layout.sensors[0].type]

    def rank_on(position_of=None, rotation_of=None) -> int:
        rng = random.Random(SEED + 1)
        return rank_mod_p(model.modular(prime, rng, position_of, rotation_of), prime)

    rng = random.Random(SEED + 2)
    draw = lambda: [rng.randrange(1, prime) for _ in range(3)]  # noqa: E731
    a, u, v = draw(), draw(), draw()
    if kind.position_required and len(model.layout.sensors) >= 2:
        on_point = lambda s: a  # noqa: E731

        def on_line(s):
            t = rng.randrange(1, prime)
            return [(a[k] + t * u[k]) % prime for k in range(3)]

        def on_plane(s):
            t, w = rng.randrange(1, prime), rng.randrange(1, prime)
            return [(a[k] + t * u[k] + w * v[k]) % prime for k in range(3)]

        if rank_on(on_plane) < target:
            return "non-coplanar positions"
        if rank_on(on_line) < target:
            return "non-collinear positions"
        if rank_on(on_point) < target:
            return "distinct positions"
    if kind.selectable_axes and len(model.layout.sensors) >= 2:
        shared = [x % prime for row in quaternion_rotation_unnormalized(draw() + [1]) for x in row]
        if rank_on(rotation_of=lambda s: shared) < target:
            return "distinct mounting directions"
    return "none: any placement reaches it"


def minimum_for_type(kind: str, options: dict, centripetal: str = "full", max_count: int = MAX_COUNT,
                     view: str = "emission") -> MinimumReport:  # fmt: skip
    """Rank and state counts for 1, 2, ... generic sensors of ``kind``.

    In the ``local`` and ``dynamic`` views the sensors get seeded random
    positions and mountings (unless ``options`` fix them) and the rank is
    read numerically at a generic operating point; the placement condition
    is derived in the emission view only.

    >>> r = minimum_for_type("depth", {})
    >>> r.minimum, r.max_rank, r.condition
    (4, 4, 'non-coplanar positions')
    """
    counts, structures = [], []
    for n in range(1, max_count + 1):
        lay = type_layout(kind, n, options, centripetal)
        if view == "emission":
            model = build_emission(lay, centripetal)
            rank, states = generic_rank(model).rank, model.states
            structures.append((model, None))
        else:
            from observa.analysis.views import view_structure

            report, st = view_structure(_generic_mountings(lay, options), view)
            rank, states = st.rank, report.states
            structures.append((report, st))
        counts.append({"n": n, "rank": rank, "states": len(states)})
        if n > 1 and counts[-1]["states"] - rank == counts[-2]["states"] - counts[-2]["rank"]:
            break
    final = counts[-1]["states"] - counts[-1]["rank"]
    k = next(i for i, c in enumerate(counts) if c["states"] - c["rank"] == final)
    best, st = structures[k]
    if view == "emission":
        st = structure(best.random_numeric())
        condition = _placement_condition(best, counts[k]["rank"])
    else:
        condition = "derived in the emission view only"
    residual = tuple(_coefficients(d, best.states) for d in st.directions)
    involved = {s for d in residual for s in d}
    return MinimumReport(
        sensor=kind,
        centripetal=centripetal,
        options=dict(options),
        counts=tuple(counts),
        minimum=counts[k]["n"],
        max_rank=counts[k]["rank"],
        residual=residual,
        residual_states=tuple(s for s in best.states if s in involved),
        condition=condition,
        view=view,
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


def minimum_for_layout(layout: Layout, centripetal: str | None = None, view: str = "emission") -> SpareReport:
    """Which sensors of each type are spare for the layout's generic rank
    (in the ``local`` and ``dynamic`` views: the rank at the seeded generic
    operating point, full physics)."""
    from dataclasses import replace

    centripetal = centripetal or layout.centripetal
    if view != "emission":
        from observa.analysis.views import deficiency as view_deficiency

        centripetal = "full"

    def deficiency(sensors) -> int:
        trial = replace(layout, sensors=tuple(sensors))
        if view != "emission":
            return view_deficiency(trial, view)
        model = build_emission(trial, centripetal)
        return len(model.states) - generic_rank(model).rank

    target = deficiency(layout.sensors)
    kept = list(layout.sensors)
    types = []
    for kind in dict.fromkeys(s.type for s in layout.sensors):
        spare = []
        for s in reversed([s for s in kept if s.type == kind]):
            trial = [t for t in kept if t is not s]
            if trial and deficiency(trial) == target:
                kept = trial
                spare.append(s.name)
        count = sum(1 for s in layout.sensors if s.type == kind)
        types.append({"sensor": kind, "count": count, "minimum": count - len(spare), "spare": spare[::-1]})
    if view != "emission":
        from observa.model.physical import PhysicalModel

        states = len(PhysicalModel.of(layout).states)
        return SpareReport(layout.name or layout.source, centripetal, states - target, target, tuple(types), view)
    full_model = build_emission(layout, centripetal)
    return SpareReport(
        layout.name or layout.source, centripetal, generic_rank(full_model).rank, target, tuple(types)
    )
