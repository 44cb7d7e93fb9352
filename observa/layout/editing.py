"""Editing a layout file in place of its text: sensors appended or removed
with a style-preserving TOML library (tomlkit), so that the original's
comments, order and formatting survive.  No string is pasted into TOML:
every value goes through the library.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from observa.errors import InputError


def edited_text(path: str | Path, add: tuple = (), remove: tuple = (), target: str | Path | None = None) -> str:
    """The text of the layout at ``path`` with the ``[[sensors]]`` tables
    ``add`` (plain dicts) appended and the sensors named in ``remove`` taken
    out.  ``target``: where the text will live; a relative ``urdf`` path is
    rewritten to point from there to the same file."""
    import tomlkit

    try:
        doc = tomlkit.parse(Path(path).read_text(encoding="utf-8-sig"))
    except (OSError, UnicodeDecodeError, tomlkit.exceptions.ParseError) as exc:
        raise InputError(f"{path}: cannot edit it ({exc})") from None
    sensors = doc.get("sensors")
    if sensors is None:
        sensors = tomlkit.aot()
        doc.append("sensors", sensors)
    elif not isinstance(sensors, tomlkit.items.AoT):
        # an inline array's items are inline tables: appending [[sensors]] tables to it is not TOML
        raise InputError(f"{path}: sensors: an inline array; write each sensor as a [[sensors]] table to "
                         "have it edited")  # fmt: skip
    if remove:
        counts: dict = {}
        keep = []
        for table in sensors:
            kind = table.get("type")
            counts[kind] = counts.get(kind, 0) + 1
            name = table.get("name", f"{kind}{counts[kind]}")  # the reader's default name
            if name in remove:
                continue
            if "name" not in table:  # its default name would shift once one before it is gone
                table["name"] = name
            keep.append(table)
        while len(sensors):
            del sensors[0]
        for table in keep:
            sensors.append(table)
    for table in add:
        if len(sensors):
            sensors[-1].add(tomlkit.nl())  # a blank line between tables, as a person writes them
        item = tomlkit.table()
        for key, value in table.items():
            item.add(key, value)
        sensors.append(item)
    urdf = doc.get("urdf")
    if target is not None and isinstance(urdf, str) and not Path(urdf).is_absolute():
        there = Path(os.path.abspath(Path(path).parent / urdf))
        doc["urdf"] = Path(os.path.relpath(there, os.path.abspath(Path(target).parent))).as_posix()
    return tomlkit.dumps(doc)


def write_edited(source: str | Path, target: str | Path, add: tuple = (), remove: tuple = ()) -> None:
    """Write :func:`edited_text` of ``source`` to ``target``, once the layout
    reader accepts the text; through a temporary file renamed onto
    ``target``, so that writing onto ``source`` itself is safe."""
    import tomllib

    from observa.errors import LayoutError
    from observa.layout import layout_from_dict

    text = edited_text(source, add, remove, target)
    try:
        layout_from_dict(tomllib.loads(text), str(target))
    except (tomllib.TOMLDecodeError, LayoutError) as exc:
        raise InputError(f"{target}: the edited layout does not load ({exc}); nothing written") from None
    folder = Path(target).parent
    try:
        fd, temporary = tempfile.mkstemp(prefix=".observa-", suffix=".toml", dir=folder)
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(temporary, target)
    except OSError as exc:
        if "temporary" in locals() and os.path.exists(temporary):
            os.unlink(temporary)
        raise InputError(f"{target}: cannot write it ({exc.strerror or exc})") from None
