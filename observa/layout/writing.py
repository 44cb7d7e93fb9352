"""A layout table written back as TOML (``observa resolve``): the inverse of
``tomllib.loads`` for the values a layout holds (strings, booleans, numbers,
arrays, tables), so that the text loads into the same table.

>>> print(toml_text({"name": "sub", "model": {"centripetal": "full"},
...                  "sensors": [{"type": "depth", "position": [0.5, "py_d", 0.0]}]}), end="")
name = "sub"
<BLANKLINE>
[model]
centripetal = "full"
<BLANKLINE>
[[sensors]]
type = "depth"
position = [0.5, "py_d", 0.0]
"""

from __future__ import annotations

import json
import math
import re

_BARE = re.compile(r"[A-Za-z0-9_-]+\Z")


def toml_text(table: dict, header: str = "") -> str:
    """``table`` as TOML: its plain keys first, then each sub-table as
    ``[name]`` and each array of tables as ``[[name]]`` (TOML wants a
    table's own keys before any header); ``header`` is a comment on top."""
    lines = [f"# {line}".rstrip() for line in header.splitlines()]
    plain = {k: v for k, v in table.items() if not _is_table(v) and not _is_tables(v)}
    lines += [f"{_key(k)} = {_value(v)}" for k, v in plain.items()]
    for key, value in table.items():
        if _is_table(value):
            lines += ["", f"[{_key(key)}]", *(f"{_key(k)} = {_value(v)}" for k, v in value.items())]
        elif _is_tables(value):
            for item in value:
                lines += ["", f"[[{_key(key)}]]", *(f"{_key(k)} = {_value(v)}" for k, v in item.items())]
    while lines and not lines[0]:
        lines.pop(0)
    return "\n".join(lines) + "\n"


def _is_table(value) -> bool:
    return isinstance(value, dict)


def _is_tables(value) -> bool:
    return isinstance(value, list) and bool(value) and all(isinstance(v, dict) for v in value)


def _key(key: str) -> str:
    return key if _BARE.match(key) else json.dumps(key, ensure_ascii=False)


def _value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)  # the shortest text that reads back as the same float
    if isinstance(value, str):
        # JSON's string escapes (\" \\ \n \uXXXX) are all TOML basic-string escapes
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, list):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(v)}" for k, v in value.items()) + "}"
    # tomllib also gives dates and times; no layout key takes one, and the reader refused it already
    return json.dumps(str(value))
