"""The checks of single values a layout's tables hold (a number, a
choice, three coordinates, a list of axes), each failing into the
checker's list of problems with its key path instead of raising."""

from __future__ import annotations

import math
import re

from observa.vocabulary import did_you_mean

IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
#: A layout without ``urdf``: no sensor may name a link.
NO_URDF = object()


class ValueChecks:
    """Checks of one value; a :class:`~observa.layout.checking.Checker` is one."""

    source: str
    problems: list

    def fail(self, where: str, message: str) -> None:
        self.problems.append(f"{self.source}: {where}: {message}" if where else f"{self.source}: {message}")

    def unknown_keys(self, table: dict, allowed, where: str, what: str = "key") -> None:
        for key in table:
            if key not in allowed:
                extra = did_you_mean(key, allowed, 0.6, f"; allowed: {', '.join(allowed)}")
                self.fail(join(where, key), f"unknown {what}{extra}")

    # -- scalars -------------------------------------------------------------
    def quantity(self, value, where: str, unit: str, meaning: str = "reading", **checks):
        """A number, or a string with units (``"0.15 deg/sqrt(h)"``) read into
        ``unit`` (SI; ``meaning``: a σ, a density per √Hz, a walk per √s),
        the conversion kept in :attr:`notes`."""
        from observa.layout.quantities import SI, si_value

        if isinstance(value, str) and unit in SI and value.strip()[:1] in "0123456789.+-":  # a number and a unit
            try:
                value, shown = si_value(value, unit, meaning)
            except ValueError as exc:
                self.fail(where, str(exc))
                return None
            self.notes.append(f"{self.source}: {where}: {shown}")
        return self.number(value, where, **checks)

    def number(self, value, where: str, *, minimum: float | None = None, positive=False, limit=None):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(where, f"expected a number, got {describe(value)}")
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
            self.fail(where, f"expected one of {', '.join(map(repr, options))}, got {describe(value)}")
            return None
        if value not in options:
            extra = did_you_mean(value, options, 0.5, "")
            self.fail(where, f"{value!r} is not one of {', '.join(map(repr, options))}{extra}")
            return None
        return value

    def boolean(self, value, where: str):
        if not isinstance(value, bool):
            self.fail(where, f"expected true or false, got {describe(value)}")
            return None
        return value

    def triple(self, value, where: str, *, symbols=False, limit=None, sensor: str = ""):
        """Three numbers (or identifier strings when ``symbols``, for the
        position of the sensor named ``sensor``)."""
        what = "3 numbers or symbol names" if symbols else "3 numbers"
        if not isinstance(value, list):
            self.fail(where, f"expected {what}, got {describe(value)}")
            return None
        if len(value) != 3:
            self.fail(where, f"expected {what}, got {len(value)}")
            return None
        out = []
        for i, item in enumerate(value):
            if symbols and isinstance(item, str):
                if IDENTIFIER.match(item):
                    taken = reserved(item)
                    if taken:
                        self.fail(f"{where}[{i}]", f"{item!r} {taken}; {another_name(sensor, i)}")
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

    def table_value(self, value, where: str, key):
        """An inline table of numbers (``{ count = 4, janus = 30 }``): every field of ``key.fields``."""
        if not isinstance(value, dict):
            self.fail(where, f"expected a table such as {{ {', '.join(f + ' = ...' for f, *_ in key.fields)} }}, "
                             f"got {describe(value)}")  # fmt: skip
            return None
        names = [f for f, *_ in key.fields]
        self.unknown_keys(value, names, where)
        out = {}
        for name in names:
            if name not in value:
                self.fail(where, f"missing key {name!r}")
                continue
            out[name] = self.number(value[name], join(where, name))
        return None if len(out) < len(names) or None in out.values() else tuple(sorted(out.items()))

    def points(self, value, where: str, limit=None):
        if not isinstance(value, list) or not value:
            self.fail(where, f"expected a non-empty list of [x, y, z] points, got {describe(value)}")
            return None
        out = [self.triple(p, f"{where}[{i}]", limit=limit) for i, p in enumerate(value)]
        return None if None in out else tuple(out)

    def windows(self, value, where: str):
        """``[[t0, t1], ...]``: seconds from the start, each window forward,
        in order and apart (a sensor reads inside them)."""
        if not isinstance(value, list) or not value:
            self.fail(where, f"expected a non-empty list of [t0, t1] windows (seconds), got {describe(value)}")
            return None
        out = []
        for i, w in enumerate(value):
            at = f"{where}[{i}]"
            if not isinstance(w, list) or len(w) != 2:
                self.fail(at, f"expected a window [t0, t1] (seconds from the start), got {describe(w)}")
                out.append(None)
                continue
            t0, t1 = (self.number(t, f"{at}[{k}]", minimum=0.0) for k, t in enumerate(w))
            if t0 is not None and t1 is not None and not t0 < t1:
                self.fail(at, f"[{t0:g}, {t1:g}] is reversed or empty: the window starts before it ends")
                t0 = None
            out.append(None if t0 is None or t1 is None else (t0, t1))
        for i in range(1, len(out)):
            if out[i] is not None and out[i - 1] is not None and out[i][0] <= out[i - 1][1]:
                self.fail(f"{where}[{i}]", f"[{out[i][0]:g}, {out[i][1]:g}] overlaps or precedes "
                                           f"available[{i - 1}] = [{out[i - 1][0]:g}, {out[i - 1][1]:g}]: "
                                           "give the windows in order, apart")  # fmt: skip
                return None
        return None if None in out else tuple(out)

    def axes(self, value, where: str, labels: tuple = ("x", "y", "z")):
        """A non-empty subset of a kind's row ``labels`` (x, y, z for most)."""
        listed = ", ".join(map(repr, labels))
        if not isinstance(value, list) or not value or not all(isinstance(a, str) for a in value):
            self.fail(where, f"expected a non-empty list of {listed}, got {describe(value)}")
            return None
        bad = [a for a in value if a not in labels]
        if bad:
            self.fail(where, f"unknown axis {bad[0]!r}; axes are {listed}")
            return None
        if len(set(value)) != len(value):
            self.fail(where, "an axis is listed twice")
            return None
        return tuple(value)


def reserved(name: str) -> str | None:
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


def another_name(sensor: str, axis: int) -> str:
    """The advice after a refused symbol name: the name "generic" would give."""
    return f"a symbol needs a name of its own, e.g. 'p{'xyz'[axis]}_{sensor}'"


def article(noun: str) -> str:
    return f"an {noun}" if noun[0] in "aeiou" else f"a {noun}"


def join(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


def describe(value) -> str:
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
