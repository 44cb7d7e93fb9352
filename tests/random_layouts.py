"""Seeded random layouts of every kind, for the tests that sweep layouts
nobody designed: sensors drawn from each kind's own example tables
(``SensorKind.example``), moved to a random point, with a random subset of
their axes and a random bias where the kind takes them, and a random
subset of a camera's landmarks.  No kind is named here: a new kind with an
example joins the sweep."""

from __future__ import annotations

import numpy as np

from observa.layout import layout_from_dict
from observa.sensors import REGISTRY


def _tables() -> list:
    """Every example table of a kind of its own type (a kind that needs rest is left out)."""
    out = []
    for name, kind in REGISTRY.items():
        if kind.needs_rest or not kind.example:
            continue
        out += [dict(t) for t in kind.example["sensors"] if t["type"] == name]
    return out


TABLES = _tables()


def random_table(rng: np.random.Generator, i: int, digits: int | None = 3, mount: bool = False,
                 axes_chance: float | None = None) -> dict:  # fmt: skip
    """One sensor table, sensor ``s{i}``: a kind's example table at a random point
    (rounded to ``digits``, or not), with ``mount`` a random mounting four times in
    ten, a random subset of its axes (always, or at ``axes_chance``), a random bias
    where the kind takes one, a random subset of a camera's landmarks."""
    table = dict(TABLES[int(rng.integers(len(TABLES)))])
    kind = REGISTRY[table["type"]]
    table["name"] = f"s{i}"
    if "position" in table:
        table["position"] = [float(v) if digits is None else round(float(v), digits) for v in rng.uniform(-0.5, 0.5, 3)]
    if mount and "rotation" in [k.name for k in kind.keys] and "link" not in table and rng.random() < 0.4:
        table["rotation"] = [float(v) for v in rng.uniform(-90, 90, 3)]
    if kind.selectable_axes and "beams" not in table and (axes_chance is None or rng.random() < axes_chance):
        keep = rng.choice(len(kind.rows), int(rng.integers(1, len(kind.rows) + 1)), replace=False)
        table["axes"] = [kind.rows[k] for k in sorted(keep)]
    if any(k.name == "bias" for k in kind.keys):
        table["bias"] = bool(rng.random() < 0.4)
        if not table["bias"]:  # what describes a bias goes with it
            table = {k: v for k, v in table.items() if not k.startswith("bias_")}
    if "landmarks" in table:
        keep = rng.choice(len(table["landmarks"]), int(rng.integers(1, len(table["landmarks"]) + 1)), replace=False)
        table["landmarks"] = [table["landmarks"][k] for k in sorted(keep)]
    return table


def random_layout(rng: np.random.Generator, most: int = 3):
    """One to ``most`` sensors, each a kind's example table, varied."""
    sensors = [random_table(rng, i) for i in range(int(rng.integers(1, most + 1)))]
    name = "+".join(t["type"] + ("/b" if t.get("bias") else "") + ("/" + "".join(t["axes"]) if "axes" in t else "")
                    for t in sensors)  # fmt: skip
    return layout_from_dict({"name": name, "sensors": sensors}, source=name)
