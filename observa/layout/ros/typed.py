"""Parameter values read as a robot_localization node reads each type:
booleans, names, whole numbers, doubles, fixed-length lists and the 15 or
225 values of a covariance.

ROS 2 refuses a wrong type when the node starts (an integer where a double
is expected, a list mixing integers and decimals): an error.  ROS 1 falls
back on the parameter's default: a warning, and observa uses the default
too.
"""

from __future__ import annotations

import math
import re

from observa.layout.ros.params import VARIABLES
from observa.layout.ros.yamltext import Value


class TypedValues:
    """The typed reads of :class:`~observa.layout.ros.config` 's reader (a
    mixin: it has ``ros``, ``fail`` and ``warn``)."""


    def typed(self, value: Value, form: str, key: str):
        """The value as the node reads ``form``; None (and a problem) otherwise."""
        v = value.value
        if form == "bool":
            if isinstance(v, bool):
                return v
            return self.wrong(value, key, "true or false")
        if form == "string":
            if isinstance(v, str):
                return v
            return self.wrong(value, key, "a name (a string)")
        if form == "int":
            if isinstance(v, int) and not isinstance(v, bool):
                return v
            return self.wrong(value, key, "a whole number")
        if form == "double":
            return self.double(value, key)
        if form.startswith(("bools", "doubles")):
            size = int(form.lstrip("bools").lstrip("doubles") or 0)
            return self.array(value, key, "bool" if form.startswith("bools") else "double", size)
        if form == "covariance":
            return self.covariance(value, key)
        raise ValueError(f"unknown form {form}")  # a mistake in NODE_PARAMS, not in the file

    def double(self, value: Value, key: str, array: bool = False):
        v = value.value
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            return self.wrong(value, key, "a number")
        if not math.isfinite(v):
            self.fail(value.line, key, f"expected a finite number, got {value.text}")
            return None
        if isinstance(v, int) and self.ros == 2 and not array:
            self.fail(value.line, key, f"{v} is an integer, and ROS 2 refuses it where the node expects a double "
                                       f"('expected [double] got [integer]'): write {v}.0")  # fmt: skip
            return None
        return float(v)

    def wrong(self, value: Value, key: str, expected: str):
        text = what(value)
        hint = ""
        if isinstance(value.value, str) and re.fullmatch(r"\s*[-+0-9.eE]+\s*[-+*/]\s*[-+0-9.eE]+\s*", value.value):
            hint = " (YAML does not compute: write the value itself)"
        elif isinstance(value.value, str) and value.value.lower() in ("true", "false"):
            hint = f" (quoted: write {value.value.lower()} without quotes)"
        if self.ros == 1:
            self.warn(value.line, key, f"expected {expected}, got {text}{hint}: ROS 1 ignores it and the node "
                                       "uses its default (so does observa)")  # fmt: skip
        else:
            self.fail(value.line, key, f"expected {expected}, got {text}{hint}: ROS 2 refuses the file")
        return None

    def array(self, value: Value, key: str, form: str, size: int):
        if not value.is_seq:
            return self.wrong(value, key, f"a list of {size or 'some'} {'true/false' if form == 'bool' else 'numbers'}")
        out = []
        for i, item in enumerate(value.value):
            if form == "bool":
                out.append(self.typed(item, "bool", f"{key}[{i}]"))
            else:
                out.append(self.double(item, f"{key}[{i}]", array=True))
        if None in out:
            return None
        if form == "double" and self.ros == 2:
            self.same_type(value, key)
        if size and len(out) != size:
            self.fail(value.line, key, f"{len(out)} values; it takes {size}")
            return None
        return tuple(out)

    def same_type(self, value: Value, key: str) -> None:
        """ROS 2's parser wants one type per list: ``[0.1, 0]`` is refused."""
        kinds = [isinstance(i.value, int) for i in value.value]
        if any(kinds) and not all(kinds):
            first = value.value[kinds.index(True) if not kinds[0] else kinds.index(False)]
            self.fail(first.line, key, f"mixes integers and decimals ({first.text} at line {first.line}); ROS 2 "
                                       "refuses the file ('Sequence should be of same type'): write every "
                                       "value with a decimal point, 0.0 for 0")  # fmt: skip

    def covariance(self, value: Value, key: str):
        values = self.array(value, key, "double", 0)
        if values is None:
            return None
        if len(values) == 15:
            matrix = [[values[i] if i == j else 0.0 for j in range(15)] for i in range(15)]
        elif len(values) == 225:
            matrix = [list(values[15 * i: 15 * i + 15]) for i in range(15)]
        else:
            self.fail(value.line, key, f"{len(values)} values; robot_localization takes 15 (the diagonal) or "
                                       "225 (the whole 15 x 15 matrix, row by row)")  # fmt: skip
            return None
        for i, name in enumerate(VARIABLES):
            if matrix[i][i] < 0:
                self.fail(value.line, key, f"the variance of {name} is {matrix[i][i]:g}: a variance is at least 0")
                return None
        if any(abs(matrix[i][j] - matrix[j][i]) > 1e-12 * (1 + abs(matrix[i][j])) for i in range(15)
               for j in range(i)):  # fmt: skip
            self.warn(value.line, key, "not symmetric: a covariance is; observa uses its symmetric part")
            matrix = [[(matrix[i][j] + matrix[j][i]) / 2 for j in range(15)] for i in range(15)]
        return tuple(tuple(row) for row in matrix)


def what(value: Value) -> str:
    v = value.value
    if v is None:
        return "nothing"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f"the string {v!r}"
    if isinstance(v, (int, float)):
        return f"the number {value.text or v}"
    if isinstance(v, tuple):
        return f"a list of {len(v)}"
    return "a mapping"
