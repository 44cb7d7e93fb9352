"""Layout keys a sensor kind declares: name, type of value, default, checks.

The layout reader (:mod:`observa.layout.reading`) knows how to read each
*form* of value (a number, three numbers, a list of axes, ...); a kind
lists the keys it takes as :class:`Key` objects, and the reader checks a
sensor table against exactly those.  ``type``, ``name`` and ``noise`` are
common to every kind; the keys below are shared by many.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

#: The forms of value the layout reader understands.
FORMS = ("number", "boolean", "triple", "position", "axes", "points", "table", "windows")


@dataclass(frozen=True)
class Key:
    """One layout key of a sensor kind.

    Attributes
    ----------
    name : str
        The key in the ``[[sensors]]`` table.
    form : str
        One of :data:`FORMS`: how the reader parses and checks the value.
    doc : str
        One line for ``observa sensors`` and the docs.
    default : object or callable
        The value when the key is absent; a callable takes the layout's
        frame (``"FLU"`` or ``"FRD"``).  ``None``: the Sensor's own default.
    required : bool
        A missing key is an error.
    limit : tuple (magnitude, unit), optional
        Larger magnitudes are refused as a likely unit mistake.
    check : callable, optional
        ``value -> message or None``: a further check of a parsed value.
    fields : tuple, optional
        For the ``table`` form: ``((field, form, doc), ...)``, each field a
        ``number``; every field is required.
    stores : str, optional
        Where the value is kept when not under its own name: a field of
        :class:`observa.layout.Sensor` or an option (an orientation's
        ``relative`` is its ``bias``: one offset state per reading).
    unit : str, optional
        For a ``number``: its SI unit (``"m"``, ``"rad/s"``; ``"reading"``:
        the kind's), so that a layout may write it with units
        (``"0.1 deg"``, :mod:`observa.layout.quantities`); ``meaning``:
        ``reading`` (a σ), ``density`` (per √Hz) or ``walk`` (per √s).
    """

    name: str
    form: str
    doc: str = ""
    default: object = None
    required: bool = False
    limit: tuple | None = None
    check: Callable | None = None
    fields: tuple = ()
    stores: str = ""
    unit: str = ""
    meaning: str = "reading"

    def __post_init__(self):
        if self.form not in FORMS:
            raise ValueError(f"key {self.name!r}: form {self.form!r} is not one of {FORMS}")

    @property
    def target(self) -> str:
        """The Sensor field or option name the value is kept under."""
        return self.stores or self.name

    def default_for(self, frame: str):
        return self.default(frame) if callable(self.default) else self.default


#: Magnitudes past these are unit mistakes (millimetres for metres, gauss
#: for tesla), and far enough past them floats overflow into a wrong answer.
POSITION_LIMIT = (1e4, "m")

POSITION = Key("position", "position", "metres, body frame; strings are symbols, \"generic\" fresh ones",
               required=True, limit=POSITION_LIMIT)  # fmt: skip
ROTATION = Key("rotation", "triple", "mounting rotation roll, pitch, yaw in degrees (sensor to body)")
AXES = Key("axes", "axes", "the measured axes, a subset of x, y, z")
BIAS = Key("bias", "boolean", "estimate a constant bias per measured axis")


def non_negative(value) -> str | None:
    """A :class:`Key` check: a σ or a drift may be zero, never below."""
    return f"must be at least 0, got {value:g}" if value < 0 else None


BIAS_SIGMA = Key("bias_sigma", "number", "turn-on uncertainty of the bias (σ, the reading's unit; with bias = true)",
                 check=non_negative, unit="reading")  # fmt: skip
BIAS_RANDOM_WALK = Key("bias_random_walk", "number",
                       "drift of the bias, the reading's unit per √s (Kalibr's *_random_walk; with bias = true)",
                       check=non_negative, unit="reading", meaning="walk")  # fmt: skip



def positive(value) -> str | None:
    """A :class:`Key` check: a rate, a time or a reach is above zero."""
    return f"must be positive, got {value:g}" if not value > 0 else None


#: When a sensor reads, and how its error is correlated: keys every kind
#: takes (with ``noise`` and ``noise_density``), read before its noise.
RATE = Key("rate", "number", "how often it reads, Hz (default [model] rate); noise_density is converted at it",
           limit=(1e4, "Hz"), check=positive)  # fmt: skip
AVAILABLE = Key("available", "windows",
                "when it reads: [[t0, t1], ...] seconds from the start (GNSS while surfaced); default always")
CORRELATION_TIME = Key("correlation_time", "number",
                       "its error a first-order Gauss-Markov process of this time constant, s (default white)",
                       check=positive)  # fmt: skip
TIMING = (RATE, AVAILABLE, CORRELATION_TIME)

#: Sensor attributes with a field of their own on :class:`observa.layout.Sensor`;
#: any other key a kind declares is kept in ``Sensor.options``.
SENSOR_FIELDS = ("position", "rotation", "axes", "bias")
