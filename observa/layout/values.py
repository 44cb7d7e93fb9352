"""The value objects a layout file becomes: frozen, and valid once built.

A :class:`Layout` holds its :class:`Sensor` objects, its
:class:`Requirements` (``observa check``) and its :class:`Mounting`
(``observa suggest``).  :mod:`observa.layout.checking` builds them from a
file's tables, every problem at once; these constructors refuse what no
table could mean.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field

from observa.seeds import SEED
from observa.sensors import REGISTRY
from observa.vocabulary import FRAMES

#: The motion model's defaults: the random walks of a (m/s² per √s) and
#: alpha (rad/s² per √s), and the sample rate (Hz) that noise densities assume.
DEFAULT_MODEL = {"rate": 100.0, "a_random_walk": 2.0, "alpha_random_walk": 2.0}
#: What ``tier`` may require of the dynamic view's ``observable`` states
#: (``never`` is no requirement).
REQUIRED_TIERS = ("any_motion", "smooth_motion")
DEFAULT_GRAVITY = 9.80665

#: A position coordinate: a number (metres) or the name of a symbol.
Coordinate = float | str


def symbol_value(name: str) -> float:
    """The value a position symbol takes at "the layout's numbers".

    Seeded by the name alone, so that reordering sensors changes nothing:
    like the seed page's "4 random locations", but reproducible.

    >>> symbol_value("px_acc1") == symbol_value("px_acc1")
    True
    >>> -1.0 <= symbol_value("px_acc1") <= 1.0
    True
    """
    return random.Random(f"{SEED}:{name}").uniform(-1.0, 1.0)


@dataclass(frozen=True)
class Sensor:
    """One sensor of a layout, validated.

    ``position`` holds floats and symbol names; ``rotation`` is the mounting
    rotation in degrees (roll, pitch, yaw: sensor frame to body frame);
    ``axes`` the measured axes of a triaxial kind (``("",)`` for a scalar).
    """

    type: str
    name: str
    position: tuple = (0.0, 0.0, 0.0)
    rotation: tuple = (0.0, 0.0, 0.0)
    axes: tuple = ("x", "y", "z")
    noise: float | None = None
    bias: bool = False
    options: tuple = ()  # ((key, value), ...): the kind's own keys, sorted by key
    #: The name of the ``[[sensors]]`` table this sensor is a part of, when
    #: its kind made several of one (a Janus DVL's beams); "" for a table of its own.
    instrument: str = ""

    def __post_init__(self):
        kind = REGISTRY.get(self.type)
        if kind is None:
            raise ValueError(f"unknown sensor type {self.type!r}")
        if len(self.position) != 3 or len(self.rotation) != 3:
            raise ValueError("position and rotation take three values")
        if not kind.selectable_axes and self.axes != kind.row_labels(dict(self.options)):
            raise ValueError(f"a {self.type} always reads axes {kind.row_labels(dict(self.options))}")
        if self.noise is not None and not self.noise >= 0:
            raise ValueError("noise must be a non-negative number")

    @property
    def unit(self) -> str:
        """The instrument it belongs to, which fails, is bought and is removed
        as a whole: its table's name (a DVL for each of its beams)."""
        return self.instrument or self.name

    @property
    def noise_sd(self) -> float:
        """The layout's noise, or the kind's default when it gives none."""
        return self.noise if self.noise is not None else REGISTRY[self.type].noise

    def option(self, key: str, default=None):
        """The value of one of the kind's own keys (``field`` of a magnetometer)."""
        return dict(self.options).get(key, default)

    @property
    def field(self) -> tuple | None:
        """A magnetometer's world field, tesla."""
        return self.option("field")

    @property
    def symbols(self) -> tuple:
        """Names of the symbols in this sensor's position, in order."""
        return tuple(c for c in self.position if isinstance(c, str))

    def numeric_position(self, symbol_values: dict | None = None) -> list:
        """The position in metres: symbols at ``symbol_values`` or else at
        :func:`symbol_value`.

        >>> Sensor("accelerometer", "a1", position=(0.5, "py_a1", 0.0)).numeric_position({"py_a1": 0.25})
        [0.5, 0.25, 0.0]
        """
        symbol_values = symbol_values or {}
        return [symbol_values.get(c, symbol_value(c)) if isinstance(c, str) else c for c in self.position]


@dataclass(frozen=True)
class Requirements:
    """``[requirements]``: what ``observa check`` holds a layout to.

    ``observable`` states must be observable in ``view`` (in the dynamic
    view at least at ``tier``), and still after losing any ``redundancy``
    sensors.  ``max_sigma`` bounds σ per state as written in the file (SI
    units, angles in degrees): on the view's bound of one set of readings,
    or, with ``duration``, at the end of that many seconds of ``motion``.
    """

    view: str = "local"
    observable: tuple = ()
    tier: str = "any_motion"
    redundancy: int = 0
    max_sigma: tuple = ()  # ((state, bound), ...)
    duration: float | None = None
    motion: str = "excite"

    def __post_init__(self):
        if self.tier not in REQUIRED_TIERS:
            raise ValueError(f"tier must be one of {REQUIRED_TIERS}")
        if self.redundancy < 0:
            raise ValueError("redundancy must be a whole number >= 0")


@dataclass(frozen=True)
class Mounting:
    """``[mounting]``: where ``observa suggest`` may place new sensors."""

    box: tuple | None = None  # (min xyz, max xyz)
    points: tuple = ()


@dataclass(frozen=True)
class Envelope:
    """``[motion]``: what the vehicle's motion is held to (exact constraints).

    ``planar``: it moves in the plane z = 0, level (robot_localization's
    ``two_d_mode``): ``p_z v_z a_z roll pitch w_x w_y alpha_x alpha_y`` are
    zero.  ``nonholonomic``: it moves along its own x axis only (a wheeled
    robot that neither slips nor skids): no lateral or vertical body velocity.
    """

    planar: bool = False
    nonholonomic: bool = False

    def __bool__(self) -> bool:
        return self.planar or self.nonholonomic


@dataclass(frozen=True)
class Layout:
    """A whole layout file, validated."""

    sensors: tuple
    name: str = ""
    frame: str = "FLU"
    gravity: float = DEFAULT_GRAVITY
    centripetal: str = "full"
    rate: float = DEFAULT_MODEL["rate"]  # Hz: the filter's step, and how often a sensor without a rate reads
    a_random_walk: float = DEFAULT_MODEL["a_random_walk"]  # m/s² per √s
    alpha_random_walk: float = DEFAULT_MODEL["alpha_random_walk"]  # rad/s² per √s
    source: str = "<layout>"
    #: ``[prior]``: ``((state, σ at the start), ...)`` as written (SI, angles
    #: in degrees); every other state keeps the filter's default prior.
    prior: tuple = ()
    requirements: Requirements | None = None
    mounting: Mounting | None = field(default=None)
    envelope: Envelope = field(default_factory=Envelope)  # [motion]
    #: Likely unit slips the reader noticed (a field in microtesla, a rotation
    #: in radians), one line each with its location; the CLI prints them.
    warnings: tuple = field(default=(), compare=False)
    #: How the reader read what it converted (a noise key with units, a Kalibr file), one line each.
    notes: tuple = field(default=(), compare=False)

    def __post_init__(self):
        if not self.sensors:
            raise ValueError("a layout needs at least one sensor")
        if self.frame not in FRAMES:
            raise ValueError(f"frame must be one of {FRAMES}")
        names = [s.name for s in self.sensors]
        if len(set(names)) != len(names):
            raise ValueError("sensor names must be unique")

    def at_rate(self, rate: float) -> "Layout":
        """This layout with ``[model] rate`` at ``rate`` (``--rate``): each
        sensor without a rate of its own then reads at it, and one that
        gives ``noise_density`` has its σ per reading converted at it."""
        from dataclasses import replace

        sensors = tuple(replace(s, noise=s.option("noise_density") * rate**0.5)
                        if s.option("noise_density") is not None and s.option("rate") is None else s
                        for s in self.sensors)  # fmt: skip
        return replace(self, rate=float(rate), sensors=sensors)

    @property
    def gravity_sign(self) -> int:
        from observa.model.kinematics import GRAVITY_SIGN

        return GRAVITY_SIGN[self.frame]

