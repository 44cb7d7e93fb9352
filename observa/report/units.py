"""Kept for code written against this path: the units of states live in
:mod:`observa.model.units` (the analyses below the report need them)."""

from observa.model.units import (  # noqa: F401
    ANGLES,
    BIAS_UNKNOWN,
    NO_UNIT,
    PREFIX_UNITS,
    bias_units,
    shown_unit,
    shown_value,
    state_unit,
    state_units,
)
