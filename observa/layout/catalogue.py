"""What ``observa examples`` lists: each bundled layout's name, title (its
``name`` key), sensors and the first line of its opening comment."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Example:
    name: str  # what to type: observa rank <name>
    title: str
    sensors: int
    about: str  # the first line of the file's opening comment ("" without one)


def examples() -> tuple:
    """The bundled layouts (:mod:`observa.layout.bundled`), by name."""
    from observa.layout.bundled import bundled
    from observa.layout.reading import load_layout

    out = []
    for name, path in bundled().items():
        text = path.read_text(encoding="utf-8")
        comment = next((line.lstrip("# ").strip() for line in text.splitlines() if line.startswith("#")), "")
        lay = load_layout(path)
        out.append(Example(name, lay.name, len(lay.sensors), comment))
    return tuple(out)
