"""Editing a layout file in place of its text: sensors appended or removed
with a style-preserving TOML library (tomlkit), so that the original's
comments, order and formatting survive.  No string is pasted into TOML:
every value goes through the library.
"""

from __future__ import annotations

from pathlib import Path

from observa.errors import InputError


def edited_text(path: str | Path, add: tuple = (), remove: tuple = ()) -> str:
    """The text of the layout at ``path`` with the ``[[sensors]]`` tables
    ``add`` (plain dicts) appended and the sensors named in ``remove`` taken out."""
    import tomlkit

    try:
        doc = tomlkit.parse(Path(path).read_text(encoding="utf-8-sig"))
    except (OSError, UnicodeDecodeError, tomlkit.exceptions.ParseError) as exc:
        raise InputError(f"{path}: cannot edit it ({exc})") from None
    sensors = doc.get("sensors")
    if sensors is None:
        sensors = tomlkit.aot()
        doc.append("sensors", sensors)
    if remove:
        counts: dict = {}
        keep = []
        for table in sensors:
            kind = table.get("type")
            counts[kind] = counts.get(kind, 0) + 1
            name = table.get("name", f"{kind}{counts[kind]}")  # the reader's default name
            if name not in remove:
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
    return tomlkit.dumps(doc)


def write_edited(source: str | Path, target: str | Path, add: tuple = (), remove: tuple = ()) -> None:
    """Write :func:`edited_text` of ``source`` to ``target``."""
    text = edited_text(source, add, remove)
    try:
        Path(target).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{target}: cannot write it ({exc.strerror or exc})") from None
