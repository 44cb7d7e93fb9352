"""A combination or direction in writing: ``a_x + 9.807·R31``.  The JSON's
``combinations_text`` and the renderers both use it."""

from __future__ import annotations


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
