"""``observa check``'s baseline file: reading, validating and writing it.

A baseline (JSON, ``"version": 1``) keeps each layout's
:func:`observa.analysis.check.snapshot` under the layout's path relative to
the baseline file's folder (``/`` separators), so that it compares the same
from any working folder and with absolute or relative paths.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

from observa.errors import InputError

#: The baseline file's format; a file of another version is refused.
VERSION = 1
STATUSES = ("passed", "failed", "skipped")


def key(source: str, baseline: str) -> str:
    """The name a layout has in ``baseline``: its path relative to the
    baseline file's folder.

    >>> key("layouts/a.toml", "base.json"), key("a.toml", "ci/base.json")
    ('layouts/a.toml', '../a.toml')
    """
    folder = os.path.dirname(os.path.abspath(baseline))
    return Path(os.path.relpath(os.path.abspath(source), folder)).as_posix()


def _names(value) -> bool:
    return isinstance(value, list) and all(isinstance(v, str) for v in value)


def _problem(entry) -> tuple | None:
    """``(key, what is wrong)`` with one layout's entry, or None."""
    if not isinstance(entry, dict):
        return "", "expected a table of results"
    checks = {
        "view": lambda v: isinstance(v, str),
        "passed": lambda v: isinstance(v, bool),
        "requirements": lambda v: isinstance(v, dict) and all(x in STATUSES for x in v.values()),
        "observable": _names,
        "tier": lambda v: isinstance(v, dict) and all(isinstance(x, str) for x in v.values()),
        "sigma": lambda v: isinstance(v, dict),
        "sigma_basis": lambda v: isinstance(v, str),
        "sigma_kind": lambda v: isinstance(v, dict),
        "single_points_of_failure": _names,
    }
    for name, ok in checks.items():
        if name in entry and not ok(entry[name]):
            return f".{name}", f"not what observa writes there (a {type(entry[name]).__name__})"
    for state, value in entry.get("sigma", {}).items():
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and value > 0):
            return f".sigma.{state}", f"expected a σ above zero, got {value!r}"
    return None


def read(path: str) -> dict:
    """``{layout key: snapshot}`` of the baseline at ``path``; an
    :class:`~observa.errors.InputError` naming the file and the key when it
    is not one this observa wrote."""
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except FileNotFoundError:
        raise InputError(f"{path}: no such baseline") from None
    except (OSError, ValueError) as exc:
        raise InputError(f"{path}: not a readable JSON baseline ({exc})") from None
    if not isinstance(data, dict) or "version" not in data:
        raise InputError(f"{path}: not an observa check baseline (no version key)")
    if data["version"] != VERSION:
        raise InputError(f"{path}: baseline version {data['version']!r}; this observa reads version {VERSION}")
    layouts = data.get("layouts")
    if not isinstance(layouts, dict):
        raise InputError(f"{path}: layouts: expected a table of layout results")
    problems = [f"{path}: layouts.{name}{p[0]}: {p[1]}" for name, entry in layouts.items() if (p := _problem(entry))]
    if problems:
        raise InputError("\n".join(problems))
    return layouts


def content(snapshots: dict, kept: dict | None = None) -> dict:
    """The file's content: ``snapshots`` (``{key: snapshot}``) over the
    entries of ``kept`` (an earlier baseline's) that this run did not judge."""
    layouts = dict(kept or {})
    layouts.update(snapshots)
    return {"version": VERSION, "tool": "observa check", "layouts": layouts}


def write(path: str, data: dict) -> None:
    """Write ``data`` to ``path``; an InputError naming it when it cannot."""
    try:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(json.dumps(data, sort_keys=True, indent=2) + "\n")
    except OSError as exc:
        raise InputError(f"{path}: cannot write the baseline: {exc.strerror or exc}") from None
