"""The layouts that ship with observa (the repository's ``layouts/``
folder, installed as ``observa/layouts``): ``observa examples`` lists them,
and a bare name that is not a file (``observa rank robosub``) reads one,
from any folder.

>>> find("robosub").name
'robosub.toml'
>>> find("no_such_layout") is None
True
"""

from __future__ import annotations

import tomllib
from pathlib import Path


def folder() -> Path | None:
    """Where the bundled layouts are: in the installed package, or at the
    root of a checkout."""
    package = Path(__file__).resolve().parent.parent
    for candidate in (package / "layouts", package.parent / "layouts"):
        if candidate.is_dir():
            return candidate
    return None


def bundled() -> dict:
    """``{name: path}`` of every bundled layout (a TOML file with a
    ``sensors`` array), by name: its path below the folder without
    ``.toml`` (``robosub``, ``urdf/imu_dvl``)."""
    root = folder()
    if root is None:
        return {}
    out = {}
    for path in sorted(root.rglob("*.toml")):
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if isinstance(data.get("sensors"), list):
            out[path.relative_to(root).with_suffix("").as_posix()] = path
    return out


def find(name: str) -> Path | None:
    """The bundled layout called ``name`` (with or without ``.toml``), or None."""
    return bundled().get(name.removesuffix(".toml"))
