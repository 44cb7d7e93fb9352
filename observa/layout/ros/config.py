"""A robot_localization parameter file read into its filter nodes, each
problem with its line.

A file is ROS 2 when a node's parameters sit under ``ros__parameters``
(node names may carry namespaces, ``/coug1/ekf_node``; several nodes per
file; ``/**`` applies to every node), else ROS 1: flat parameters (the file
is loaded inside one ``<node>``) or one mapping per node name.  A mapping
is a filter node when it names an input (``odomN``, ``poseN``, ``twistN``,
``imuN``) or one of the filter's own parameters; navsat_transform and
anything else are named as skipped, with why.

Types are read as the node reads them.  ROS 2 refuses a wrong type at
start-up (``frequency: 50`` is an integer where a double is expected; a
covariance mixing ``0`` and ``0.1`` is not one type): an error.  ROS 1
falls back on the default: a warning, and observa uses the default too.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from observa.errors import LayoutError
from observa.layout.ros.params import (
    DEFAULTS, FAMILIES, FILTER_MARKS, INPUT_SUFFIXES, NAVSAT_MARKS, NODE_PARAMS, VARIABLES,
)  # fmt: skip
from observa.layout.ros.typed import TypedValues, what as _what
from observa.layout.ros.yamltext import Problem, Value, YamlRefused, load

INPUT = re.compile(r"(odom|pose|twist|imu)([0-9]+)\Z")
INPUT_KEY = re.compile(r"(odom|pose|twist|imu)([0-9]+)(_[a-z_]+)\Z")
#: Namespaces searched for node mappings in a ROS 1 file.
NAMESPACE_DEPTH = 3


@dataclass(frozen=True)
class Input:
    """One input of a filter node (``odom0``, ``imu1``, ...)."""

    name: str
    family: str
    topic: str
    line: int
    flags: tuple  # 15 booleans as configured (missing ones False)
    flag_lines: tuple  # the line of each flag (the _config line when not one a line)
    config_line: int  # 0: no _config
    differential: bool = False
    relative: bool = False
    remove_gravity: bool = False
    pose_use_child_frame: bool = False
    lines: dict = field(default_factory=dict, compare=False)  # its keys -> line
    broken: bool = field(default=False, compare=False)  # its _config had an error (the rules skip it)

    @property
    def message(self) -> str:
        return FAMILIES[self.family][0]

    @property
    def fuses(self) -> tuple:
        """The variables its ``_config`` sets true, in state order."""
        return tuple(v for v, on in zip(VARIABLES, self.flags) if on)

    @property
    def carried(self) -> tuple:
        """Those of :attr:`fuses` its message type carries (the node drops the others)."""
        return tuple(v for v in self.fuses if v in FAMILIES[self.family][1])

    def line_of(self, variable: str) -> int:
        return self.flag_lines[VARIABLES.index(variable)] or self.config_line or self.line


@dataclass(frozen=True)
class FilterNode:
    """One ekf_node / ukf_node's parameters, as the node reads them."""

    name: str
    kind: str  # "ekf" or "ukf"
    line: int
    inputs: tuple
    two_d_mode: bool = False
    world_frame: str = "odom"
    frame_role: str = "odom"  # "odom" or "map": which of the node's frames world_frame is
    base_link: str = "base_link"  # base_link_frame: the body frame
    frequency: float = DEFAULTS["frequency"]
    gravity: float = DEFAULTS["gravitational_acceleration"]
    use_control: bool = False
    process_noise: tuple | None = None  # 15 x 15, per second, or None: the default
    initial_covariance: tuple | None = None  # 15 x 15, or None: the default
    lines: dict = field(default_factory=dict, compare=False)  # parameter -> line
    findings: tuple = field(default=(), compare=False)  # Problem, warnings on this node

    def line_of(self, key: str) -> int:
        return self.lines.get(key, self.line)


@dataclass(frozen=True)
class Skipped:
    name: str
    line: int
    why: str


@dataclass(frozen=True)
class RosConfig:
    """A parameter file's filter nodes and what was skipped."""

    source: str
    ros: int  # 1 or 2
    nodes: tuple
    skipped: tuple = ()
    findings: tuple = ()  # every Problem of the file (errors and warnings), in line order

    @property
    def warnings(self) -> tuple:
        return tuple(p for p in self.findings if p.severity == "warning")

    def node(self, name: str) -> FilterNode:
        for n in self.nodes:
            if n.name == name or n.name.rsplit("/", 1)[-1] == name:
                return n
        raise KeyError(name)


def describe_problem(source: str, p: Problem) -> str:
    """``file:line: key: message`` (``warning:`` before a warning's message)."""
    where = f"{source}:{p.line}" + (f": {p.key}" if p.key else "")
    return f"{where}: {'warning: ' if p.severity == 'warning' else ''}{p.message}"


def read_ros(path: str | Path) -> RosConfig:
    """Read a robot_localization parameter file.

    Raises
    ------
    LayoutError
        When the file has an error: every problem, errors first, each as
        ``file:line: key: message``.
    """
    from observa.layout.decoding import read_text

    return ros_from_text(read_text(path, "a parameter file"), str(path))


def ros_from_text(text: str, source: str = "<yaml>") -> RosConfig:
    """:func:`read_ros` on a file's text.

    >>> cfg = ros_from_text("ekf:\\n  ros__parameters:\\n    frequency: 30.0\\n    odom0: wheel/odom\\n"
    ...                     "    odom0_config: [false, false, false, false, false, false,\\n"
    ...                     "                   true, false, false, false, false, true,\\n"
    ...                     "                   false, false, false]\\n")
    >>> cfg.ros, [n.name for n in cfg.nodes], cfg.nodes[0].inputs[0].fuses
    (2, ['ekf'], ('vx', 'vyaw'))
    """
    try:
        root, problems = load(text)
    except YamlRefused as exc:
        raise LayoutError([f"{source}:{exc.line}: {exc.message}"]) from None
    reader = _Reader(source, problems)
    config = reader.read(root, Path(source).stem)
    errors = sorted((p for p in reader.problems if p.severity == "error"), key=lambda p: p.line)
    if errors:
        ordered = errors + sorted((p for p in reader.problems if p.severity != "error"), key=lambda p: p.line)
        raise LayoutError([describe_problem(source, p) for p in ordered])
    return config


class _Reader(TypedValues):
    def __init__(self, source: str, problems: list):
        self.source = source
        self.problems: list[Problem] = list(problems)
        self.ros = 1

    def fail(self, line: int, key: str, message: str) -> None:
        self.problems.append(Problem(line, key, message))

    def warn(self, line: int, key: str, message: str) -> None:
        self.problems.append(Problem(line, key, message, "warning"))

    # -- the file's nodes ------------------------------------------------------------------------

    def read(self, root: Value | None, stem: str) -> RosConfig:
        if root is None or not root.is_map:
            self.fail(root.line if root else 1, "", "expected parameters (a mapping of names to values), got "
                      + ("nothing" if root is None or root.value is None else "a list or a value"))  # fmt: skip
            return RosConfig(self.source, 1, ())
        found: list = []  # (name, line, params: dict of Value)
        skipped: list = []
        ros2 = _has_ros2(root)
        self.ros = 2 if ros2 else 1
        if ros2:
            shared = self.ros2_nodes(root, "", found, skipped)
            found = [(n, line, {**shared, **params}) for n, line, params in found]
        elif _is_filter(root.value) or _is_navsat(root.value):
            found.append((stem, 1, root.value))
        else:
            self.ros1_nodes(root, "", 0, found, skipped)
        nodes = []
        for name, line, params in found:
            if _is_navsat(params) and not _is_filter(params):
                skipped.append(Skipped(name, line, "a navsat_transform node: it turns GPS fixes into an odometry input "
                                                   "of a filter node, and estimates nothing itself"))  # fmt: skip
                continue
            nodes.append(self.node(name, line, params))
        if not nodes and not any(p.severity == "error" for p in self.problems):
            self.fail(1, "", "no robot_localization filter node here (no odomN, poseN, twistN or imuN input and "
                             "none of its parameters)")  # fmt: skip
        ordered = sorted(self.problems, key=lambda p: (p.line, p.severity != "error"))
        return RosConfig(self.source, self.ros, tuple(nodes), tuple(skipped), tuple(ordered))

    def ros2_nodes(self, table: Value, prefix: str, found: list, skipped: list) -> dict:
        """Nodes under ``ros__parameters``; returns the ``/**`` parameters, which apply to every node."""
        shared: dict = {}
        for key, value in table.value.items():
            name = f"{prefix}/{key}" if prefix and not key.startswith("/") else (prefix + key if prefix else key)
            if not value.is_map:
                self.fail(value.key_line, key, "a ROS 2 parameter file holds node names, each with ros__parameters: "
                                               "put this parameter under its node's ros__parameters")  # fmt: skip
                continue
            if "ros__parameters" in value.value:
                params = value.value["ros__parameters"]
                if not params.is_map:
                    self.fail(params.key_line, f"{key}.ros__parameters", "expected the node's parameters (a mapping)")
                    continue
                if key in ("/**", "**"):
                    shared = dict(params.value)
                elif "*" in key:
                    skipped.append(Skipped(name, value.key_line, "a wildcard node name: which nodes it reaches is "
                                                                 "decided at launch"))  # fmt: skip
                elif _is_filter(params.value) or _is_navsat(params.value):
                    found.append((name.lstrip("/") if name.startswith("/") and name.count("/") == 1 else name,
                                  value.key_line, params.value))  # fmt: skip
                else:
                    skipped.append(Skipped(name, value.key_line, _NOT_A_FILTER))
                extra = [k for k in value.value if k != "ros__parameters"]
                for k in extra:
                    self.warn(value.value[k].key_line, f"{key}.{k}", "beside ros__parameters: ROS 2 reads only "
                                                                     "what is under it")  # fmt: skip
            elif _is_filter(value.value):
                self.fail(value.key_line, key, "node parameters without ros__parameters: ROS 2 refuses the file "
                                               f"(write {key}: then ros__parameters: above them)")  # fmt: skip
            else:
                shared.update(self.ros2_nodes(value, name, found, skipped))
        return shared

    def ros1_nodes(self, table: Value, prefix: str, depth: int, found: list, skipped: list) -> None:
        for key, value in table.value.items():
            name = f"{prefix}/{key}" if prefix else key
            if value.is_map and (_is_filter(value.value) or _is_navsat(value.value)):
                found.append((name, value.key_line, value.value))
            elif value.is_map and depth < NAMESPACE_DEPTH and value.value and all(v.is_map for v in
                                                                                 value.value.values()):
                self.ros1_nodes(value, name, depth + 1, found, skipped)  # a namespace of nodes  # fmt: skip
            elif value.is_map:
                skipped.append(Skipped(name, value.key_line, _NOT_A_FILTER))
            else:
                skipped.append(Skipped(name, value.key_line, "a parameter outside any node: robot_localization "
                                                             "does not read it"))  # fmt: skip

    # -- one node --------------------------------------------------------------------------------

    def node(self, name: str, line: int, params: dict) -> FilterNode:
        from observa.layout.ros.rules import node_findings

        before = len(self.problems)
        lines = {k: v.key_line or v.line for k, v in params.items()}
        kind = "ukf" if "ukf" in name.lower() or any(k in params for k in ("alpha", "kappa", "beta")) else "ekf"
        values = {}
        for key, value in params.items():
            if key in NODE_PARAMS:
                values[key] = self.typed(value, NODE_PARAMS[key], key)
        inputs = self.inputs(params)
        self.unknown(params)
        role, world, base = self.frames(values, lines)
        node = FilterNode(
            name=name, kind=kind, line=line, inputs=inputs, lines=lines,
            two_d_mode=_given(values, "two_d_mode"), world_frame=world, frame_role=role, base_link=base,
            frequency=self.frequency(values, lines), gravity=_given(values, "gravitational_acceleration"),
            use_control=_given(values, "use_control"),
            process_noise=values.get("process_noise_covariance"),
            initial_covariance=values.get("initial_estimate_covariance"),
        )  # fmt: skip
        for p in node_findings(node):
            self.problems.append(p)
        mine = tuple(p for p in self.problems[before:] if p.severity == "warning")
        from dataclasses import replace

        return replace(node, findings=mine)

    def frequency(self, values: dict, lines: dict) -> float:
        f = values.get("frequency")
        if f is None:
            return DEFAULTS["frequency"]
        if not f > 0:
            self.fail(lines["frequency"], "frequency", f"must be above 0 Hz, got {f:g}")
            return DEFAULTS["frequency"]
        return f

    def frames(self, values: dict, lines: dict) -> tuple:
        names = {k: values.get(k) or DEFAULTS.get(k) for k in ("map_frame", "odom_frame", "base_link_frame")}
        world = values.get("world_frame") or names["odom_frame"]
        if len(set(names.values())) < 3:
            self.warn(lines.get("map_frame", lines.get("odom_frame", 1)), "map_frame",
                      "map_frame, odom_frame and base_link_frame must differ (robot_localization logs "
                      "'Invalid frame configuration')")  # fmt: skip
        return ("odom" if world == names["odom_frame"] else "map"), world, names["base_link_frame"]

    def inputs(self, params: dict) -> tuple:
        topics: dict = {}
        for key, value in params.items():
            m = INPUT.match(key)
            if m:
                topics[(m.group(1), int(m.group(2)))] = (key, value)
        out = []
        for family in FAMILIES:
            numbers = sorted(n for f, n in topics if f == family)
            expected = 0
            for n in numbers:
                key, value = topics[(family, n)]
                if n != expected:
                    self.warn(value.key_line, key, f"robot_localization reads {family}0, {family}1, ... and stops at "
                                                   f"the first gap (no {family}{expected}): {key} is never read; "
                                                   f"rename it {family}{expected}")  # fmt: skip
                    continue
                expected += 1
                topic = self.typed(value, "string", key)
                if topic is not None:
                    out.append(self.input(family, n, topic, value.key_line, params))
        return tuple(out)

    def input(self, family: str, n: int, topic: str, line: int, params: dict) -> Input:
        name = f"{family}{n}"
        suffixes = INPUT_SUFFIXES[family]
        got, lines = {}, {name: line}
        for suffix, form in suffixes.items():
            key = name + suffix
            if key in params:
                lines[key] = params[key].key_line
                if suffix == "_config":
                    got["config"] = self.config(params[key], key)
                else:
                    got[suffix] = self.typed(params[key], form, key)
        flags, flag_lines = got.get("config") or ((False,) * 15, (0,) * 15)
        return Input(name, family, topic, line, flags, flag_lines, lines.get(name + "_config", 0),
                     differential=bool(got.get("_differential")), relative=bool(got.get("_relative")),
                     remove_gravity=bool(got.get("_remove_gravitational_acceleration")),
                     pose_use_child_frame=bool(got.get("_pose_use_child_frame")), lines=lines,
                     broken="config" in got and got["config"] is None)  # fmt: skip

    def config(self, value: Value, key: str):
        """``(flags, lines)`` of a ``_config``: 15 booleans."""
        if not value.is_seq:
            self.fail(value.line, key, f"expected a list of 15 true/false, got {_what(value)}")
            return None
        flags, lines, bad = [], [], False
        for i, item in enumerate(value.value):
            where = f"{key}[{i}]"
            if isinstance(item.value, bool):
                flags.append(item.value)
            elif isinstance(item.value, str) and set(item.value.lower().split()) <= {"true", "false"} \
                    and len(item.value.split()) > 1:
                words = item.value.split()
                self.fail(item.line, where, f"{item.value!r} is one string: a comma is missing between "
                                            f"{' and '.join(words)}; write {', '.join(words)}")  # fmt: skip
                bad = True
            elif item.value in (0, 1) and isinstance(item.value, int):
                self.fail(item.line, where, f"{item.value} is a number: write {'true' if item.value else 'false'}")
                bad = True
            else:
                self.fail(item.line, where, f"expected true or false, got {_what(item)}")
                bad = True
            lines.append(item.line)
        if bad:
            return None
        if len(flags) != 15:
            return self.config_length(value, key, flags, lines)
        return tuple(flags), tuple(lines)

    def config_length(self, value: Value, key: str, flags: list, lines: list):
        count = len(flags)
        order = "x y z roll pitch yaw vx vy vz vroll vpitch vyaw ax ay az"
        if self.ros == 1 and count < 15:
            old = " (the old 12-value form, without accelerations)" if count == 12 else ""
            self.warn(value.line, key, f"{count} flags{old}: robot_localization wants 15 ({order}) and reads the "
                                       "missing ones as false; write all 15")  # fmt: skip
            return tuple(flags + [False] * (15 - count)), tuple(lines + [0] * (15 - count))
        self.fail(value.line, key, f"{count} flags; a _config has 15, one per variable: {order}")
        return None

    def unknown(self, params: dict) -> None:
        from observa.vocabulary import did_you_mean

        known = set(NODE_PARAMS)
        names = {f"{f}{n}" for f in FAMILIES for n in range(64)}
        strangers = []
        for key, value in params.items():
            if key in known or INPUT.match(key):
                continue
            m = INPUT_KEY.match(key)
            if m:
                family, n, suffix = m.group(1), m.group(2), m.group(3)
                if suffix not in INPUT_SUFFIXES[family]:
                    options = [f"{family}{n}{s}" for s in INPUT_SUFFIXES[family]]
                    self.warn(value.key_line, key, f"not a parameter of {'an' if family in ('imu', 'odom') else 'a'} {family} input: robot_localization does "
                                                   f"not read it{did_you_mean(key, options, 0.75, '')}")  # fmt: skip
                elif f"{family}{n}" not in params:
                    self.warn(value.key_line, key, f"there is no {family}{n} (its topic) in this node, so it is never "
                                                   f"read; add {family}{n}: <topic> or remove it")  # fmt: skip
                continue
            hint = did_you_mean(key, sorted(known | {k for k in params if INPUT.match(k)}), 0.8, "")
            if not hint and any(key.startswith(f) for f in FAMILIES):
                hint = did_you_mean(key, sorted(names), 0.8, "")
            if hint:
                self.warn(value.key_line, key, f"not a robot_localization parameter: the node ignores it{hint}")
            else:
                strangers.append((key, value.key_line))
        if strangers:  # no near miss: one line for all (a file's own anchors, another node's keys)
            keys = ", ".join(k for k, _ in strangers)
            what = "not a robot_localization parameter" if len(strangers) == 1 else "not robot_localization parameters"
            self.warn(strangers[0][1], strangers[0][0], f"{keys}: {what}; the node ignores "
                                                        f"{'it' if len(strangers) == 1 else 'them'}")  # fmt: skip


_NOT_A_FILTER = ("not a robot_localization filter node: no odomN, poseN, twistN or imuN input and none of its "
                 "parameters")  # fmt: skip


def _is_filter(params: dict) -> bool:
    return any(INPUT.match(k) for k in params) or any(k in params for k in FILTER_MARKS)


def _is_navsat(params: dict) -> bool:
    return any(k in params for k in NAVSAT_MARKS)


def _has_ros2(root: Value, depth: int = 0) -> bool:
    if not root.is_map or depth > NAMESPACE_DEPTH:
        return False
    return any(k == "ros__parameters" or (v.is_map and _has_ros2(v, depth + 1)) for k, v in root.value.items())


def _given(values: dict, key: str):
    v = values.get(key)
    return DEFAULTS[key] if v is None else v
