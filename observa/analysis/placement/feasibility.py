"""Feasibility: can some number of sensors of a kind make the targets
observable?

Decided in general position: the layout plus ``n`` sensors of the kind at
seeded random points (in ±1 m) with seeded random mounting rotations, read
by the view's own verdicts (the code path ``observa rank`` takes, its rank
tolerance :data:`observa.analysis.linalg.RTOL`).  Sensors are added one at
a time; once one more generic sensor leaves the rank where it was, the row
space already holds every row such a sensor can have (generic rows span
whatever any placement spans), so no number of them does more: that is
when "no number helps" is said.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from observa.analysis.placement.candidates import sensor_table, usual_options
from observa.analysis.placement.rows import sensors_of, with_sensors
from observa.seeds import SEED
from observa.sensors import REGISTRY

#: The most sensors of one kind tried before saying none helps.
MAX_COUNT = 12


@dataclass(frozen=True)
class Reach:
    """What ``n`` generic sensors of one kind reach.

    Attributes
    ----------
    kind : str
    count : int or None
        Fewest sensors of the kind that make every target observable
        (``None``: no number does).
    per_target : dict
        ``{target: fewest sensors that make it observable, or None}``.
    saturated : int
        Sensors after which one more raised no rank.
    """

    kind: str
    count: int | None
    per_target: dict
    saturated: int


def buyable(physical: bool = True) -> tuple:
    """Kinds a designer can add, in registry order (a pseudo-sensor that
    holds only at rest, the zero-rate assertion, is not a part, nor is
    another estimator's output, an AHRS's attitude or a SLAM pose); for the
    emission view (``physical`` false) only kinds it has rows for."""
    return tuple(name for name, kind in REGISTRY.items()
                 if not kind.needs_rest and not kind.estimate and (physical or kind.linear))  # fmt: skip


def single_ray(kind: str, options: dict) -> bool:
    """A mounted part with one reading along its x axis (a rangefinder's ray)."""
    k = REGISTRY[kind]
    return k.mounted and not k.selectable_axes and len(k.row_labels(options)) == 1


def kind_key(kind: str) -> int:
    """The part of a random draw's seed that is the kind's: from its name, so
    that a kind registered anywhere in the registry changes no other kind's
    draws.

    >>> kind_key("depth") == kind_key("depth") != kind_key("dvl")
    True
    """
    import zlib

    return zlib.crc32(kind.encode("utf-8"))


def option_sets(kind: str, n: int, options: dict | None, seed: int) -> list:
    """The options of ``n`` sensors of ``kind``: the given ones, and each
    sensor its own seeded value of a required key without a default (a
    range sensor its own beacon).  The same for feasibility and placement."""
    rng = np.random.default_rng([SEED, seed, kind_key(kind), 1])
    return [usual_options(kind, rng) | dict(options or {}) for _ in range(n)]


def generic_sensors(layout, kind: str, n: int, options: dict | None, seed: int) -> tuple:
    """``n`` sensors of ``kind`` at seeded random points and rotations."""
    rng = np.random.default_rng([SEED, seed, n, kind_key(kind)])
    tables = []
    down = 1.0 if layout.frame == "FLU" else -1.0
    for i, opts in enumerate(option_sets(kind, n, options, seed)):
        rotation = tuple(rng.uniform(-180, 180, 3)) if REGISTRY[kind].mounted else (0.0, 0.0, 0.0)
        if single_ray(kind, opts):  # a ray must meet the floor: pitched 30 to 80 degrees down
            rotation = (rotation[0], down * rng.uniform(30, 80), rotation[2])
        tables.append(sensor_table(kind, f"suggest_generic{i}", rng.uniform(-1, 1, 3), rotation, opts))
    return sensors_of(layout, tables)


def reach(layout, view, kind: str, targets: tuple, options: dict | None = None, seed: int = 0,
          limit: int = MAX_COUNT) -> Reach:  # fmt: skip
    """The fewest generic sensors of ``kind`` that make ``targets`` observable
    in ``view`` (an object of :data:`observa.analysis.views.VIEWS`)."""
    per_target = {t: None for t in targets}
    last_rank = view.rank_and_observable(layout, seed)[0]
    count = None
    n = 0
    for n in range(1, limit + 1):
        lay = with_sensors(layout, generic_sensors(layout, kind, n, options, seed))
        rank, observable = view.rank_and_observable(lay, seed)
        for t in targets:
            if per_target[t] is None and t in observable:
                per_target[t] = n
        if all(v is not None for v in per_target.values()):
            count = n
            break
        if rank == last_rank:
            break
        last_rank = rank
    return Reach(kind, count, per_target, n)
