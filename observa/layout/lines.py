"""Where a key of a layout file is written: its line number.

``tomllib`` gives values, not positions, and a CI annotation must point at
the line that states a requirement or a sensor.  This scanner reads just
enough TOML for that: table headers (``[requirements]``, ``[[sensors]]``,
each array-of-tables entry counted), dotted and quoted keys, and it steps
over what could fool a line-by-line search: comments, strings (a ``#`` or
a ``[`` inside one), multi-line strings and arrays spanning lines.  It never
evaluates a value.

>>> text = '''# [[sensors]] in a comment
... [[sensors]]
... type = "depth"
... [[sensors]]
... name = "d2"   # the second
... position = [
...   0, 0,  # a comment with [brackets]
...   0]
... [requirements]
... observable = ["p_z"]
... '''
>>> lines = key_lines(text)
>>> lines[("sensors", 1)], lines[("sensors", 1, "name")], lines[("requirements", "observable")]
(4, 5, 10)
>>> line_of(lines, ("requirements", "max_sigma", "p_z"))  # not written: its nearest written parent
9
"""

from __future__ import annotations

import re

_BARE = re.compile(r"[A-Za-z0-9_-]+")


def _string_end(text: str, start: int, quote: str) -> int:
    """Index just past the one-line string that opens at ``start``
    (``len(text)`` when it does not close on this line)."""
    i = start + 1
    while i < len(text):
        c = text[i]
        if quote == '"' and c == "\\":
            i += 2
            continue
        if c == quote:
            return i + 1
        i += 1
    return len(text)


def _keys(text: str, i: int, stop: str) -> tuple[tuple, int]:
    """A dotted key starting at ``text[i]``, read up to ``stop`` (``=`` or
    ``]``): ``(parts, index of stop)``; ``((), -1)`` when it is not a key."""
    parts = []
    while True:
        while i < len(text) and text[i] in " \t":
            i += 1
        if i >= len(text):
            return (), -1
        if text[i] in "\"'":
            end = _string_end(text, i, text[i])
            raw = text[i + 1 : end - 1]
            parts.append(raw.replace('\\"', '"').replace("\\\\", "\\") if text[i] == '"' else raw)
            i = end
        else:
            m = _BARE.match(text, i)
            if not m:
                return (), -1
            parts.append(m.group())
            i = m.end()
        while i < len(text) and text[i] in " \t":
            i += 1
        if i < len(text) and text[i] == ".":
            i += 1
            continue
        if i < len(text) and text[i] == stop:
            return tuple(parts), i
        return (), -1


class _Value:
    """The state of a value being read across lines: open brackets and an
    open multi-line string."""

    def __init__(self):
        self.depth = 0
        self.multiline = ""  # '"""' or "'''" while one is open

    def scan(self, text: str, i: int = 0) -> None:
        while i < len(text):
            if self.multiline:
                end = text.find(self.multiline, i)
                if end < 0:
                    return
                i = end + 3
                self.multiline = ""
                continue
            c = text[i]
            if c == "#":
                return
            if text.startswith('"""', i) or text.startswith("'''", i):
                self.multiline = text[i : i + 3]
                i += 3
            elif c in "\"'":
                i = _string_end(text, i, c)
            else:
                if c in "[{":
                    self.depth += 1
                elif c in "]}":
                    self.depth = max(0, self.depth - 1)
                i += 1

    @property
    def open(self) -> bool:
        return bool(self.depth or self.multiline)


def key_lines(text: str) -> dict:
    """``{key path: line}`` (1-based) of every table header and key in
    ``text``; an array-of-tables entry's path ends in its index:
    ``("sensors", 2, "name")``."""
    out: dict = {}
    counts: dict = {}  # array-of-tables path -> entries so far
    table: tuple = ()
    value = _Value()
    for number, line in enumerate(text.splitlines(), 1):
        if value.open:
            value.scan(line)
            continue
        stripped = line.lstrip()
        start = len(line) - len(stripped)
        if not stripped or stripped.startswith("#"):
            continue
        if stripped.startswith("["):
            array = stripped.startswith("[[")
            parts, end = _keys(line, start + (2 if array else 1), "]")
            if end < 0:
                continue
            path: list = []
            for k, part in enumerate(parts):
                path.append(part)
                if k < len(parts) - 1 and tuple(path) in counts:  # inside the latest entry of an array
                    path.append(counts[tuple(path)] - 1)
            if array:
                counts[tuple(path)] = counts.get(tuple(path), 0) + 1
                path.append(counts[tuple(path)] - 1)
            table = tuple(path)
            out.setdefault(table, number)
            continue
        parts, end = _keys(line, start, "=")
        if end < 0:
            continue
        out.setdefault(table + parts, number)
        value.scan(line, end + 1)
    return out


def line_of(lines: dict, path: tuple) -> int:
    """The line of ``path``, or of its nearest parent that is written
    (a key of an inline table is on its table's line); 1 when none is."""
    path = tuple(path)
    while path:
        if path in lines:
            return lines[path]
        path = path[:-1]
    return 1
