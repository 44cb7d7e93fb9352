"""Shared test helpers: building layouts from plain data."""

from __future__ import annotations

import os
import subprocess
import sys

from observa.layout import layout_from_dict


def layout(*sensors, **top):
    """A layout from sensor tables, e.g. ``layout({"type": "depth", "position": [1, 0, 0]})``."""
    return layout_from_dict({**top, "sensors": list(sensors)}, source="test.toml")


def run_cli(*args, env=None):
    """``python -m observa ARGS`` in a child process, text output captured."""
    return subprocess.run(
        [sys.executable, "-m", "observa", *args],
        capture_output=True,
        text=True,
        env={**os.environ, **(env or {})},
    )
