"""What a layout's requirements name: states of a view (each checked,
with its near miss), and instruments (the ``[[sensors]]`` tables a
redundancy requirement loses whole)."""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace

from observa.layout import Layout, Requirements
from observa.vocabulary import did_you_mean

@functools.lru_cache(maxsize=8)
def _every_kind_states(view, centripetal: str) -> tuple:
    from observa.layout.reading import Sensor
    from observa.sensors import REGISTRY

    sensors = tuple(Sensor(name, name, axes=kind.row_labels({})) for name, kind in REGISTRY.items())
    return tuple(view.states(Layout(sensors=sensors, centripetal=centripetal), centripetal))


def view_vocabulary(view, layout: Layout) -> tuple:
    """Every state name ``view`` can have: those of a layout with a sensor of
    every kind, and ``layout``'s own (its biases).  A name outside it is a
    typo; a name in it that ``layout`` lacks is a state no sensor brings."""
    own = view.states(layout)
    if view.physical:  # the physical views' states are the same for every sensor mix, but for biases
        return own
    return own + tuple(s for s in _every_kind_states(view, layout.centripetal) if s not in own)


#: The physical states each emission group stands for (R's entries are the attitude).
PHYSICAL_OF = {"a": ("a_x", "a_y", "a_z"), "alpha": ("alpha_x", "alpha_y", "alpha_z"), "products": ("w_x", "w_y", "w_z"),
               "R": ("roll", "pitch", "yaw"), "w": ("w_x", "w_y", "w_z"), "u": ("v_x", "v_y", "v_z"),
               "p_xy": ("p_x", "p_y"), "p_z": ("p_z",)}  # fmt: skip


@functools.lru_cache(maxsize=None)
def _reads(kind: str) -> tuple:
    """The emission states one sensor of ``kind`` at the body origin, turned
    nowhere, reads (a lever arm's terms vanish there), then the physical
    states they stand for; ``()`` for a kind without an emission block."""
    from observa.errors import LayoutError
    from observa.layout import layout_from_dict
    from observa.model.emission import build_emission
    from observa.model.symbols import GROUPS
    from observa.sensors import REGISTRY

    k = REGISTRY[kind]
    if not k.linear:
        return ()
    try:  # the reader fills in the kind's defaults (a magnetometer's field)
        one = layout_from_dict({"sensors": [{"type": kind, **({"position": [0, 0, 0]} if k.position_required else {})}]})
    except LayoutError:  # a kind with another required key: no hint from it
        return ()
    model = build_emission(one, "full")
    H = model.numeric()
    seen = [s for j, s in enumerate(model.states) if (H[:, j] != 0).any() and not s.startswith("b_")]
    group_of = {s: g for g, members in GROUPS.items() for s in members}
    physical = [p for s in seen for p in PHYSICAL_OF.get(group_of.get(s), ())]
    return tuple(dict.fromkeys(seen + physical))


def near_state(word: str, states: tuple) -> str:
    """The hint after a name that is not one of ``states``: for a sensor
    type's name, the states its reading gives (``depth`` -> ``p_z``), else
    the spelling's near miss (:func:`observa.vocabulary.did_you_mean`).

    >>> near_state("depth", ("p_z", "roll", "pitch"))
    "; did you mean 'p_z'? (a depth sensor reads it)"
    >>> near_state("rol", ("p_z", "roll", "pitch"))
    "; did you mean 'roll'?"
    """
    from observa.sensors import REGISTRY

    if word in REGISTRY:
        gives = [s for s in _reads(word) if s in states]
        noun = REGISTRY[word].called(1)
        article = "an" if noun[0] in "aeiou" else "a"
        if len(gives) == 1:
            return f"; did you mean {gives[0]!r}? ({article} {noun} reads it)"
        if gives:
            return f"; {article} {noun} reads {', '.join(gives)}"
    return did_you_mean(word, states)


def state_problems(layout: Layout, requirements: Requirements, stated_in: str = "") -> list:
    """Every requirement state that is not a state of its view, each with
    the file, the key (or ``stated_in``) and the near miss."""
    from observa.analysis.views import VIEWS

    view = VIEWS[requirements.view]
    states = view_vocabulary(view, layout)
    problems = []
    where = stated_in or "requirements.observable"
    for s in requirements.observable:
        if s not in states:
            problems.append(f"{layout.source}: {where}: {s!r} is not a state of the {view.name} view"
                            f"{near_state(s, states)}")  # fmt: skip
    if requirements.duration is not None:  # the bound over time's own limits, found here with the file's name
        from observa.errors import ObservaError
        from observa.filter.simulate import check_size
        from observa.model.physical import PhysicalModel

        samples = requirements.duration * layout.rate
        if samples < 10:
            problems.append(f"{layout.source}: requirements.duration: {requirements.duration:g} s at "
                            f"{layout.rate:g} Hz is {samples:g} samples; the bound over time needs at least 10")
        else:
            from observa.filter.schedule import check_windows
            from observa.filter.schedule import samples as grid_samples

            try:
                check_size(len(PhysicalModel.of(layout).states), requirements.duration, layout.rate,
                           grid_samples(layout, requirements.duration, layout.rate))  # fmt: skip
            except ObservaError as exc:
                problems.append(f"{layout.source}: requirements.duration: {exc}")
            try:  # a sensor's windows within the run's duration
                check_windows(layout, requirements.duration)
            except ObservaError as exc:
                problems += str(exc).splitlines()
    if requirements.max_sigma:
        if requirements.duration is not None:
            from observa.model.physical import PhysicalModel

            sigma_states, what = PhysicalModel.of(layout).states, "the bound over time"
        else:
            sigma_states, what = states, f"the {view.name} view"
        for s, _ in requirements.max_sigma:
            if s not in sigma_states:
                problems.append(f"{layout.source}: requirements.max_sigma.{s}: not a state of {what}"
                                f"{near_state(s, sigma_states)}")  # fmt: skip
    return problems


def sensor_paths(layout: Layout, tables: list | None) -> dict:
    """``{sensor name: key path}`` of the table each sensor was written in
    (its ``name`` line when it has one).  A table the reader expanded into
    several sensors (a DVL's beams, ``<name>_b<k>``) is the table of each."""
    out = {}
    if not tables:
        return {s.name: ("sensors",) for s in layout.sensors}
    counts: dict = {}
    parts = list(layout.sensors)
    k = 0
    for i, table in enumerate(tables):
        kind = table.get("type") if isinstance(table, dict) else None
        counts[kind] = counts.get(kind, 0) + 1
        name = table.get("name", f"{kind}{counts[kind]}") if isinstance(table, dict) else None
        path = ("sensors", i, "name") if isinstance(table, dict) and "name" in table else ("sensors", i)
        if k < len(parts) and parts[k].name == name:
            out[parts[k].name] = path
            k += 1
            continue
        beam = 1
        while k < len(parts) and parts[k].name == f"{name}_b{beam}":
            out[parts[k].name] = path
            k, beam = k + 1, beam + 1
    for s in parts[k:]:
        out.setdefault(s.name, ("sensors",))
    return out


@dataclass(frozen=True)
class Instrument:
    """One ``[[sensors]]`` table: what fails as a unit (a DVL and all its beams)."""

    name: str
    where: tuple  # key path of the table (its name line when it has one)
    sensors: tuple  # the layout's sensor names it became


def instruments(layout: Layout, tables: list | None = None) -> tuple:
    """The layout's sensors grouped by the ``[[sensors]]`` table each was
    written in (:func:`sensor_paths`), in order.  Without the tables, the
    parts of one instrument (a DVL's beams: :attr:`Sensor.unit`) are one."""
    paths = sensor_paths(layout, tables)
    out: list = []
    for s in layout.sensors:
        where = paths[s.name]
        if len(where) > 1:  # a table of the file: its name, even for a beam
            if out and out[-1].where == where:
                out[-1] = replace(out[-1], sensors=out[-1].sensors + (s.name,))
            else:
                out.append(Instrument(_table_name(tables, where), where, (s.name,)))
            continue
        if out and s.instrument and out[-1].name == s.instrument:
            out[-1] = replace(out[-1], sensors=out[-1].sensors + (s.name,))
        else:
            out.append(Instrument(s.unit, where, (s.name,)))
    return tuple(out)


def _table_name(tables: list, key: tuple) -> str:
    table = tables[key[1]]
    kind = table.get("type")
    count = sum(1 for t in tables[: key[1] + 1] if isinstance(t, dict) and t.get("type") == kind)
    return table.get("name", f"{kind}{count}")


def judgeable(layout: Layout, requirements: Requirements) -> tuple:
    """``(requirements, missing)``: ``requirements`` restricted to the states
    ``layout`` has in their view (an earlier version of a layout, before a
    sensor brought a state), and the states left out, in order."""
    from observa.analysis.views import VIEWS

    states = set(VIEWS[requirements.view].states(layout))
    if requirements.duration is not None:
        from observa.model.physical import PhysicalModel

        sigma_states = set(PhysicalModel.of(layout).states)
    else:
        sigma_states = states
    observable = tuple(s for s in requirements.observable if s in states)
    bounds = tuple((s, b) for s, b in requirements.max_sigma if s in sigma_states)
    missing = [s for s in requirements.observable if s not in states]
    missing += [s for s, _ in requirements.max_sigma if s not in sigma_states and s not in missing]
    kept = replace(requirements, observable=observable, max_sigma=bounds,
                   redundancy=requirements.redundancy if observable else 0)  # fmt: skip
    return kept, tuple(missing)
