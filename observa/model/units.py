"""The unit of every state, as the JSON gives it (SI, angles in radians) and
as a person reads it (angles in degrees).

A bias is in the unit of its sensor's reading; the sensor is found by the
bias's name, ``b_<sensor>_<axis>``, in the layout, and its kind gives the
unit (:attr:`observa.sensors.kind.SensorKind.unit`).

>>> state_unit("v_x"), state_unit("roll"), shown_unit("roll"), state_unit("w_xy")
('m/s', 'rad', 'deg', 'rad²/s²')
>>> shown_value("pitch", 0.5235987755982988)
29.999999999999996
"""

from __future__ import annotations

import math

#: unit of a state by the name before its axis (``p`` of ``p_x``)
PREFIX_UNITS = {"p": "m", "v": "m/s", "a": "m/s²", "w": "rad/s", "alpha": "rad/s²"}
ANGLES = ("roll", "pitch", "yaw")
#: what "1" means in a table: a number without unit (R's entries)
NO_UNIT = "1"
BIAS_UNKNOWN = "reading unit"


def bias_units(layout) -> dict:
    """``{sensor name: reading unit}`` for the sensors of ``layout``."""
    from observa.sensors import REGISTRY

    units = {}
    for sensor in layout.sensors:
        kind = REGISTRY.get(sensor.type)
        units[sensor.name] = kind.unit if kind is not None else BIAS_UNKNOWN
    return units


def state_unit(state: str, biases: dict | None = None) -> str:
    """The SI unit of ``state`` (angles in rad; ``1`` for a pure number)."""
    if state in ANGLES:
        return "rad"
    if state.startswith("b_"):
        from observa.model.symbols import bias_owner

        return bias_owner(state, biases or {}) or BIAS_UNKNOWN
    if len(state) == 3 and state[0] == "R" and state[1:].isdigit():
        return NO_UNIT
    prefix, _, axis = state.rpartition("_")
    if prefix == "w" and len(axis) == 2:  # a product w_i·w_j of the emission view
        return "rad²/s²"
    return PREFIX_UNITS.get(prefix, NO_UNIT)


def state_units(states, layout=None) -> dict:
    """``{state: SI unit}`` for ``states``; biases from ``layout``'s sensors."""
    biases = bias_units(layout) if layout is not None else None
    return {s: state_unit(s, biases) for s in states}


def shown_unit(state: str, biases: dict | None = None) -> str:
    """The unit a person reads: degrees for an angle, else the SI unit."""
    return "deg" if state in ANGLES else state_unit(state, biases)


def shown_value(state: str, value: float) -> float:
    """``value`` (SI) in :func:`shown_unit`: radians turned into degrees."""
    return math.degrees(value) if state in ANGLES and value is not None else value
