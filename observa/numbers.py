"""The number formatters every output shares: a number for people
(:func:`shown`) and a number for JSON (:func:`finite`), written once.

>>> shown(0.0012345), shown(None), shown(float("inf")), shown(12345.0), shown(-6.4e-4, 2)
('0.00123', '—', '—', '1.23e+04', '-0.00064')
>>> finite(float("nan")) is None, finite(2)
(True, 2.0)
"""

from __future__ import annotations

import math

#: What a table shows where there is no number (no bound, a diverged run).
MISSING = "—"


def shown(value, digits: int = 3, nonfinite: str | None = MISSING) -> str:
    """``value`` to ``digits`` significant digits; :data:`MISSING` for None,
    and for NaN or infinity unless ``nonfinite`` is None (then Python's
    ``nan``, ``inf``)."""
    if value is None:
        return MISSING
    if nonfinite is not None and not math.isfinite(value):
        return nonfinite
    return f"{value:.{digits}g}"


def compact(value) -> str:
    """Three significant digits in at most 8 characters (a table of many
    columns): ``0.0123``, ``9.75e-4``, ``2.23e-8``; :data:`MISSING` where
    there is no finite number.

    >>> compact(0.000975), compact(2.23e-8), compact(0.0123), compact(float("nan"))
    ('9.75e-4', '2.23e-8', '0.0123', '—')
    """
    if value is None or not math.isfinite(value):
        return MISSING
    text = f"{value:.3g}"
    if len(text) > 7 and "e" not in text:  # 0.000975
        text = f"{value:.2e}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}e{int(exponent)}"
    return text


def finite(value) -> float | None:
    """``value`` as a float for JSON, or None (strict JSON has no NaN or infinity)."""
    return float(value) if value is not None and math.isfinite(value) else None
