"""A noise key written with a datasheet's units (``"0.15 deg/sqrt(h)"``,
``"150 ug/sqrt(Hz)"``, ``"10 deg/h"``) read into SI through Pint (the
``units`` extra), and a Kalibr ``imu.yaml`` read as noise (``noise_from``).

The text is a number and a unit: the number is read as a float, the unit
by Pint's unit parser (so ``"1/50 s"`` is refused: nothing is computed).
``sqrt(X)`` and ``√X`` are ``X**0.5``; for an acceleration ``g``, ``mg``,
``ug``, ``µg`` are standard gravity (9.80665 m/s²), not grams; for a
magnetic field ``G``, ``mG`` are gauss (1e-4 T).  What a key means fixes
its unit: ``noise`` and ``bias_sigma`` are in the reading's unit,
``noise_density`` per √Hz, ``bias_random_walk`` per √s; a unit of another
dimension is refused with the key that takes it (an angle random walk in
deg/√h is a ``noise_density``).

A Kalibr file's ``accelerometer_noise_density``, ``gyroscope_noise_density``
(continuous-time densities: σ per reading = density · √rate) with its
``update_rate``, and ``accelerometer_random_walk``,
``gyroscope_random_walk`` (a bias's drift per √s) fill the keys a sensor
of the kind that declares them (``SensorKind.kalibr``) does not give.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache

_QUANTITY = re.compile(r"\s*([-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?)\s*(\S.*?)\s*\Z")
#: What a key's value is, against the reading's unit.
POWERS = {"reading": 0.0, "density": 0.5, "walk": -0.5}  # times s**power
KALIBR_KEYS = ("accelerometer_noise_density", "accelerometer_random_walk", "gyroscope_noise_density",
               "gyroscope_random_walk", "update_rate", "rostopic", "model", "time_offset")  # fmt: skip
#: The SI unit texts observa's kinds read in, as Pint writes them.
SI = {"m": "meter", "m/s": "meter/second", "m/s²": "meter/second**2", "rad": "radian", "rad/s": "radian/second",
      "T": "tesla", "1": "dimensionless", "Hz": "hertz", "s": "second"}  # fmt: skip


@lru_cache(maxsize=1)
def registry():
    try:
        import pint
    except ImportError:
        return None
    u = pint.UnitRegistry(cache_folder=":auto:")  # its definitions parsed once per machine
    u.define("gee = 9.80665 meter / second ** 2")  # g in an accelerometer's datasheet
    u.define("gauss_field = 1e-4 tesla")  # G in a magnetometer's: Pint's gauss is CGS-Gaussian
    return u


def si_value(text: str, unit: str, meaning: str = "reading") -> tuple[float, str]:
    """``(value, shown)``: ``text`` in observa's SI unit for a key of that
    ``meaning`` (:data:`POWERS`) of a reading in ``unit``; ``shown`` is the
    conversion as a sentence.  Raises ValueError with what to write.

    >>> round(si_value("150 ug/sqrt(Hz)", "m/s²", "density")[0], 8)
    0.001471
    >>> round(si_value("10 deg/h", "rad/s")[0], 12)
    4.8481368e-05
    """
    u = registry()
    if u is None:
        raise ValueError(f"{text!r}: a value with units needs Pint: pip install 'observa-sensors[units]' (or give "
                         "the number in SI units)")  # fmt: skip
    m = _QUANTITY.match(text)
    if not m or re.match(r"[/*^+-]", m.group(2)):  # "1/50 s": arithmetic, not a number and a unit
        raise ValueError(f"{text!r}: expected a number and a unit, as \"0.15 deg/sqrt(h)\" (nothing is computed)")
    number, units = float(m.group(1)), m.group(2)
    if not math.isfinite(number):
        raise ValueError(f"{text!r}: not a finite number")
    written = re.sub(r"sqrt\(([^()]+)\)", r"(\1)**0.5", units)
    written = re.sub(r"√\s*\(?([A-Za-z]+)\)?", r"(\1)**0.5", written).replace("°", "degree")
    if unit == "m/s²":
        written = re.sub(r"(?<![A-Za-z_])(m|u|µ|n|)g(?![A-Za-z_])", r"\1gee", written)
    if unit == "T":
        written = re.sub(r"(?<![A-Za-z_])(m|u|µ|)G(?![A-Za-z_])", r"\1gauss_field", written)
    import pint

    try:
        given = u.parse_units(written)
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError) as exc:
        raise ValueError(f"{text!r}: {units!r} is not a unit Pint knows ({type(exc).__name__})") from None
    power = POWERS[meaning]
    target = u.parse_units(SI[unit]) * u.second ** power
    try:
        value = (number * given).to(target).magnitude
    except pint.errors.DimensionalityError:
        hint = _other_meaning(u, number * given, unit, meaning)
        raise ValueError(f"{text!r} is not {_described(unit, meaning)}{hint}") from None
    shown = f"{text!r} read as {value:.6g} {_described(unit, meaning, short=True)}"
    return float(value), shown


def _described(unit: str, meaning: str, short: bool = False) -> str:
    per = {"reading": "", "density": "/√Hz", "walk": "/√s"}[meaning]
    if short:
        return f"{unit}{per}"
    what = {"reading": "a σ in", "density": "a noise density in", "walk": "a random walk in"}[meaning]
    return f"{what} {unit}{per}"


def _other_meaning(u, quantity, unit: str, meaning: str) -> str:
    keys = {"reading": "noise or bias_sigma", "density": "noise_density", "walk": "bias_random_walk"}
    for other, power in POWERS.items():
        if other != meaning:
            try:
                quantity.to(u.parse_units(SI[unit]) * u.second ** power)
                return f": it is {_described(unit, other)}, which {keys[other]} takes"
            except Exception:  # noqa: BLE001 (Pint's dimensionality errors: not this meaning either)
                continue
    return f" (the reading is in {unit})"


def read_kalibr(path) -> dict:
    """A Kalibr ``imu.yaml`` (flat, or under ``imu0:``) as ``{key: number}``;
    raises ValueError naming the key."""
    from observa.layout.decoding import read_text
    from observa.layout.ros.yamltext import YamlRefused, load

    try:
        root, problems = load(read_text(path, "a Kalibr imu.yaml"))
    except YamlRefused as exc:
        raise ValueError(f"line {exc.line}: {exc.message}") from None
    if problems:
        raise ValueError(f"line {problems[0].line}: {problems[0].message}")
    table = root.plain() if root is not None and root.is_map else None
    if isinstance(table, dict) and len(table) == 1 and isinstance(next(iter(table.values())), dict):
        table = next(iter(table.values()))  # imu0: {...}
    if not isinstance(table, dict):
        raise ValueError("expected Kalibr's keys (accelerometer_noise_density, ..., update_rate)")
    out = {}
    for key, value in table.items():
        if key not in KALIBR_KEYS:
            from observa.vocabulary import did_you_mean

            raise ValueError(f"{key}: not a Kalibr imu.yaml key{did_you_mean(key, KALIBR_KEYS)}")
        if key in ("rostopic", "model"):
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
            raise ValueError(f"{key}: expected a number at least 0, got {value!r}")
        out[key] = float(value)
    if "update_rate" in out and not out["update_rate"] > 0:
        raise ValueError("update_rate: expected a rate above 0 Hz")
    return out
