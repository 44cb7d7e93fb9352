"""Checking a parsed layout table into a :class:`~observa.layout.values.Layout`.

The :class:`Checker` walks the table, collecting every problem (each with
its key path) instead of stopping at the first, and suggests the near miss
for a mistyped key or type: :mod:`.base` checks single values,
:mod:`.sensors` the ``[[sensors]]`` tables, this module the top-level keys,
``[model]``, the URDF, ``[requirements]`` and ``[mounting]``.
"""

from __future__ import annotations

from pathlib import Path

from observa.layout.checking.base import NO_URDF, ValueChecks, describe
from observa.layout.checking.sensors import SensorChecks
from observa.layout.values import DEFAULT_MODEL, REQUIRED_TIERS, Envelope, Layout, Mounting, Requirements
from observa.vocabulary import FRAMES, VIEWS, did_you_mean

TOP_KEYS = ("name", "frame", "gravity", "units_checked", "urdf", "base_link", "model", "sensors", "prior",
            "requirements", "mounting", "motion", "noise_from")  # fmt: skip
MOTION_KEYS = ("planar", "nonholonomic")
MODEL_KEYS = ("centripetal", "rate", "a_random_walk", "alpha_random_walk")
REQUIREMENT_KEYS = ("view", "observable", "tier", "redundancy", "max_sigma", "duration", "motion")
#: Seconds of simulated motion ``duration`` may ask for: past it the run
#: outgrows a CI job (the filter's check_size refuses far larger ones).
MAX_DURATION = (3600.0, "s")
MOUNTING_KEYS = ("box", "points")
# Magnitudes past these are unit mistakes (millimetres for metres, gauss
# for tesla), and far enough past them floats overflow into a wrong answer.
GRAVITY_LIMIT = (1e4, "m/s^2")
#: World frames, which ``frame`` (the body frame) is often confused with,
#: and the body frame that goes with each (SPEC section 1).
WORLD_FRAMES = {"ENU": ("an", "FLU", "x forward, y left, z up"), "NED": ("a", "FRD", "x forward, y right, z down")}


class Checker(SensorChecks, ValueChecks):
    """Walks a parsed layout, collecting problems instead of stopping at the first."""

    def __init__(self, source: str, urdf: bytes | None = None):
        self.source = source
        self.urdf_content = urdf
        self.problems: list[str] = []
        self.model_rate = DEFAULT_MODEL["rate"]  # [model] rate, once read
        self.robot = NO_URDF  # the URDF poses come from; None once it failed
        self.base_link = ""
        self.linked_sensors = 0
        self.notes: list[str] = []
        self.kalibr: dict = {}  # noise_from's keys

    def layout(self, data: dict) -> Layout | None:
        self.unknown_keys(data, TOP_KEYS, "")
        kwargs = {}
        if "name" in data:
            if isinstance(data["name"], str):
                kwargs["name"] = data["name"]
            else:
                self.fail("name", f"expected a string, got {describe(data['name'])}")
        frame = self.frame(data["frame"]) if "frame" in data else "FLU"
        units_checked = False
        if "units_checked" in data:
            units_checked = self.boolean(data["units_checked"], "units_checked")
        if "gravity" in data:
            kwargs["gravity"] = self.number(data["gravity"], "gravity", minimum=0.0, limit=GRAVITY_LIMIT)
        if "model" in data:
            model = data["model"]
            if not isinstance(model, dict):
                self.fail("model", f"expected a table, got {describe(model)}")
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
        if "noise_from" in data:
            self.kalibr = self.noise_from(data["noise_from"])
        sensors = self.sensors(data.get("sensors"), frame or "FLU")
        if self.robot not in (None, NO_URDF) and not self.linked_sensors and sensors:
            self.fail("urdf", 'no sensor names a link; give a sensor link = "..." or remove urdf and base_link')
        if "prior" in data:
            kwargs["prior"] = self.prior(data["prior"], sensors)
        requirements = self.requirements(data["requirements"]) if "requirements" in data else None
        mounting = self.mounting(data["mounting"]) if "mounting" in data else None
        if "motion" in data:
            kwargs["envelope"] = self.envelope(data["motion"])
        if self.problems or frame is None or None in kwargs.values():
            return None
        return Layout(
            sensors=sensors,
            frame=frame,
            source=self.source,
            requirements=requirements,
            mounting=mounting,
            warnings=() if units_checked else self.unit_warnings(data.get("sensors"), sensors),
            notes=tuple(self.notes),
            **kwargs,
        )

    def prior(self, table, sensors: tuple):
        """``[prior]``: a state's σ at the start, as ``max_sigma`` is written
        (SI, angles in degrees), for states of this layout."""
        from observa.model.symbols import bias_state
        from observa.vocabulary import KINEMATIC

        if not isinstance(table, dict) or not table:
            self.fail("prior", f"expected a table of state = σ at the start, got {describe(table)}")
            return None
        states = KINEMATIC + tuple(bias_state(s.name, a) for s in sensors if s.bias for a in s.axes)
        out = []
        for name, value in table.items():
            if name not in states:
                extra = did_you_mean(name, states, 0.6, f"; the states: {' '.join(states)}")
                self.fail(f"prior.{name}", f"not a state of this layout{extra}")
                continue
            out.append((name, self.number(value, f"prior.{name}", positive=True)))
        return None if any(v is None for _, v in out) or len(out) < len(table) else tuple(out)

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
        sensors' links are found in, ``NO_URDF``, or None after a problem."""
        from observa.layout.urdf import UrdfProblem, parse_urdf, read_urdf

        if "urdf" not in data:
            if "base_link" in data:
                self.fail("base_link", 'base_link names a link of a URDF: give urdf = "robot.urdf" too')
                return None
            return NO_URDF
        name, base = data["urdf"], data.get("base_link")
        if not isinstance(name, str) or not name:
            self.fail("urdf", f"expected the path of a URDF file, got {describe(name)}")
            return None
        if base is None:
            self.fail("urdf", 'give base_link = "..." too: the link whose frame is the body frame')
            return None
        if not isinstance(base, str) or not base:
            self.fail("base_link", f"expected the name of a URDF link, got {describe(base)}")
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

    def requirements(self, table) -> Requirements | None:
        if not isinstance(table, dict):
            self.fail("requirements", f"expected a table, got {describe(table)}")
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
                self.fail("requirements.observable", f"expected a list of state names, got {describe(obs)}")
            elif len(set(obs)) != len(obs):
                self.fail("requirements.observable", "a state is listed twice")
            else:
                kwargs["observable"] = tuple(obs)
        if "tier" in table:
            kwargs["tier"] = self.choice(table["tier"], REQUIRED_TIERS, "requirements.tier")
            if "view" not in table:
                self.fail("requirements.tier", 'tiers are the dynamic view\'s: give view = "dynamic" too')
            elif kwargs.get("view") not in (None, "dynamic"):  # None: the view's own problem is said once
                self.fail("requirements.tier", f"tiers are the dynamic view's, and view is {kwargs['view']!r}")
        if "redundancy" in table:
            red = table["redundancy"]
            if isinstance(red, bool) or not isinstance(red, int) or red < 0:
                self.fail("requirements.redundancy", f"expected a whole number >= 0, got {describe(red)}")
            elif not table.get("observable"):
                self.fail("requirements.redundancy", "says how many sensor losses 'observable' must survive: "
                                                     "give observable too")  # fmt: skip
            else:
                kwargs["redundancy"] = red
        if "max_sigma" in table:
            bounds = table["max_sigma"]
            if not isinstance(bounds, dict) or not bounds:
                self.fail("requirements.max_sigma", f"expected a table of state = bound, got {describe(bounds)}")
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

    def noise_from(self, name) -> dict:
        """``noise_from``: a Kalibr ``imu.yaml`` (path from this file): the keys
        its accelerometers' and gyroscopes' noise come from."""
        from observa.layout.quantities import read_kalibr

        if not isinstance(name, str) or not name:
            self.fail("noise_from", f"expected the path of a Kalibr imu.yaml, got {describe(name)}")
            return {}
        path = Path(self.source).parent / name
        try:
            return read_kalibr(path)
        except ValueError as exc:
            self.fail("noise_from", f"{name}: {exc}")
        except Exception as exc:  # noqa: BLE001 (the file's own reading errors: LayoutError, OSError)
            self.fail("noise_from", f"{name}: {getattr(exc, 'problems', [str(exc)])[0]}")
        return {}

    def envelope(self, table) -> Envelope | None:
        """``[motion]``: ``planar`` and ``nonholonomic``, each true or false."""
        if not isinstance(table, dict):
            self.fail("motion", f"expected a table (planar, nonholonomic), got {describe(table)}")
            return None
        self.unknown_keys(table, MOTION_KEYS, "motion")
        values = {k: self.boolean(table[k], f"motion.{k}") for k in MOTION_KEYS if k in table}
        return None if None in values.values() else Envelope(**values)

    def mounting(self, table) -> Mounting | None:
        if not isinstance(table, dict):
            self.fail("mounting", f"expected a table, got {describe(table)}")
            return None
        self.unknown_keys(table, MOUNTING_KEYS, "mounting")
        if ("box" in table) == ("points" in table):
            self.fail("mounting", "give exactly one of 'box' or 'points'")
            return None
        if "box" in table:
            box = table["box"]
            if not isinstance(box, dict):
                self.fail("mounting.box", f"expected a table with min and max, got {describe(box)}")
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
            self.fail("mounting.points", f"expected a list of [x, y, z] points, got {describe(pts)}")
            return None
        out = [self.triple(p, f"mounting.points[{i}]") for i, p in enumerate(pts)]
        return None if None in out else Mounting(points=tuple(out))
