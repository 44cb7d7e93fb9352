"""Text helpers every renderer (and the JSON's ``combinations_text``) shares."""

from __future__ import annotations


def escape(text: str) -> str:
    """Dynamic text (layout names, conditions) must not be read as rich markup."""
    from rich.markup import escape as rich_escape

    return rich_escape(str(text))


def linear_text(coefficients: dict, digits: int = 4) -> str:
    """``{a_x: 1, R31: 9.80665}`` -> ``a_x + 9.807·R31``.

    >>> linear_text({"a_x": 1.0, "R31": -0.1019716213})
    'a_x − 0.102·R31'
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
    return " ".join(parts) or "0"
