"""Reading a layout file (SPEC section 2) into frozen, self-checking objects.

Validation collects every problem in the file before it raises, each with
its location (``sub.toml: sensors[2].position: expected 3 numbers, got 2``),
and suggests the near miss for a mistyped key or type.  Text from the file
is never evaluated: a position entry becomes a symbol only if it is a plain
identifier, and the symbol is made by name, not parsed.
"""

from __future__ import annotations

from pathlib import Path

from observa.errors import LayoutError
from observa.layout.checking import Checker
from observa.layout.decoding import read_table
from observa.layout.values import Envelope, Layout, Mounting, Requirements, Sensor, symbol_value
from observa.vocabulary import did_you_mean

__all__ = ["Envelope", "Layout", "Mounting", "Requirements", "Sensor", "did_you_mean", "layout_from_dict", "load_layout",
           "read_table", "symbol_value"]


def load_layout(path: str | Path) -> Layout:
    """Read and validate a layout file.

    Raises
    ------
    LayoutError
        With every problem found, each prefixed by the file name.
    """
    return layout_from_dict(read_table(path), str(path))


def layout_from_dict(data: dict, source: str = "<layout>", urdf: bytes | None = None) -> Layout:
    """Validate an already-parsed layout table (as ``tomllib`` returns it).

    A relative ``urdf`` is read from the folder of ``source``, unless
    ``urdf`` gives its content (another version of the file)."""
    checker = Checker(source, urdf)
    layout = checker.layout(data)
    if checker.problems:
        raise LayoutError(checker.problems)
    return layout
