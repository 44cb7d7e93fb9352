"""``--noise FILE``: what the messages of each topic carry, for ``observa ros``.

robot_localization reads each message's covariance at run time; a
parameter file has none.  A small TOML gives them, a table per topic (the
topic as the parameter file names it)::

    ["odometry/gps"]
    position = 1.5            # σ of x y z, metres
    link = "gps_link"         # the frame the messages are in: a link of --urdf

    rate = 5                  # Hz: how often it publishes
    correlation_time = 60     # s: its error is a Gauss-Markov process, not white

    ["imu/data"]
    orientation = 0.01        # rad
    angular_velocity = 0.002  # rad/s
    linear_acceleration = 0.05
    yaw = 0.05                # one variable: overrides its family

Keys: a variable (``x`` ... ``az``), a family (``position``,
``orientation``, ``linear_velocity``, ``angular_velocity``,
``linear_acceleration``), ``sigma`` (every variable), ``link``, ``rate``
and ``correlation_time`` (the sensor keys of those names: robot_localization
takes each message when it arrives, and a parameter file says only the
node's ``frequency``, which is every input's rate where none is given).
σ are SI (m, rad, m/s, rad/s, m/s²), above zero, or a number and its unit
(``"0.5 deg"``, ``"5 Hz"``, ``"1 min"``, through Pint:
:mod:`observa.layout.quantities`).
"""

from __future__ import annotations

import math

from observa.errors import LayoutError
from observa.layout.ros.mapping import FAMILY_VARIABLES
from observa.layout.ros.params import UNITS, VARIABLES

#: A topic's timing keys, their SI unit and the largest value taken (the sensor keys' limits).
TIMING = {"rate": ("Hz", 1e4), "correlation_time": ("s", math.inf)}
KEYS = ("sigma", *FAMILY_VARIABLES, *VARIABLES, "link", *TIMING)


def read_noise(path) -> dict:
    """``{topic: {"sigma": {variable: σ}, "link": name or None, "rate": Hz or
    None, "correlation_time": s or None}}``; every problem of the file at once
    (:class:`~observa.errors.LayoutError`)."""
    from observa.layout.decoding import read_table

    return noise_from_table(read_table(path), str(path))


def noise_from_table(table: dict, source: str = "<noise>") -> dict:
    """:func:`read_noise` on a parsed table.

    >>> noise_from_table({"imu/data": {"orientation": 0.01, "yaw": 0.05}})["imu/data"]["sigma"]["yaw"]
    0.05
    >>> noise_from_table({"gps": {"position": 1.5, "rate": 5}})["gps"]["rate"]
    5.0
    """
    from observa.vocabulary import did_you_mean

    problems, out = [], {}
    for topic, entry in table.items():
        where = f"{source}: {topic}"
        if not isinstance(entry, dict):
            problems.append(f"{where}: expected a table of σ per variable (e.g. [\"{topic}\"] then position = 0.1), "
                            f"got {type(entry).__name__}")  # fmt: skip
            continue
        sigma, link, timing = {}, None, dict.fromkeys(TIMING)
        order = sorted(entry, key=lambda k: 0 if k == "sigma" else 1 if k in FAMILY_VARIABLES else 2)
        for key in order:  # general first: a variable overrides its family, a family the whole
            value = entry[key]
            if key not in KEYS:
                problems.append(f"{where}.{key}: unknown key{did_you_mean(key, KEYS)}")
                continue
            if key == "link":
                if isinstance(value, str) and value:
                    link = value
                else:
                    problems.append(f"{where}.link: expected the name of a URDF link")
                continue
            if key in TIMING:
                timing[key] = _timing(value, key, f"{where}.{key}", problems)
                continue
            names = VARIABLES if key == "sigma" else FAMILY_VARIABLES.get(key, (key,))
            if isinstance(value, str) and len({UNITS[v] for v in names}) == 1:  # "0.5 deg": with its unit
                from observa.layout.quantities import si_value

                try:
                    value = si_value(value, UNITS[names[0]])[0]
                except ValueError as exc:
                    problems.append(f"{where}.{key}: {exc}")
                    continue
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                    or value <= 0:
                problems.append(f"{where}.{key}: expected a σ above zero (SI units), got {value!r}")
                continue
            sigma.update({v: float(value) for v in names})
        out[topic] = {"sigma": sigma, "link": link, **timing}
    if problems:
        raise LayoutError(problems)
    return out


def _timing(value, key: str, where: str, problems: list) -> float | None:
    """A topic's ``rate`` (Hz) or ``correlation_time`` (s): a number above zero, or one with its unit."""
    unit, top = TIMING[key]
    if isinstance(value, str):
        from observa.layout.quantities import si_value

        try:
            value = si_value(value, unit)[0]
        except ValueError as exc:
            what, example = ("a rate", "5 Hz") if key == "rate" else ("a time", "60 s")
            wrong = f"{value!r} is not {what}, as \"{example}\""
            problems.append(f"{where}: {wrong if ' is not a σ in ' in str(exc) else exc}")
            return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 < value <= top:
        problems.append(f"{where}: expected {'a rate in Hz' if key == 'rate' else 'seconds'} above 0"
                        + (f" and at most {top:g}" if top < math.inf else "") + f", got {value!r}")  # fmt: skip
        return None
    return float(value)
