"""Reading a layout file (SPEC section 2) into frozen, self-checking objects.

Validation collects every problem in the file before it raises, each with
its location (``sub.toml: sensors[2].position: expected 3 numbers, got 2``),
and suggests the near miss for a mistyped key or type.  Text from the file
is never evaluated: a position entry becomes a symbol only if it is a plain
identifier, and the symbol is made by name, not parsed.
"""

from __future__ import annotations

import difflib
import math
import random
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from observa.errors import LayoutError
from observa.seeds import SEED
from observa.sensors import REGISTRY

IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
from observa.vocabulary import FRAMES, VIEWS  # noqa: E402
#: Shared sensor keys are read in this order, then a kind's own keys.
_KEY_ORDER = ("position", "rotation", "axes", "bias")
TOP_KEYS = ("name", "frame", "gravity", "units_checked", "urdf", "base_link", "model", "sensors", "requirements",
            "mounting")  # fmt: skip
MODEL_KEYS = ("centripetal", "rate", "a_random_walk", "alpha_random_walk")
#: The motion model's defaults: the random walks of a (m/s² per √s) and
#: alpha (rad/s² per √s), and the sample rate (Hz) that noise densities assume.
DEFAULT_MODEL = {"rate": 100.0, "a_random_walk": 2.0, "alpha_random_walk": 2.0}
REQUIREMENT_KEYS = ("view", "observable", "tier", "redundancy", "max_sigma", "duration", "motion")
#: What ``tier`` may require of the dynamic view's ``observable`` states
#: (``never`` is no requirement).
REQUIRED_TIERS = ("any_motion", "smooth_motion")
#: Seconds of simulated motion ``duration`` may ask for: past it the run
#: outgrows a CI job (the filter's check_size refuses far larger ones).
MAX_DURATION = (3600.0, "s")
MOUNTING_KEYS = ("box", "points")
DEFAULT_GRAVITY = 9.80665
# Magnitudes past these are unit mistakes (millimetres for metres, gauss
# for tesla), and far enough past them floats overflow into a wrong answer.
GRAVITY_LIMIT = (1e4, "m/s^2")
#: More sensors than any vehicle carries; past it the matrices (a column per
#: bias state, a row per axis) outgrow memory and time.
MAX_SENSORS = 1000
#: World frames, which ``frame`` (the body frame) is often confused with,
#: and the body frame that goes with each (SPEC section 1).
WORLD_FRAMES = {"ENU": ("an", "FLU", "x forward, y left, z up"), "NED": ("a", "FRD", "x forward, y right, z down")}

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
class Layout:
    """A whole layout file, validated."""

    sensors: tuple
    name: str = ""
    frame: str = "FLU"
    gravity: float = DEFAULT_GRAVITY
    centripetal: str = "full"
    rate: float = DEFAULT_MODEL["rate"]  # Hz: what noise_density is sampled at, unless a sensor says
    a_random_walk: float = DEFAULT_MODEL["a_random_walk"]  # m/s² per √s
    alpha_random_walk: float = DEFAULT_MODEL["alpha_random_walk"]  # rad/s² per √s
    source: str = "<layout>"
    requirements: Requirements | None = None
    mounting: Mounting | None = field(default=None)
    #: Likely unit slips the reader noticed (a field in microtesla, a rotation
    #: in radians), one line each with its location; the CLI prints them.
    warnings: tuple = field(default=(), compare=False)

    def __post_init__(self):
        if not self.sensors:
            raise ValueError("a layout needs at least one sensor")
        if self.frame not in FRAMES:
            raise ValueError(f"frame must be one of {FRAMES}")
        names = [s.name for s in self.sensors]
        if len(set(names)) != len(names):
            raise ValueError("sensor names must be unique")

    @property
    def gravity_sign(self) -> int:
        from observa.model.kinematics import GRAVITY_SIGN

        return GRAVITY_SIGN[self.frame]


# --------------------------------------------------------------------------
# Reading files


def load_layout(path: str | Path) -> Layout:
    """Read and validate a layout file.

    Raises
    ------
    LayoutError
        With every problem found, each prefixed by the file name.
    """
    return layout_from_dict(read_table(path), str(path))


def read_table(path: str | Path) -> dict:
    """A layout file's TOML, parsed but not yet checked (``observa resolve``
    rewrites it)."""
    source = str(path)
    try:
        raw = Path(path).read_bytes()
    except IsADirectoryError:
        raise LayoutError([f"{source}: is a directory, not a layout file"]) from None
    except FileNotFoundError:
        raise LayoutError([f"{source}: no such file"]) from None
    except OSError as exc:
        raise LayoutError([f"{source}: cannot read: {exc.strerror or exc}"]) from None
    text = _decode(raw, source)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise LayoutError([f"{source}: TOML syntax error: {exc}"]) from None
    return data


#: Byte-order marks of encodings a text editor may save a layout in, longest first.
_BOMS = (
    (b"\x00\x00\xfe\xff", "UTF-32"),
    (b"\xff\xfe\x00\x00", "UTF-32"),
    (b"\xfe\xff", "UTF-16"),
    (b"\xff\xfe", "UTF-16"),
)


def _decode(raw: bytes, source: str) -> str:
    """The text of a layout file: UTF-8, with or without a byte-order mark
    (Windows editors write one).  Another encoding is named, so that the fix
    (save it as UTF-8) is in the message."""
    for bom, name in _BOMS:
        if raw.startswith(bom):
            raise LayoutError([f"{source}: looks like {name} (it starts with a {name} byte-order mark); "
                               "save it as UTF-8"])  # fmt: skip
    if b"\x00" in raw:
        wide = _utf16_without_bom(raw)
        if wide:
            raise LayoutError([f"{source}: looks like UTF-16 ({wide}-endian, without a byte-order mark); "
                               "save it as UTF-8"])  # fmt: skip
        raise LayoutError([f"{source}: not a text file (NUL byte at offset {raw.index(0)})"])
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        column = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        where = f"byte 0x{raw[exc.start]:02x} at line {line}, column {column}"
        raise LayoutError([f"{source}: not UTF-8 text ({where}); looks like {_legacy_encoding(raw)}: "
                           "save it as UTF-8"]) from None  # fmt: skip


def _utf16_without_bom(raw: bytes) -> str | None:
    """``"little"`` or ``"big"`` (endian UTF-16) when the NUL bytes sit at every other
    offset, as ASCII text in UTF-16 does; else None (a binary file)."""
    if len(raw) < 2:
        return None
    even, odd = raw[0::2], raw[1::2]
    for nuls, text, codec, order in ((odd, even, "utf-16-le", "little"), (even, odd, "utf-16-be", "big")):
        if nuls.count(0) >= 0.9 * len(nuls) and text.count(0) <= 0.1 * len(text):
            try:
                raw.decode(codec)
            except UnicodeDecodeError:
                continue
            return order
    return None


def _legacy_encoding(raw: bytes) -> str:
    """A guess at the 8-bit encoding of text that is not UTF-8."""
    if any(0x80 <= b <= 0x9F for b in raw):
        return "Windows-1252 (or another 8-bit encoding)"
    return "Latin-1 or Windows-1252 (or another 8-bit encoding)"


def layout_from_dict(data: dict, source: str = "<layout>", urdf: bytes | None = None) -> Layout:
    """Validate an already-parsed layout table (as ``tomllib`` returns it).

    A relative ``urdf`` is read from the folder of ``source``, unless
    ``urdf`` gives its content (another version of the file)."""
    checker = _Checker(source, urdf)
    layout = checker.layout(data)
    if checker.problems:
        raise LayoutError(checker.problems)
    return layout


class _Checker:
    """Walks a parsed layout, collecting problems instead of stopping at the first."""

    def __init__(self, source: str, urdf: bytes | None = None):
        self.source = source
        self.urdf_content = urdf
        self.problems: list[str] = []
        self.model_rate = DEFAULT_MODEL["rate"]  # [model] rate, once read
        self.robot = _NO_URDF  # the URDF poses come from; None once it failed
        self.base_link = ""
        self.linked_sensors = 0

    def fail(self, where: str, message: str) -> None:
        self.problems.append(f"{self.source}: {where}: {message}" if where else f"{self.source}: {message}")

    def unknown_keys(self, table: dict, allowed, where: str, what: str = "key") -> None:
        for key in table:
            if key not in allowed:
                hint = difflib.get_close_matches(key, list(allowed), n=1, cutoff=0.6)
                extra = f"; did you mean {hint[0]!r}?" if hint else f"; allowed: {', '.join(allowed)}"
                self.fail(_join(where, key), f"unknown {what}{extra}")

    # -- scalars -------------------------------------------------------------

    def number(self, value, where: str, *, minimum: float | None = None, positive=False, limit=None):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(where, f"expected a number, got {_describe(value)}")
            return None
        value = float(value)
        if not math.isfinite(value):
            self.fail(where, f"expected a finite number, got {value}")
            return None
        if positive and not value > 0:
            self.fail(where, f"must be positive, got {value:g}")
            return None
        if minimum is not None and value < minimum:
            self.fail(where, f"must be at least {minimum:g}, got {value:g}")
            return None
        if limit is not None and abs(value) > limit[0]:
            self.fail(where, f"{value:g} is beyond {limit[0]:g} {limit[1]}; is the unit right?")
            return None
        return value

    def choice(self, value, options, where: str):
        if not isinstance(value, str):
            self.fail(where, f"expected one of {', '.join(map(repr, options))}, got {_describe(value)}")
            return None
        if value not in options:
            hint = difflib.get_close_matches(value, list(options), n=1, cutoff=0.5)
            extra = f"; did you mean {hint[0]!r}?" if hint else ""
            self.fail(where, f"{value!r} is not one of {', '.join(map(repr, options))}{extra}")
            return None
        return value

    def boolean(self, value, where: str):
        if not isinstance(value, bool):
            self.fail(where, f"expected true or false, got {_describe(value)}")
            return None
        return value

    def triple(self, value, where: str, *, symbols=False, limit=None, sensor: str = ""):
        """Three numbers (or identifier strings when ``symbols``, for the
        position of the sensor named ``sensor``)."""
        what = "3 numbers or symbol names" if symbols else "3 numbers"
        if not isinstance(value, list):
            self.fail(where, f"expected {what}, got {_describe(value)}")
            return None
        if len(value) != 3:
            self.fail(where, f"expected {what}, got {len(value)}")
            return None
        out = []
        for i, item in enumerate(value):
            if symbols and isinstance(item, str):
                if IDENTIFIER.match(item):
                    taken = _reserved(item)
                    if taken:
                        self.fail(f"{where}[{i}]", f"{item!r} {taken}; {_another_name(sensor, i)}")
                        out.append(None)
                    else:
                        out.append(item)
                else:
                    self.fail(
                        f"{where}[{i}]",
                        f"{item!r} is not a plain identifier (a symbol is a name such as "
                        "'px1'; expressions are never evaluated)",
                    )
                    out.append(None)
            else:
                out.append(self.number(item, f"{where}[{i}]", limit=limit))
        return None if None in out else tuple(out)

    # -- tables --------------------------------------------------------------

    def layout(self, data: dict) -> Layout | None:
        self.unknown_keys(data, TOP_KEYS, "")
        kwargs = {}
        if "name" in data:
            if isinstance(data["name"], str):
                kwargs["name"] = data["name"]
            else:
                self.fail("name", f"expected a string, got {_describe(data['name'])}")
        frame = self.frame(data["frame"]) if "frame" in data else "FLU"
        units_checked = False
        if "units_checked" in data:
            units_checked = self.boolean(data["units_checked"], "units_checked")
        if "gravity" in data:
            kwargs["gravity"] = self.number(data["gravity"], "gravity", minimum=0.0, limit=GRAVITY_LIMIT)
        if "model" in data:
            model = data["model"]
            if not isinstance(model, dict):
                self.fail("model", f"expected a table, got {_describe(model)}")
            else:
                self.unknown_keys(model, MODEL_KEYS, "model")
                if "centripetal" in model:
                    from observa.model.symbols import CENTRIPETAL_MODELS

                    kwargs["centripetal"] = self.choice(
                        model["centripetal"], CENTRIPETAL_MODELS, "model.centripetal"
                    )
                for key in DEFAULT_MODEL:
                    if key in model:
                        kwargs[key] = self.number(model[key], f"model.{key}", positive=key == "rate",
                                                  minimum=0.0, limit=(1e6, "Hz" if key == "rate" else "per √s"))
        self.model_rate = kwargs.get("rate") or DEFAULT_MODEL["rate"]
        self.robot = self.urdf(data)
        sensors = self.sensors(data.get("sensors"), frame or "FLU")
        if self.robot not in (None, _NO_URDF) and not self.linked_sensors and sensors:
            self.fail("urdf", 'no sensor names a link; give a sensor link = "..." or remove urdf and base_link')
        requirements = self.requirements(data["requirements"]) if "requirements" in data else None
        mounting = self.mounting(data["mounting"]) if "mounting" in data else None
        if self.problems or frame is None or None in kwargs.values():
            return None
        return Layout(
            sensors=sensors,
            frame=frame,
            source=self.source,
            requirements=requirements,
            mounting=mounting,
            warnings=() if units_checked else self.unit_warnings(data.get("sensors"), sensors),
            **kwargs,
        )

    def frame(self, value) -> str | None:
        """``frame`` is the body frame; a world frame's name gets the body frame that goes with it."""
        if isinstance(value, str) and value.upper() in WORLD_FRAMES:
            article, body, axes = WORLD_FRAMES[value.upper()]
            self.fail("frame", f"{value!r} names a world frame, and frame is the body frame: {article} "
                               f"{value.upper()} world goes with frame = \"{body}\" ({axes})")  # fmt: skip
            return None
        if isinstance(value, str) and value not in FRAMES and value.upper() in FRAMES:
            self.fail("frame", f"{value!r} is not one of {', '.join(map(repr, FRAMES))}; "
                               f"did you mean {value.upper()!r}?")  # fmt: skip
            return None
        return self.choice(value, FRAMES, "frame")

    def urdf(self, data: dict):
        """``urdf`` and ``base_link``: the :class:`observa.layout.urdf.Robot`
        sensors' links are found in, ``_NO_URDF``, or None after a problem."""
        from observa.layout.urdf import UrdfProblem, parse_urdf, read_urdf

        if "urdf" not in data:
            if "base_link" in data:
                self.fail("base_link", 'base_link names a link of a URDF: give urdf = "robot.urdf" too')
                return None
            return _NO_URDF
        name, base = data["urdf"], data.get("base_link")
        if not isinstance(name, str) or not name:
            self.fail("urdf", f"expected the path of a URDF file, got {_describe(name)}")
            return None
        if base is None:
            self.fail("urdf", 'give base_link = "..." too: the link whose frame is the body frame')
            return None
        if not isinstance(base, str) or not base:
            self.fail("base_link", f"expected the name of a URDF link, got {_describe(base)}")
            return None
        try:
            if self.urdf_content is not None:
                robot = parse_urdf(self.urdf_content, name)
            else:
                robot = read_urdf(Path(self.source).parent / name, name)
        except UrdfProblem as exc:
            for problem in exc.problems:
                self.fail("urdf", problem)
            return None
        try:
            robot.check_link(base, "base_link")
        except UrdfProblem as exc:
            self.fail("base_link", str(exc))
            return None
        self.base_link = base
        return robot

    def linked(self, table: dict, where: str, kind, name) -> dict:
        """A sensor table whose ``link`` became ``position`` and ``rotation``
        (those of them the kind takes) from the URDF's fixed joints."""
        from observa.layout.urdf import UrdfProblem

        at = _join(where, "link")
        link = table["link"]
        out = {k: v for k, v in table.items() if k != "link"}
        takes = [k for k in ("position", "rotation") if k in kind.key_names]
        given = [k for k in ("position", "rotation") if k in table]
        self.linked_sensors += 1
        if given:
            self.fail(where, f"sensor {name!r}: give link (its pose from the URDF) or {' and '.join(given)}, not both")
            return out
        if not takes:
            self.fail(at, f"sensor {name!r}: {_article(kind.name)} reads the same anywhere and in any "
                          "orientation, so it takes no pose from a link; remove 'link'")  # fmt: skip
            return out
        pose = None
        if not isinstance(link, str) or not link:
            self.fail(at, f"expected the name of a URDF link, got {_describe(link)}")
        elif self.robot is _NO_URDF:
            self.fail(at, f"sensor {name!r} names link {link!r}, but the layout names no URDF: "
                          'add urdf = "robot.urdf" and base_link = "base_link" at the top')  # fmt: skip
        elif self.robot is not None:  # else the URDF's problem is reported once, at urdf
            try:
                pose = self.robot.pose(link, self.base_link)
            except UrdfProblem as exc:
                self.fail(at, f"sensor {name!r}: {exc}")
        for key, value in zip(("position", "rotation"), pose or ((0.0, 0.0, 0.0),) * 2):
            if key in takes:  # zeros after a problem: the other keys are still checked, the sensor is not made
                out[key] = list(value)
        return out

    def unit_warnings(self, tables: list, sensors: tuple) -> tuple:
        """Values that read like another unit: a field in microtesla or gauss,
        a rotation in radians, positions in millimetres."""
        from observa.layout.units import unit_warnings

        return tuple(f"{self.source}: {line}" for line in unit_warnings(tables, sensors))

    def sensors(self, tables, frame: str) -> tuple:
        if tables is None:
            self.fail("sensors", "no sensors: add at least one [[sensors]] table")
            return ()
        if not isinstance(tables, list) or not all(isinstance(t, dict) for t in tables):
            self.fail("sensors", f"expected an array of tables ([[sensors]]), got {_describe(tables)}")
            return ()
        if not tables:
            self.fail("sensors", "no sensors: add at least one [[sensors]] table")
            return ()
        if len(tables) > MAX_SENSORS:
            self.fail("sensors", f"{len(tables)} sensors; a layout takes at most {MAX_SENSORS} "
                                 "(its matrices grow with every sensor)")  # fmt: skip
            return ()
        out, seen, counts = [], {}, {}
        for i, table in enumerate(tables):
            sensor = self.sensor(table, f"sensors[{i}]", frame, counts)
            if sensor is None:
                continue
            kind = REGISTRY[sensor.type]
            # a kind may stand for several sensors (a Janus DVL: one reading per beam)
            try:
                parts = kind.expand(sensor) if kind.expand is not None else (sensor,)
            except ValueError as exc:  # the kind's own word on a combination of keys
                self.fail(f"sensors[{i}]", str(exc))
                continue
            for part in parts:
                if part.name in seen:
                    self.fail(
                        f"sensors[{i}].name",
                        f"duplicate sensor name {part.name!r} (also sensors[{seen[part.name]}])",
                    )
                seen.setdefault(part.name, i)
                out.append((i, part))
        self.bias_symbols(out)
        return tuple(sensor for _, sensor in out)

    def bias_symbols(self, indexed: list) -> None:
        """A position symbol may not be named like one of this layout's bias states."""
        from observa.model.symbols import bias_state

        biases = {bias_state(s.name, a) for _, s in indexed for a in s.axes}
        for i, sensor in indexed:
            for j, c in enumerate(sensor.position):
                if isinstance(c, str) and c in biases:
                    self.fail(f"sensors[{i}].position[{j}]",
                              f"{c!r} is the name of a bias state; {_another_name(sensor.name, j)}")  # fmt: skip

    def sensor(self, table: dict, where: str, frame: str, counts: dict) -> Sensor | None:
        before = len(self.problems)
        if "type" not in table:
            near = difflib.get_close_matches("type", [k for k in table if isinstance(k, str)], n=1, cutoff=0.5)
            if near:
                self.fail(_join(where, near[0]), f"unknown key; did you mean 'type'? (one of: {', '.join(REGISTRY)})")
            else:
                self.fail(where, "missing key 'type' (one of: " + ", ".join(REGISTRY) + ")")
            return None
        kind_name = table["type"]
        if not isinstance(kind_name, str) or kind_name not in REGISTRY:
            hint = (
                difflib.get_close_matches(kind_name, list(REGISTRY), n=1, cutoff=0.5)
                if isinstance(kind_name, str)
                else []
            )
            extra = f"; did you mean {hint[0]!r}?" if hint else f"; known types: {', '.join(REGISTRY)}"
            self.fail(_join(where, "type"), f"unknown sensor type {kind_name!r}{extra}")
            return None
        kind = REGISTRY[kind_name]
        if "link" in table:
            table = self.linked(table, where, kind, table.get("name", f"{kind_name}{counts.get(kind_name, 0) + 1}"))
        for key in table:
            if key in kind.allowed_keys:
                continue
            if key == "position":
                self.fail(
                    _join(where, key),
                    f"{_article(kind_name)} reads the same anywhere on a rigid body; remove 'position'",
                )
            else:
                self.unknown_keys({key: None}, kind.allowed_keys, where, f"key for {_article(kind_name)}")
        counts[kind_name] = counts.get(kind_name, 0) + 1
        kwargs: dict = {"type": kind_name}
        name = table.get("name", f"{kind_name}{counts[kind_name]}")
        if not isinstance(name, str) or not IDENTIFIER.match(name):
            self.fail(
                _join(where, "name"),
                f"expected a plain identifier (letters, digits, '_'), got {_describe(name)}",
            )
        kwargs["name"] = name
        options = {}
        # shared keys first, in a fixed order, so that messages come in the order of a table
        ordered = sorted(kind.keys, key=lambda k: _KEY_ORDER.index(k.name) if k.name in _KEY_ORDER else 99)
        for key in [k for k in ordered if k.name in _KEY_ORDER[:3]]:
            self.sensor_key(key, table, where, name, kind_name, frame, kwargs, options)
        self.sensor_noise(table, where, kwargs, options)
        for key in [k for k in ordered if k.name not in _KEY_ORDER[:3]]:
            self.sensor_key(key, table, where, name, kind_name, frame, kwargs, options)
        for key in ("bias_sigma", "bias_random_walk"):
            if key in options and not kwargs.get("bias"):
                self.fail(_join(where, key), f"{key} describes the bias: it needs bias = true")
        kwargs["options"] = tuple(sorted(options.items()))
        if not kind.selectable_axes:
            kwargs["axes"] = kind.row_labels(options)
        if len(self.problems) > before:
            return None
        return Sensor(**kwargs)

    def sensor_noise(self, table, where, kwargs, options) -> None:
        """``noise`` (σ per sample) or ``noise_density`` (per √Hz) at ``rate``
        (Hz, default the layout's ``[model] rate``): σ = density·√rate."""
        if "noise" in table and "noise_density" in table:
            self.fail(where, "give noise (σ per sample) or noise_density (per √Hz), not both")
            return
        if "rate" in table and "noise_density" not in table:
            self.fail(_join(where, "rate"), "rate is the sample rate of noise_density; give noise_density too")
            return
        if "noise" in table:
            kwargs["noise"] = self.number(table["noise"], _join(where, "noise"), minimum=0.0)
        elif "noise_density" in table:
            density = self.number(table["noise_density"], _join(where, "noise_density"), minimum=0.0)
            rate = self.model_rate
            if "rate" in table:
                rate = self.number(table["rate"], _join(where, "rate"), positive=True, limit=(1e6, "Hz"))
            if density is not None and rate is not None:
                kwargs["noise"] = density * rate**0.5
                options["noise_density"], options["rate"] = density, rate
            else:
                kwargs["noise"] = None

    def sensor_key(self, key, table, where, name, kind_name, frame, kwargs, options) -> None:
        """Read one key a kind declares (:class:`observa.sensors.keys.Key`)."""
        from observa.sensors.keys import SENSOR_FIELDS

        target = kwargs if key.name in SENSOR_FIELDS else options
        at = _join(where, key.name)
        if key.name not in table:
            if key.required:
                why = f" ({_article(kind_name)}'s reading depends on its point)" if key.form == "position" else ""
                self.fail(where, f"missing key {key.name!r}{why}")
            elif key.default is not None:
                target[key.name] = key.default_for(frame)
            return
        value = table[key.name]
        if key.form == "position":
            if value == "generic":
                target[key.name] = tuple(f"p{axis}_{name}" for axis in "xyz")
                return
            parsed = self.triple(value, at, symbols=True, limit=key.limit, sensor=name)
        elif key.form == "triple":
            parsed = self.triple(value, at, limit=key.limit)
        elif key.form == "number":
            parsed = self.number(value, at, limit=key.limit)
        elif key.form == "boolean":
            parsed = self.boolean(value, at)
        elif key.form == "axes":
            parsed = self.axes(value, at)
        elif key.form == "table":
            parsed = self.table_value(value, at, key)
        else:  # points: a list of three-number lists
            parsed = self.points(value, at, key.limit)
        if parsed is not None and key.check is not None:
            message = key.check(parsed)
            if message:
                self.fail(at, message)
        target[key.name] = parsed

    def table_value(self, value, where: str, key):
        """An inline table of numbers (``{ count = 4, janus = 30 }``): every field of ``key.fields``."""
        if not isinstance(value, dict):
            self.fail(where, f"expected a table such as {{ {', '.join(f + ' = ...' for f, *_ in key.fields)} }}, "
                             f"got {_describe(value)}")  # fmt: skip
            return None
        names = [f for f, *_ in key.fields]
        self.unknown_keys(value, names, where)
        out = {}
        for name in names:
            if name not in value:
                self.fail(where, f"missing key {name!r}")
                continue
            out[name] = self.number(value[name], _join(where, name))
        return None if len(out) < len(names) or None in out.values() else tuple(sorted(out.items()))

    def points(self, value, where: str, limit=None):
        if not isinstance(value, list) or not value:
            self.fail(where, f"expected a non-empty list of [x, y, z] points, got {_describe(value)}")
            return None
        out = [self.triple(p, f"{where}[{i}]", limit=limit) for i, p in enumerate(value)]
        return None if None in out else tuple(out)

    def axes(self, value, where: str):
        if not isinstance(value, list) or not value or not all(isinstance(a, str) for a in value):
            self.fail(where, f"expected a non-empty list of 'x', 'y', 'z', got {_describe(value)}")
            return None
        bad = [a for a in value if a not in ("x", "y", "z")]
        if bad:
            self.fail(where, f"unknown axis {bad[0]!r}; axes are 'x', 'y', 'z'")
            return None
        if len(set(value)) != len(value):
            self.fail(where, "an axis is listed twice")
            return None
        return tuple(value)

    def requirements(self, table) -> Requirements | None:
        if not isinstance(table, dict):
            self.fail("requirements", f"expected a table, got {_describe(table)}")
            return None
        from observa.vocabulary import MOTIONS

        before = len(self.problems)
        self.unknown_keys(table, REQUIREMENT_KEYS, "requirements")
        kwargs: dict = {}
        if "view" in table:
            kwargs["view"] = self.choice(table["view"], VIEWS, "requirements.view")
        if "observable" in table:
            obs = table["observable"]
            if not isinstance(obs, list) or not all(isinstance(s, str) for s in obs):
                self.fail("requirements.observable", f"expected a list of state names, got {_describe(obs)}")
            elif len(set(obs)) != len(obs):
                self.fail("requirements.observable", "a state is listed twice")
            else:
                kwargs["observable"] = tuple(obs)
        if "tier" in table:
            kwargs["tier"] = self.choice(table["tier"], REQUIRED_TIERS, "requirements.tier")
            if kwargs.get("view", "local") != "dynamic":
                self.fail("requirements.tier", 'tiers are the dynamic view\'s: give view = "dynamic" too')
        if "redundancy" in table:
            red = table["redundancy"]
            if isinstance(red, bool) or not isinstance(red, int) or red < 0:
                self.fail("requirements.redundancy", f"expected a whole number >= 0, got {_describe(red)}")
            elif not table.get("observable"):
                self.fail("requirements.redundancy", "says how many sensor losses 'observable' must survive: "
                                                     "give observable too")  # fmt: skip
            else:
                kwargs["redundancy"] = red
        if "max_sigma" in table:
            bounds = table["max_sigma"]
            if not isinstance(bounds, dict) or not bounds:
                self.fail("requirements.max_sigma", f"expected a table of state = bound, got {_describe(bounds)}")
            else:
                pairs = [(k, self.number(v, f"requirements.max_sigma.{k}", positive=True)) for k, v in bounds.items()]
                kwargs["max_sigma"] = tuple(pairs)
        for key in ("duration", "motion"):
            if key in table and "max_sigma" not in table:
                self.fail(f"requirements.{key}", f"{key} says when max_sigma is judged: give max_sigma too")
        if "duration" in table:
            kwargs["duration"] = self.number(table["duration"], "requirements.duration", positive=True,
                                             limit=MAX_DURATION)  # fmt: skip
        if "motion" in table:
            kwargs["motion"] = self.choice(table["motion"], MOTIONS, "requirements.motion")
            if "duration" not in table:
                self.fail("requirements.motion", "the motion of a simulated run: give duration (seconds) too")
        if not table.get("observable") and "max_sigma" not in table and len(self.problems) == before:
            self.fail("requirements", "nothing to check: give observable (states) or max_sigma (bounds)")
        if len(self.problems) > before:
            return None
        return Requirements(**kwargs)

    def mounting(self, table) -> Mounting | None:
        if not isinstance(table, dict):
            self.fail("mounting", f"expected a table, got {_describe(table)}")
            return None
        self.unknown_keys(table, MOUNTING_KEYS, "mounting")
        if ("box" in table) == ("points" in table):
            self.fail("mounting", "give exactly one of 'box' or 'points'")
            return None
        if "box" in table:
            box = table["box"]
            if not isinstance(box, dict):
                self.fail("mounting.box", f"expected a table with min and max, got {_describe(box)}")
                return None
            self.unknown_keys(box, ("min", "max"), "mounting.box")
            lo = self.triple(box.get("min"), "mounting.box.min")
            hi = self.triple(box.get("max"), "mounting.box.max")
            if lo is None or hi is None:
                return None
            if not all(a < b for a, b in zip(lo, hi)):
                self.fail("mounting.box", "each min must be below its max")
                return None
            return Mounting(box=(lo, hi))
        pts = table["points"]
        if not isinstance(pts, list) or not pts:
            self.fail("mounting.points", f"expected a list of [x, y, z] points, got {_describe(pts)}")
            return None
        out = [self.triple(p, f"mounting.points[{i}]") for i, p in enumerate(pts)]
        return None if None in out else Mounting(points=tuple(out))


def did_you_mean(word: str, options, cutoff: float = 0.6) -> str:
    """The hint after a name that is not one of ``options``: its near miss,
    or the options themselves when none is near.

    >>> did_you_mean("p_zz", ("p_x", "p_z"))
    "; did you mean 'p_z'?"
    >>> did_you_mean("xyz", ("roll", "pitch"))
    '; one of: roll pitch'
    """
    hint = difflib.get_close_matches(word, list(options), n=1, cutoff=cutoff)
    return f"; did you mean {hint[0]!r}?" if hint else f"; one of: {' '.join(options)}"


#: A layout without ``urdf``: no sensor may name a link.
_NO_URDF = object()


def _reserved(name: str) -> str | None:
    """Why ``name`` cannot be a position symbol (it is a word or a name the
    model already uses), or None."""
    from observa.model.symbols import GROUPS, LOCAL_BIAS, PARAMS

    if name == "generic":
        return 'is a keyword: position = "generic" (not in a list) makes fresh symbols'
    states = {n for g in GROUPS.values() for n in g} | {"p_x", "p_y", "roll", "pitch", "yaw"}
    states |= {f"{q}_{a}" for q in ("p", "v", "a", "w", "alpha") for a in "xyz"}
    if name in states:
        return "is the name of a state"
    if name in {n for g in PARAMS.values() for n in g} | set(LOCAL_BIAS):
        return "is the name of a model parameter"
    return None


def _another_name(sensor: str, axis: int) -> str:
    """The advice after a refused symbol name: the name "generic" would give."""
    return f"a symbol needs a name of its own, e.g. 'p{'xyz'[axis]}_{sensor}'"


def _article(noun: str) -> str:
    return f"an {noun}" if noun[0] in "aeiou" else f"a {noun}"


def _join(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


def _describe(value) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"a boolean ({str(value).lower()})"
    if isinstance(value, str):
        return f"a string ({value!r})"
    if isinstance(value, (int, float)):
        return f"a number ({value!r})"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    if isinstance(value, dict):
        return "a table"
    return type(value).__name__
