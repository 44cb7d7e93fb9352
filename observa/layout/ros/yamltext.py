"""YAML text into plain values that remember their line, read safely.

robot_localization's parameter files are YAML written by hand.  The text is
*composed* by ruamel.yaml (a node graph with marks; nothing is constructed)
and the graph is walked here: every scalar is resolved by a fixed table
(booleans, integers, floats, null, otherwise a string), never by a tag that
builds an object, and every problem is collected with its line.

Refused safely: a Python tag (``!!python/object:...``) or any tag outside
YAML's plain types and rosparam's ``!degrees``/``!radians``; aliases that
expand past :data:`MAX_VALUES` values (a "billion laughs" file is a few
hundred bytes that alias itself into 10⁹ strings); nesting deeper than
:data:`MAX_DEPTH`; files larger than :data:`MAX_BYTES`.  A key given twice
is a problem (YAML requires unique keys; ROS keeps one silently), with both
lines.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

#: A robot_localization file is a few kilobytes; a megabyte is not one.
MAX_BYTES = 1_000_000
#: Values after expanding aliases (a 15 × 15 covariance is 225).
MAX_VALUES = 100_000
MAX_DEPTH = 64

_INT = re.compile(r"[-+]?[0-9]+\Z")
_HEX = re.compile(r"0x[0-9a-fA-F]+\Z")
_FLOAT = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?\Z")
_SPECIAL_FLOATS = {".inf": math.inf, "+.inf": math.inf, "-.inf": -math.inf, ".nan": math.nan}
TRUE = ("true", "True", "TRUE")
FALSE = ("false", "False", "FALSE")
#: YAML 1.1 booleans (ROS 1 reads them as such, YAML 1.2 as strings).
OLD_BOOLEANS = {"yes": True, "Yes": True, "YES": True, "on": True, "On": True, "ON": True,
                "no": False, "No": False, "NO": False, "off": False, "Off": False, "OFF": False}  # fmt: skip
_PLAIN_TAGS = {"str", "int", "float", "bool", "null", "seq", "map"}
#: rosparam's unit tags: the scalar is in those units, read as radians.
ANGLE_TAGS = {"!degrees": math.pi / 180.0, "!radians": 1.0}


@dataclass(frozen=True)
class Value:
    """One YAML value and where it is.

    ``value`` is a str, bool, int, float or None for a scalar, a tuple of
    Value for a sequence, a dict of str to Value for a mapping (keys in file
    order).  ``line`` is 1-based; ``text`` is the scalar as written;
    ``key_line`` the line of the key that holds it (a mapping's value).
    """

    value: object
    line: int
    text: str = ""
    quoted: bool = False
    key_line: int = 0

    @property
    def is_map(self) -> bool:
        return isinstance(self.value, dict)

    @property
    def is_seq(self) -> bool:
        return isinstance(self.value, tuple)

    def plain(self):
        """The value without lines (nested lists and dicts)."""
        if self.is_map:
            return {k: v.plain() for k, v in self.value.items()}
        if self.is_seq:
            return [v.plain() for v in self.value]
        return self.value


@dataclass(frozen=True)
class Problem:
    """Something wrong at a line of the file: ``key`` is the parameter
    path it concerns (``""``: the file), ``severity`` error or warning."""

    line: int
    key: str
    message: str
    severity: str = "error"


class YamlRefused(Exception):
    """The text cannot be read at all (syntax, size, hostile content)."""

    def __init__(self, line: int, message: str):
        super().__init__(message)
        self.line = line
        self.message = message


def load(text: str) -> tuple[Value | None, list[Problem]]:
    """``(root, problems)`` of a YAML text: the root Value (None for an empty
    document) and every problem found walking it.

    >>> root, problems = load("a: 1\\nb: [true, 2.5]\\n")
    >>> root.plain(), problems
    ({'a': 1, 'b': [True, 2.5]}, [])
    >>> load("a: 1\\na: 2\\n")[1][0].message
    'given twice (lines 1 and 2); YAML keys are unique and ROS keeps only one: remove one'
    """
    if len(text.encode("utf-8", "replace")) > MAX_BYTES:
        raise YamlRefused(1, f"larger than {MAX_BYTES // 1000} kB: not a parameter file")
    node = _compose(text)
    if node is None:
        return None, []
    walker = _Walker()
    return walker.walk(node, 0), walker.problems


def _compose(text: str):
    from ruamel.yaml import YAML
    from ruamel.yaml.error import MarkedYAMLError, YAMLError

    try:
        return YAML(typ="safe", pure=True).compose(text)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else 1
        what = exc.problem or exc.context or "not YAML"
        raise YamlRefused(line, f"YAML syntax error: {what}") from None
    except RecursionError:
        raise YamlRefused(1, f"nested deeper than {MAX_DEPTH} levels: not a parameter file") from None
    except YAMLError as exc:
        raise YamlRefused(1, f"YAML syntax error: {exc}") from None


class _Walker:
    def __init__(self):
        self.problems: list[Problem] = []
        self.count = 0
        self.seen: dict = {}  # id(node) -> (Value, values it expands to): an alias is walked once

    def fail(self, line: int, message: str, key: str = "") -> None:
        self.problems.append(Problem(line, key, message))

    def walk(self, node, depth: int, key: str = ""):
        line = node.start_mark.line + 1
        if depth > MAX_DEPTH:
            raise YamlRefused(line, f"nested deeper than {MAX_DEPTH} levels: not a parameter file")
        if id(node) in self.seen:  # an alias: counted as what it expands to, built once
            value, size = self.seen[id(node)]
            self.grow(size, line)
            return value
        before = self.count
        value = self.build(node, depth, key, line)
        self.seen[id(node)] = (value, self.count - before)
        return value

    def grow(self, size: int, line: int) -> None:
        self.count += size
        if self.count > MAX_VALUES:
            raise YamlRefused(line, f"its aliases expand past {MAX_VALUES:,} values (a 'billion laughs' file); "
                                    "refused")  # fmt: skip

    def build(self, node, depth: int, key: str, line: int):
        from ruamel.yaml.nodes import MappingNode, SequenceNode

        self.grow(1, line)
        tag = str(node.tag) if node.tag is not None else ""
        if not self.tag_allowed(tag, line, key):
            return Value(None, line)
        if isinstance(node, MappingNode):
            return self.mapping(node, depth, line, key)
        if isinstance(node, SequenceNode):
            return Value(tuple(self.walk(item, depth + 1, key) for item in node.value), line)
        return self.scalar(node, tag, line, key)

    def tag_allowed(self, tag: str, line: int, key: str) -> bool:
        if tag.startswith("tag:yaml.org,2002:"):
            name = tag.rsplit(":", 1)[-1]
            if name in _PLAIN_TAGS or name == "merge":
                return True
            if name.startswith("python/") or tag.startswith("tag:yaml.org,2002:python"):
                self.fail(line, f"a Python tag ({_short(tag)}) builds objects when a file is loaded; "
                                "refused: parameters are plain values", key)  # fmt: skip
                return False
            self.fail(line, f"tag {_short(tag)} is not a plain YAML type; refused", key)
            return False
        if tag in ANGLE_TAGS:
            return True
        self.fail(line, f"tag {tag} is not one ROS reads (rosparam knows !degrees and !radians); refused", key)
        return False

    def mapping(self, node, depth: int, line: int, key: str) -> Value:
        out: dict = {}
        seen: dict = {}
        for key_node, value_node in node.value:
            key_line = key_node.start_mark.line + 1
            if str(key_node.tag).endswith(":merge"):
                merged = self.walk(value_node, depth + 1, key)
                for part in merged.value if merged.is_seq else (merged,):
                    if part.is_map:
                        for k, v in part.value.items():
                            out.setdefault(k, v)
                continue
            name = self.key_text(key_node, key_line, key)
            if name is None:
                continue
            path = f"{key}.{name}" if key else name
            if name in seen:
                self.fail(key_line, f"given twice (lines {seen[name]} and {key_line}); YAML keys are unique and "
                                    "ROS keeps only one: remove one", path)  # fmt: skip
            seen.setdefault(name, key_line)
            v = self.walk(value_node, depth + 1, path)
            out[name] = Value(v.value, v.line, v.text, v.quoted, key_line)
        return Value(out, line)

    def key_text(self, key_node, line: int, where: str) -> str | None:
        from ruamel.yaml.nodes import ScalarNode

        if not isinstance(key_node, ScalarNode):
            self.fail(line, "a key that is not a name (a list or a mapping as a key)", where)
            return None
        return str(key_node.value)

    def scalar(self, node, tag: str, line: int, key: str) -> Value:
        text = str(node.value)
        quoted = node.style in ("'", '"', "|", ">")
        if tag in ANGLE_TAGS:
            number = _number(text)
            if number is None or isinstance(number, bool):
                self.fail(line, f"{tag} takes a number, got {text!r}", key)
                return Value(None, line, text)
            return Value(float(number) * ANGLE_TAGS[tag], line, text)
        name = tag.rsplit(":", 1)[-1] if tag.startswith("tag:yaml.org,2002:") else ""
        if quoted or name == "str":
            return Value(text, line, text, quoted=True)
        return Value(resolve(text), line, text)


def resolve(text: str):
    """A plain scalar's value, as ROS reads parameter files: booleans,
    integers, floats, null, else the text.

    >>> [resolve(t) for t in ("true", "No", "12", "1e-9", ".5", "~", "1/50")]
    [True, False, 12, 1e-09, 0.5, None, '1/50']
    """
    if text in TRUE:
        return True
    if text in FALSE:
        return False
    if text in OLD_BOOLEANS:
        return OLD_BOOLEANS[text]
    if text in ("", "~", "null", "Null", "NULL"):
        return None
    number = _number(text)
    return text if number is None else number


def _number(text: str):
    if _INT.match(text):
        return int(text)
    if _HEX.match(text):
        return int(text, 16)
    if _FLOAT.match(text):
        return float(text)
    if text in _SPECIAL_FLOATS:
        return _SPECIAL_FLOATS[text]
    return None


def _short(tag: str) -> str:
    return "!!" + tag[len("tag:yaml.org,2002:"):] if tag.startswith("tag:yaml.org,2002:") else tag
