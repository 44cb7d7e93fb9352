"""The checks of a layout's ``[[sensors]]`` tables: each against the keys
its kind declares (:mod:`observa.sensors.keys`), a ``link``'s pose from
the URDF, a kind that stands for several sensors expanded."""

from __future__ import annotations

from dataclasses import replace

from observa.layout.checking.base import IDENTIFIER, NO_URDF, another_name, article, describe, join
from observa.layout.values import Sensor
from observa.sensors import REGISTRY
from observa.vocabulary import did_you_mean, near_miss

#: Shared sensor keys are read in this order, then a kind's own keys.
KEY_ORDER = ("position", "rotation", "axes", "bias")
#: More sensors than any vehicle carries; past it the matrices (a column per
#: bias state, a row per axis) outgrow memory and time.
MAX_SENSORS = 1000


class SensorChecks:
    """The ``[[sensors]]`` part of a :class:`~observa.layout.checking.Checker`."""

    def linked(self, table: dict, where: str, kind, name) -> dict:
        """A sensor table whose ``link`` became ``position`` and ``rotation``
        (those of them the kind takes) from the URDF's fixed joints."""
        from observa.layout.urdf import UrdfProblem

        at = join(where, "link")
        link = table["link"]
        out = {k: v for k, v in table.items() if k != "link"}
        takes = [k for k in ("position", "rotation") if k in kind.key_names]
        given = [k for k in ("position", "rotation") if k in table]
        self.linked_sensors += 1
        if given:
            self.fail(where, f"sensor {name!r}: give link (its pose from the URDF) or {' and '.join(given)}, not both")
            return out
        if not takes:
            self.fail(at, f"sensor {name!r}: {article(kind.name)} reads the same anywhere and in any "
                          "orientation, so it takes no pose from a link; remove 'link'")  # fmt: skip
            return out
        pose = None
        if not isinstance(link, str) or not link:
            self.fail(at, f"expected the name of a URDF link, got {describe(link)}")
        elif self.robot is NO_URDF:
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
            self.fail("sensors", f"expected an array of tables ([[sensors]]), got {describe(tables)}")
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
            if parts != (sensor,):  # each part knows the instrument it is one of
                parts = tuple(replace(part, instrument=sensor.name) for part in parts)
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
                              f"{c!r} is the name of a bias state; {another_name(sensor.name, j)}")  # fmt: skip

    def sensor(self, table: dict, where: str, frame: str, counts: dict) -> Sensor | None:
        before = len(self.problems)
        if "type" not in table:
            near = near_miss("type", table, 0.5)
            if near:
                self.fail(join(where, near), f"unknown key; did you mean 'type'? (one of: {', '.join(REGISTRY)})")
            else:
                self.fail(where, "missing key 'type' (one of: " + ", ".join(REGISTRY) + ")")
            return None
        kind_name = table["type"]
        if not isinstance(kind_name, str) or kind_name not in REGISTRY:
            extra = did_you_mean(kind_name, REGISTRY, 0.5, f"; known types: {', '.join(REGISTRY)}")
            self.fail(join(where, "type"), f"unknown sensor type {kind_name!r}{extra}")
            return None
        kind = REGISTRY[kind_name]
        if self.kalibr and kind.kalibr:
            table = self.kalibr_noise(table, where, kind)
        if "link" in table:
            table = self.linked(table, where, kind, table.get("name", f"{kind_name}{counts.get(kind_name, 0) + 1}"))
        for key in table:
            if key in kind.allowed_keys:
                continue
            if key == "position":
                self.fail(
                    join(where, key),
                    f"{article(kind_name)} reads the same anywhere on a rigid body; remove 'position'",
                )
            else:
                self.unknown_keys({key: None}, kind.allowed_keys, where, f"key for {article(kind_name)}")
        counts[kind_name] = counts.get(kind_name, 0) + 1
        kwargs: dict = {"type": kind_name}
        name = table.get("name", f"{kind_name}{counts[kind_name]}")
        if not isinstance(name, str) or not IDENTIFIER.match(name):
            self.fail(
                join(where, "name"),
                f"expected a plain identifier (letters, digits, '_'), got {describe(name)}",
            )
        kwargs["name"] = name
        options = {}
        # shared keys first, in a fixed order, so that messages come in the order of a table
        ordered = sorted(kind.keys, key=lambda k: KEY_ORDER.index(k.name) if k.name in KEY_ORDER else 99)
        for key in [k for k in ordered if k.name in KEY_ORDER[:3]]:
            self.sensor_key(key, table, where, name, kind_name, frame, kwargs, options)
        self.sensor_noise(table, where, kwargs, options)
        for key in [k for k in ordered if k.name not in KEY_ORDER[:3]]:
            self.sensor_key(key, table, where, name, kind_name, frame, kwargs, options)
        stored = {k.target: k.name for k in kind.keys}
        for key in ("bias_sigma", "bias_random_walk"):
            if key in options and not kwargs.get("bias"):
                self.fail(join(where, stored.get(key, key)),
                          f"{stored.get(key, key)} describes the {'offset' if stored.get('bias') != 'bias' else 'bias'}"
                          f": it needs {stored.get('bias', 'bias')} = true")  # fmt: skip
        kwargs["options"] = tuple(sorted(options.items()))
        if not kind.selectable_axes:
            kwargs["axes"] = kind.row_labels(options)
        elif "axes" not in kwargs:
            kwargs["axes"] = kind.rows
        if len(self.problems) > before:
            return None
        return Sensor(**kwargs)

    def kalibr_noise(self, table: dict, where: str, kind) -> dict:
        """The table with what the layout's Kalibr file gives its kind and the
        table does not: its noise density at the file's rate, its bias's walk."""
        k = self.kalibr
        density, walk = k.get(f"{kind.kalibr}_noise_density"), k.get(f"{kind.kalibr}_random_walk")
        out, said = dict(table), []
        if density is not None and "noise" not in table and "noise_density" not in table:
            out["noise_density"] = density
            said.append(f"noise_density {density:g} {kind.unit}/√Hz")
            if "update_rate" in k and "rate" not in table:
                out["rate"] = k["update_rate"]
                said.append(f"at {k['update_rate']:g} Hz (σ {density * k['update_rate'] ** 0.5:.4g} {kind.unit} a reading)")
        if walk is not None and table.get("bias") is True and "bias_random_walk" not in table:
            out["bias_random_walk"] = walk
            said.append(f"bias_random_walk {walk:g} {kind.unit}/√s")
        if said:
            self.notes.append(f"{self.source}: {where}: from noise_from: {', '.join(said)}")
        return out

    def sensor_noise(self, table, where, kwargs, options) -> None:
        """When it reads (``rate``, ``available``, ``correlation_time``:
        :data:`observa.sensors.keys.TIMING`), then ``noise`` (σ per reading)
        or ``noise_density`` (per √Hz), converted at its rate (Hz, default the
        layout's ``[model] rate``): σ = density·√rate."""
        from observa.sensors.keys import TIMING

        for key in TIMING:
            self.sensor_key(key, table, where, "", "", "FLU", kwargs, options)
        if "noise" in table and "noise_density" in table:
            self.fail(where, "give noise (σ per sample) or noise_density (per √Hz), not both")
            return
        unit = REGISTRY[kwargs["type"]].unit
        if "noise" in table:
            kwargs["noise"] = self.quantity(table["noise"], join(where, "noise"), unit, minimum=0.0)
        elif "noise_density" in table:
            density = self.quantity(table["noise_density"], join(where, "noise_density"), unit, "density",
                                    minimum=0.0)  # fmt: skip
            rate = options.get("rate") if "rate" in table else self.model_rate
            if density is not None and rate is not None:
                kwargs["noise"] = density * rate**0.5
                options["noise_density"] = density
            else:
                kwargs["noise"] = None

    def sensor_key(self, key, table, where, name, kind_name, frame, kwargs, options) -> None:
        """Read one key a kind declares (:class:`observa.sensors.keys.Key`)."""
        from observa.sensors.keys import SENSOR_FIELDS

        target = kwargs if key.target in SENSOR_FIELDS else options
        at = join(where, key.name)
        if key.name not in table:
            if key.required:
                why = f" ({article(kind_name)}'s reading depends on its point)" if key.form == "position" else ""
                self.fail(where, f"missing key {key.name!r}{why}")
            elif key.default is not None:
                target[key.target] = key.default_for(frame)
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
            unit = REGISTRY[kind_name].unit if key.unit == "reading" else key.unit
            parsed = self.quantity(value, at, unit, key.meaning, limit=key.limit)
        elif key.form == "boolean":
            parsed = self.boolean(value, at)
        elif key.form == "axes":
            parsed = self.axes(value, at, REGISTRY[kind_name].rows)
        elif key.form == "table":
            parsed = self.table_value(value, at, key)
        elif key.form == "windows":
            parsed = self.windows(value, at)
        else:  # points: a list of three-number lists
            parsed = self.points(value, at, key.limit)
        if parsed is not None and key.check is not None:
            message = key.check(parsed)
            if message:
                self.fail(at, message)
        target[key.target] = parsed
