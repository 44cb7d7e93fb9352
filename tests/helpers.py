"""Shared test helpers: building layouts from plain data."""

from __future__ import annotations

from observa.layout import layout_from_dict


def layout(*sensors, **top):
    """A layout from sensor tables, e.g. ``layout({"type": "depth", "position": [1, 0, 0]})``."""
    return layout_from_dict({**top, "sensors": list(sensors)}, source="test.toml")
