"""Likely unit slips in a valid layout: warnings, not errors.

A magnetometer field of ``[0, 20, -45]`` is a valid number of tesla, but
Earth's field is about 5e-5 T: the file was written in microtesla.  Such a
layout still runs (the numbers might be meant), so the reader warns, one
line each with its location and the value in the right unit, and the top
level key ``units_checked = true`` silences every such warning.

>>> from observa.layout import layout_from_dict
>>> lay = layout_from_dict({"sensors": [{"type": "magnetometer", "field": [0, 20, -45]}]}, "sub.toml")
>>> print(lay.warnings[0])
sub.toml: sensors[0].field: magnitude 49.2 looks like microtesla; field is in tesla: [0, 2e-05, -4.5e-05] (units_checked = true at the top of the file silences this)
"""

from __future__ import annotations

import math

SILENCE = "(units_checked = true at the top of the file silences this)"
#: Earth's field is 25-65 uT: as a number of microtesla it lands in [1, 100]
#: (the reader refuses more than 100 T), as gauss in [0.1, 1).
MICROTESLA = (1.0, 1e3)
GAUSS = (0.1, 1.0)
#: A mounting rotation with every angle within a turn in radians, one of
#: them not a whole number of degrees, was likely written in radians.
TURN = 2 * math.pi + 1e-3
#: A coordinate past this is not on a vehicle: millimetres for metres.
VEHICLE = 10.0


def unit_warnings(tables: list, sensors: tuple) -> list[str]:
    """Warning lines (without the file name) for the valid ``sensors`` read
    from ``tables`` (the parsed ``[[sensors]]``, in the same order)."""
    out = []
    far = []
    positioned = 0
    for i, (table, s) in enumerate(zip(tables, sensors)):
        if "field" in table and s.field is not None:
            out += _field(f"sensors[{i}].field", s.field)
        if "rotation" in table:
            out += _rotation(f"sensors[{i}].rotation", s.rotation)
        if "field_of_view" in table and s.option("field_of_view") <= math.pi:
            v = s.option("field_of_view")  # no lens sees a cone of 3 degrees: 2.09 is 120 degrees in radians
            out.append(f"sensors[{i}].field_of_view: {v:g} looks like radians; field_of_view is in degrees: "
                       f"{math.degrees(v):.4g} {SILENCE}")  # fmt: skip
        if "position" in table and isinstance(table["position"], list):
            numbers = [abs(c) for c in s.position if not isinstance(c, str)]
            positioned += 1
            if numbers and max(numbers) > VEHICLE:
                far.append((i, max(numbers)))
    # several far sensors (or every one there is): one far-off mast is possible, a whole layout is not
    if len(far) >= 2 or (far and len(far) == positioned):
        where = ", ".join(f"sensors[{i}].position" for i, _ in far[:3])
        if len(far) > 3:
            where += f" and {len(far) - 3} more"
        top = max(m for _, m in far)
        out.append(f"{where}: coordinates up to {top:g} look like millimetres; positions are in metres "
                   f"({top:g} mm = {top / 1000:g} m) {SILENCE}")  # fmt: skip
    return out


def _field(where: str, field: tuple) -> list[str]:
    size = math.sqrt(sum(f * f for f in field))
    for (lo, hi), unit, scale in ((MICROTESLA, "microtesla", 1e-6), (GAUSS, "gauss", 1e-4)):
        if lo <= size < hi:
            tesla = ", ".join(f"{f * scale:g}" for f in field)
            return [f"{where}: magnitude {size:.3g} looks like {unit}; field is in tesla: [{tesla}] {SILENCE}"]
    return []


def _rotation(where: str, angles: tuple) -> list[str]:
    fractional = [a for a in angles if abs(a - round(a)) > 1e-9 and abs(a) <= TURN]
    if not fractional:
        return []
    quarter = math.pi / 4

    def like_pi(a: float) -> bool:  # 3.1416, 1.5708, 0.7854: a multiple of 45 degrees in radians
        k = round(a / quarter)
        return k != 0 and abs(a - k * quarter) < 2e-3 and abs(a - round(a)) > 1e-9

    within = all(abs(a) <= TURN for a in angles)
    if not (within or any(like_pi(a) for a in fractional)):
        return []
    given = ", ".join(f"{a:g}" for a in angles)
    if within:
        degrees = ", ".join(f"{math.degrees(a):.4g}" for a in angles)
        return [f"{where}: [{given}] looks like radians; rotation is in degrees: [{degrees}] {SILENCE}"]
    slips = [a for a in angles if like_pi(a)]
    said = ", ".join(f"{a:g} ({math.degrees(a):.4g} degrees)" for a in slips)
    verb = "looks" if len(slips) == 1 else "look"
    return [f"{where}: [{given}]: {said} {verb} like radians; rotation is in degrees {SILENCE}"]
