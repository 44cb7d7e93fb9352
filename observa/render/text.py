"""Text helpers every renderer (and the JSON's ``combinations_text``) shares."""

from __future__ import annotations


def escape(text: str) -> str:
    """Dynamic text (layout names, conditions) must not be read as rich markup."""
    from rich.markup import escape as rich_escape

    return rich_escape(str(text))


def linear_terms(coefficients: dict, digits: int = 4) -> list:
    """``{a_x: 1, R31: -0.102}`` -> ``['a_x', '− 0.102·R31']``: the terms of a
    combination, each kept whole when a line is wrapped.

    >>> linear_terms({"a_x": -1.0, "R31": 0.1019716213})
    ['−a_x', '+ 0.102·R31']
    """
    parts = []
    for k, (state, c) in enumerate(coefficients.items()):
        sign = "−" if c < 0 else "+"
        mag = abs(c)
        term = state if abs(mag - 1.0) < 1e-12 else f"{mag:.{digits}g}·{state}"
        if k == 0:
            parts.append(term if sign == "+" else f"−{term}")
        else:
            parts.append(f"{sign} {term}")
    return parts


def linear_text(coefficients: dict, digits: int = 4) -> str:
    """``{a_x: 1, R31: 9.80665}`` -> ``a_x + 9.807·R31``.

    >>> linear_text({"a_x": 1.0, "R31": -0.1019716213})
    'a_x − 0.102·R31'
    """
    return " ".join(linear_terms(coefficients, digits)) or "0"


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
