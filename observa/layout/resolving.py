"""A layout with every pose resolved (``observa resolve``): the sensors'
``link`` turned into the numbers the URDF gives, ``position = "generic"``
into its symbols, the rest of the file as it was.

>>> from observa.layout.reading import layout_from_dict
>>> table = {"sensors": [{"type": "depth", "position": "generic"}]}
>>> resolved_table(table, layout_from_dict(table))["sensors"]
[{'type': 'depth', 'position': ['px_depth1', 'py_depth1', 'pz_depth1']}]
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path

from observa.layout.reading import Layout, layout_from_dict, read_table
from observa.sensors import REGISTRY

#: Top-level keys a resolved layout no longer needs.
URDF_KEYS = ("urdf", "base_link")


@dataclass(frozen=True)
class Resolved:
    """A layout file read, and the same file with its poses as numbers."""

    layout: Layout
    table: dict  # the layout file's TOML data, poses resolved: what `observa resolve` prints
    links: tuple  # per sensor, the URDF link its pose came from, or None
    urdf: str | None = None
    base_link: str | None = None


def resolve_file(path: str | Path) -> Resolved:
    """Read, check and resolve the layout file at ``path``.

    Raises
    ------
    LayoutError
        With every problem found (those of its URDF too).
    """
    data = read_table(path)
    layout = layout_from_dict(data, str(path))
    tables = data.get("sensors", [])
    return Resolved(
        layout=layout,
        table=resolved_table(data, layout),
        links=tuple(t.get("link") for t in tables),
        urdf=data.get("urdf"),
        base_link=data.get("base_link"),
    )


def resolved_table(data: dict, layout: Layout) -> dict:
    """``data`` (a checked layout's TOML) with each sensor's pose as the
    layout read it, written where the sensor gave it, and no URDF keys."""
    out = {k: copy.deepcopy(v) for k, v in data.items() if k not in URDF_KEYS}
    out["sensors"] = [_resolved_sensor(t, s) for t, s in zip(data["sensors"], layout.sensors)]
    return out


def _resolved_sensor(table: dict, sensor) -> dict:
    keys = REGISTRY[sensor.type].key_names
    pose = {k: list(getattr(sensor, k)) for k in ("position", "rotation") if k in keys}
    out = {}
    for key, value in table.items():
        if key == "link":
            out.update(pose)  # where the link was, so that the table reads in its order
        elif key == "position" and value == "generic":
            out[key] = pose[key]
        else:
            out[key] = copy.deepcopy(value)
    return out
