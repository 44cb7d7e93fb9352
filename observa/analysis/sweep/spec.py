"""A sweep's spec: the base layout, the targets, the analysis and the
``[[vary]]`` tables whose product is the designs.

Read and checked whole before any work: every problem of the file at once,
each with its key (``trade.toml: vary[1].cost: 2 costs for 3 values``).
A design is a mixed-radix number over the ``vary`` tables (the first table
the slowest digit, as :func:`itertools.product` counts), so a design's
index alone says which values it takes, wherever it is computed.
"""

from __future__ import annotations

import hashlib
import os
import json
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

from observa.errors import LayoutError
from observa.layout.reading import did_you_mean
from observa.vocabulary import MOTIONS, VIEWS

ANALYSES = ("rank", "sigma")
#: Designs a spec may make without ``force``: a million designs of a few
#: milliseconds each is an hour on one core, and its results file ~100 MB.
MAX_DESIGNS = 1_000_000
#: Values one ``vary`` table may list (each is checked against the layout
#: reader before the sweep starts).
MAX_VALUES = 10_000
TOP_KEYS = ("base", "targets", "analysis", "view", "duration", "motion", "rate", "seed", "max_sigma", "vary")
VARY_KEYS = ("sensor", "type", "key", "values", "cost")
#: Keys a ``vary`` table may not change: they say which sensor it is.
FIXED_KEYS = ("type", "name", "link")


@dataclass(frozen=True)
class Vary:
    """One ``[[vary]]`` table: ``key`` of the sensors ``sensors`` (names),
    each design taking one of ``values`` at ``cost``."""

    column: str  # "mag.noise", or "depth.noise" for every depth sensor
    sensors: tuple  # indices of the base's [[sensors]] tables it changes
    key: str
    values: tuple
    cost: tuple  # one per value (0 where the table gives none)


@dataclass(frozen=True)
class SweepSpec:
    """A checked spec, with everything a worker needs (the base layout's
    table and its URDF's bytes travel with it: a worker elsewhere may not
    see the spec's folder)."""

    source: str
    base_source: str
    base: dict  # the base layout's TOML table, as parsed
    urdf: bytes | None
    targets: tuple
    analysis: str
    view: str
    duration: float
    motion: str
    rate: float | None
    seed: int
    max_sigma: tuple  # ((target, bound as written: SI, angles in degrees), ...)
    vary: tuple

    @property
    def designs(self) -> int:
        return math.prod(len(v.values) for v in self.vary)

    @property
    def columns(self) -> tuple:
        """The results' columns, in order."""
        return (("design",) + tuple(v.column for v in self.vary) + ("cost",)
                + tuple(f"sigma.{t}" for t in self.targets) + tuple(f"observable.{t}" for t in self.targets)
                + ("pareto",))  # fmt: skip

    def choice(self, design: int) -> tuple:
        """The value index each ``vary`` table takes in ``design``.

        >>> spec = SweepSpec("s", "b", {}, None, ("p_z",), "rank", "local", 60.0, "excite", None, 0, (),
        ...                  (Vary("a.noise", (0,), "noise", (1, 2, 3), (0, 0, 0)),
        ...                   Vary("b.noise", (1,), "noise", (4, 5), (0, 0))))
        >>> [spec.choice(d) for d in range(spec.designs)]
        [(0, 0), (0, 1), (1, 0), (1, 1), (2, 0), (2, 1)]
        """
        if not 0 <= design < self.designs:
            raise IndexError(design)
        out = []
        for v in reversed(self.vary):
            design, k = divmod(design, len(v.values))
            out.append(k)
        return tuple(reversed(out))

    def table(self, design: int) -> dict:
        """The layout table of ``design``: the base with each varied key set."""
        data = dict(self.base)
        sensors = list(data["sensors"])
        for v, k in zip(self.vary, self.choice(design)):
            for i in v.sensors:
                sensors[i] = {**sensors[i], v.key: _thawed(v.values[k])}
        data["sensors"] = sensors
        return data

    def cost(self, design: int) -> float:
        """The sum of each table's cost, paid once per sensor it changes
        (``type = "depth"`` over four depth sensors: four times)."""
        return float(sum(v.cost[k] * len(v.sensors) for v, k in zip(self.vary, self.choice(design))))

    def values(self, design: int) -> tuple:
        return tuple(v.values[k] for v, k in zip(self.vary, self.choice(design)))

    @property
    def digest(self) -> str:
        """What the results depend on, hashed: a results file of another
        spec, base layout or observa version is not resumed."""
        from observa import __version__

        text = json.dumps([__version__, self.base, self.targets, self.analysis, self.view, self.duration,
                           self.motion, self.rate, self.seed, self.max_sigma,
                           [(v.column, v.sensors, v.key, v.values, v.cost) for v in self.vary]],
                          sort_keys=True, default=repr)  # fmt: skip
        h = hashlib.sha256(text.encode())
        h.update(self.urdf or b"")
        return h.hexdigest()[:32]


class SpecError(LayoutError):
    """A sweep spec that cannot be read or does not make sense (every problem at once)."""


def read_spec(path: str, force: bool = False) -> SweepSpec:
    """The checked spec at ``path``; :class:`SpecError` with every problem."""
    from observa.layout.reading import read_table

    source = str(path)
    data = read_table(path)  # the layout reader's decoding and TOML errors, named by file
    problems: list = []

    def fail(where: str, message: str) -> None:
        problems.append(f"{source}: {where}: {message}" if where else f"{source}: {message}")

    for key in data:
        if key not in TOP_KEYS:
            fail(key, f"unknown key{did_you_mean(key, TOP_KEYS)}")
    base, base_source, urdf = _base(data, Path(path), fail, problems)
    analysis = data.get("analysis", "rank")
    if analysis not in ANALYSES:
        fail("analysis", f"{analysis!r}: one of {', '.join(map(repr, ANALYSES))}")
    view = data.get("view", "local")
    if view not in VIEWS:
        fail("view", f"{view!r}: one of {', '.join(map(repr, VIEWS))}")
    if analysis == "sigma" and "view" in data:
        fail("view", 'analysis = "sigma" is the bound over time (the physical states): it takes no view')
    if analysis == "rank":
        for key in ("duration", "motion", "rate"):
            if key in data:
                fail(key, f'{key} is for analysis = "sigma" (the bound over time); analysis = "rank" is the '
                          "bound of one set of readings")  # fmt: skip
    duration = _number(data, "duration", 60.0, fail, positive=True)
    rate = _number(data, "rate", None, fail, positive=True)
    motion = data.get("motion", "excite")
    if motion not in MOTIONS:
        fail("motion", f"{motion!r}: one of {', '.join(map(repr, MOTIONS))}")
    seed = data.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        fail("seed", f"expected a whole number >= 0, got {seed!r}")
        seed = 0
    targets = data.get("targets")
    if not isinstance(targets, list) or not targets or not all(isinstance(t, str) for t in targets):
        fail("targets", 'expected a list of state names, e.g. targets = ["yaw", "p_z"]')
        targets = []
    elif len(set(targets)) != len(targets):
        fail("targets", "a state is listed twice")
    max_sigma = data.get("max_sigma", {})
    if not isinstance(max_sigma, dict):
        fail("max_sigma", "expected a table of state = bound, e.g. max_sigma = { yaw = 0.5 }")
        max_sigma = {}
    for name, bound in max_sigma.items():
        if name not in targets:
            fail(f"max_sigma.{name}", f"not one of the targets{did_you_mean(name, targets)}")
        elif isinstance(bound, bool) or not isinstance(bound, (int, float)) or not bound > 0 or bound == math.inf:
            fail(f"max_sigma.{name}", f"expected a standard deviation above zero, got {bound!r}")
    vary = _vary_tables(data, base, base_source, urdf, fail, problems)
    spec = None
    if base is not None and analysis in ANALYSES and view in VIEWS:
        spec = SweepSpec(source, base_source, base, urdf, tuple(targets), analysis, view, duration, motion, rate,
                         seed, (), vary)  # fmt: skip
        _check_targets(spec, fail)
    if not problems:
        spec = _with_requirements(spec, max_sigma)
        if spec.designs > MAX_DESIGNS and not force:
            fail("vary", f"{spec.designs:,} designs (the product of the vary tables) is more than "
                         f"{MAX_DESIGNS:,}: ask for them with force")  # fmt: skip
    if problems:
        raise SpecError(problems)
    return spec


def _base(data, path: Path, fail, problems):
    from observa.layout.reading import layout_from_dict, read_table

    base = data.get("base")
    if not isinstance(base, str) or not base:
        fail("base", 'expected the path of a layout, relative to the spec, e.g. base = "robosub.toml"')
        return None, "", None
    file = Path(os.path.normpath(path.parent / base))
    try:
        table = read_table(file)
        lay = layout_from_dict(table, str(file))
    except LayoutError as exc:
        problems.extend(f"{path}: base: {p}" for p in exc.problems)
        return None, str(file), None
    if not isinstance(table.get("sensors"), list):
        fail("base", f"{file}: the sensors must be [[sensors]] tables to vary them")
        return None, str(file), None
    urdf = None
    if "urdf" in table:  # a worker on another machine reads the URDF from the spec, not from a path
        urdf = (file.parent / table["urdf"]).read_bytes()
    del lay
    return table, str(file), urdf


def _number(data, key, default, fail, positive=False):
    value = data.get(key, default)
    if value is default:
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        fail(key, f"expected a number, got {value!r}")
        return default
    if positive and not value > 0:
        fail(key, f"expected a number above zero, got {value!r}")
        return default
    return float(value)


def _vary_tables(data, base, base_source, urdf, fail, problems) -> tuple:
    from observa.layout.reading import layout_from_dict
    from observa.sensors import REGISTRY

    tables = data.get("vary")
    if not isinstance(tables, list) or not tables or not all(isinstance(t, dict) for t in tables):
        fail("vary", "expected [[vary]] tables, each with sensor (or type), key and values")
        return ()
    if base is None:
        return ()
    sensors = base["sensors"]
    names = [_sensor_name(t, sensors) for t in sensors]
    out, seen = [], {}
    for i, table in enumerate(tables):
        where = f"vary[{i}]"
        for key in table:
            if key not in VARY_KEYS:
                fail(f"{where}.{key}", f"unknown key{did_you_mean(key, VARY_KEYS)}")
        if ("sensor" in table) == ("type" in table):
            fail(where, 'name the sensor (sensor = "mag") or every sensor of a type (type = "depth"), one of them')
            continue
        if "sensor" in table:
            name = table["sensor"]
            chosen = tuple(j for j, n in enumerate(names) if n == name)
            if not chosen:
                fail(f"{where}.sensor", f"{name!r} is no sensor of {base_source}{did_you_mean(str(name), names)}")
                continue
        else:
            kind = table["type"]
            chosen = tuple(j for j, t in enumerate(sensors) if t.get("type") == kind)
            if not chosen:
                types = sorted({str(t.get("type")) for t in sensors})
                fail(f"{where}.type", f"{base_source} has no {kind!r} sensor (it has {', '.join(types)})"
                                      f"{did_you_mean(str(kind), types)}")  # fmt: skip
                continue
            name = kind
        key = table.get("key")
        kinds = {sensors[j].get("type") for j in chosen}
        allowed = sorted(set().union(*(REGISTRY[k].allowed_keys for k in kinds if k in REGISTRY)) - set(FIXED_KEYS))
        if not isinstance(key, str) or key not in allowed:
            what = "no key given" if key is None else f"{key!r} is not a key of {name}"
            fail(f"{where}.key", f"{what}; one of {', '.join(allowed)}{did_you_mean(str(key), allowed)}")
            continue
        for j in chosen:
            if (j, key) in seen:
                fail(where, f"{names[j]}.{key} is varied by {seen[(j, key)]} already")
            seen[(j, key)] = where
        values = table.get("values")
        if not isinstance(values, list) or not values:
            fail(f"{where}.values", "expected a list of the values to try, e.g. values = [1e-7, 5e-7]")
            continue
        if len(values) > MAX_VALUES:
            fail(f"{where}.values", f"{len(values):,} values; at most {MAX_VALUES:,} per table")
            continue
        if len({json.dumps(v, sort_keys=True) for v in values}) != len(values):
            fail(f"{where}.values", "a value is listed twice")
        cost = table.get("cost", [0] * len(values))
        if not isinstance(cost, list) or len(cost) != len(values):
            count = len(cost) if isinstance(cost, list) else "no list of"
            fail(f"{where}.cost", f"{count} costs for {len(values)} values: give one cost per value")
        elif not all(not isinstance(c, bool) and isinstance(c, (int, float)) and math.isfinite(c) and c >= 0
                     for c in cost):  # fmt: skip
            fail(f"{where}.cost", "expected numbers >= 0, one per value")
        for k, value in enumerate(values):  # each value alone, through the layout reader: its own words
            trial = dict(base)
            trial["sensors"] = [{**t, key: value} if j in chosen else t for j, t in enumerate(sensors)]
            try:
                layout_from_dict(trial, base_source, urdf)
            except LayoutError as exc:
                for p in exc.problems:
                    fail(f"{where}.values[{k}]", f"{key} = {_shown(value)}: {p}")
        out.append(Vary(f"{name}.{key}", chosen, key, tuple(_frozen(v) for v in values),
                        tuple(float(c) for c in cost) if isinstance(cost, list) else ()))  # fmt: skip
    return tuple(out)


def _sensor_name(table, sensors) -> str:
    """The name the layout reader gives a sensor table (``<type><k>`` by default)."""
    if isinstance(table.get("name"), str):
        return table["name"]
    kind = table.get("type")
    k = sum(1 for t in sensors[: sensors.index(table) + 1] if t.get("type") == kind)
    return f"{kind}{k}"


def _frozen(value):
    return tuple(_frozen(v) for v in value) if isinstance(value, list) else value


def _thawed(value):
    return [_thawed(v) for v in value] if isinstance(value, tuple) else value


def _shown(value) -> str:
    return json.dumps(value) if not isinstance(value, str) else repr(value)


def _with_requirements(spec: SweepSpec, max_sigma: dict) -> SweepSpec:
    """The requirement each target's σ is judged against: the spec's
    ``max_sigma``, else the base layout's ``[requirements] max_sigma``."""
    from dataclasses import replace

    from observa.layout.reading import layout_from_dict

    lay = layout_from_dict(spec.base, spec.base_source, spec.urdf)
    own = dict(lay.requirements.max_sigma) if lay.requirements is not None else {}
    bounds = tuple((t, float(max_sigma.get(t, own.get(t)))) for t in spec.targets
                   if t in max_sigma or t in own)  # fmt: skip
    return replace(spec, max_sigma=bounds)


def _check_targets(spec: SweepSpec, fail) -> None:
    from observa.layout.reading import layout_from_dict

    lay = layout_from_dict(spec.base, spec.base_source, spec.urdf)
    if spec.analysis == "sigma":
        from observa.model.physical import PhysicalModel

        states, what = PhysicalModel.of(lay).states, "the bound over time"
    else:
        from observa.analysis.check.names import view_vocabulary
        from observa.analysis.views import VIEWS as REGISTERED

        states, what = view_vocabulary(REGISTERED[spec.view], lay), f"the {spec.view} view"
    for t in spec.targets:
        if t not in states:
            fail("targets", f"{t!r} is not a state of {what}{did_you_mean(t, states)}")
    if spec.analysis == "sigma":
        from observa.errors import ObservaError
        from observa.filter.verify import check_size

        rate = spec.rate or lay.rate
        if spec.duration * rate < 10:
            fail("duration", f"{spec.duration:g} s at {rate:g} Hz is fewer than 10 samples")
        else:
            try:
                check_size(len(states), spec.duration, rate)
            except ObservaError as exc:
                fail("duration", str(exc))
