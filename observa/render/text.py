"""Text helpers every renderer shares.  A combination's written form
(``linear_text``) belongs to the report (the JSON's ``combinations_text``
uses it too) and is imported from there."""

from __future__ import annotations

from observa.report.text import linear_terms, linear_text  # noqa: F401  (renderers use them from here)


def escape(text: str) -> str:
    """Dynamic text (layout names, conditions) must not be read as rich markup."""
    from rich.markup import escape as rich_escape

    return rich_escape(str(text))


def wrap_items(head: str, items, width: int, sep: str = " ", indent: int = 2) -> list:
    """``head`` then ``items``, as lines of at most ``width`` characters, an
    item never split (rich would break ``− 0.5·roll`` after its sign);
    continuation lines indented by ``indent``.  Plain text: escape it after.

    >>> wrap_items("group 1:", ["a_x", "− 0.5·roll", "+ 2·pitch"], 16)
    ['group 1: a_x', '  − 0.5·roll', '  + 2·pitch']
    >>> wrap_items("at:", ["p = 1 m", "v = 2 m/s"], 14, sep=", ")
    ['at: p = 1 m,', '  v = 2 m/s']
    """
    lines, line = [], head
    for k, item in enumerate(items):
        glue = "" if not line else (" " if k == 0 else sep)
        if line.strip() and len(line) + len(glue) + len(item) + len(sep.rstrip()) > width:
            lines.append(line + (sep.rstrip() if k > 0 else ""))
            line = " " * indent + item
        else:
            line = line + glue + item
    lines.append(line)
    return lines
