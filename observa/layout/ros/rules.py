"""robot_localization's own rules of configuration, as warnings at the line.

Each is a check the node makes itself at start-up (``ros_filter.cpp``:
inputs that fuse nothing, several absolute sources of one pose variable, a
pose variable neither it nor its velocity measured), what the node does
silently (``two_d_mode`` overwriting z, roll, pitch and their rates with
zero in every measurement; the message types' missing fields), or what its
documentation asks for (one absolute orientation source and the others
``_differential``; an odometry's twist, not its pose, when the pose is
integrated from it; gravity removed from an accelerometer's reading).
"""

from __future__ import annotations

from observa.layout.ros.params import (
    ACCELERATION, ANGULAR_VELOCITY, DIFFERENTIATED, FAMILIES, ORIENTATION, POSE, POSITION, TWIST, TWO_D_FIXED,
)  # fmt: skip
from observa.layout.ros.yamltext import Problem


def _warn(line: int, key: str, message: str) -> Problem:
    return Problem(line, key, message, "warning")


def absolute_pose(node) -> dict:
    """``{variable: [input, ...]}``: the inputs that fuse each pose variable
    as an absolute measurement (not ``_differential``)."""
    out: dict = {v: [] for v in POSE}
    for i in node.inputs:
        if i.differential:
            continue
        for v in i.carried:
            if v in POSE:
                out[v].append(i)
    return out


def velocity_sources(node) -> dict:
    """``{velocity variable: [input, ...]}``: twists, odometry twists, IMU
    rates, and the velocities a ``_differential`` pose is fused as."""
    out: dict = {v: [] for v in TWIST}
    for i in node.inputs:
        for v in i.carried:
            if v in TWIST:
                out[v].append(i)
            elif v in POSE and i.differential:
                out[DIFFERENTIATED[v]].append(i)
    return out


def node_findings(node) -> list:
    """Every rule's warnings on one :class:`~observa.layout.ros.config.FilterNode`."""
    out = []
    for i in node.inputs:
        if not i.broken:  # its _config's error is said already; what it fuses is unknown
            out += _input_findings(node, i)
    if not any(i.broken for i in node.inputs):  # else what the node fuses is not known
        out += _absolute_sources(node)
        out += _unmeasured(node)
    if node.use_control:
        out.append(_warn(node.line_of("use_control"), "use_control",
                         "the control term (cmd_vel turned into an acceleration) is not modelled: observa's "
                         "verdicts are those of the node without it"))  # fmt: skip
    return out


def _input_findings(node, i) -> list:
    out = []
    config = f"{i.name}_config"
    if not i.config_line:
        return [_warn(i.line, i.name, f"{i.name} has no {config}, so it fuses nothing (robot_localization: 'all "
                                      f"update variables are false'); give {config}")]  # fmt: skip
    if not i.fuses:
        return [_warn(i.config_line, config, f"every flag is false: {i.name} fuses nothing; set the variables it "
                                             "should fuse to true")]  # fmt: skip
    carried = FAMILIES[i.family][1]
    for v in i.fuses:
        if v not in carried:
            out.append(_warn(i.line_of(v), config, f"{v} is true, but a {i.message} carries no {_field(v)}: the node "
                                                   f"ignores it; set it false"))  # fmt: skip
    if not i.carried:
        out.append(_warn(i.config_line, config, f"{i.name} fuses nothing its {i.message} carries"))
    if i.differential and i.relative:
        out.append(_warn(i.lines.get(f"{i.name}_relative", i.line), f"{i.name}_relative",
                         "both _differential and _relative are true: robot_localization uses differential "
                         "(and logs an error); set one"))  # fmt: skip
    pose = [v for v in i.carried if v in POSE]
    if i.differential and not pose:
        out.append(_warn(i.lines.get(f"{i.name}_differential", i.line), f"{i.name}_differential",
                         f"{i.name} fuses no pose variable, so _differential does nothing"))  # fmt: skip
    twist = [v for v in i.carried if v in TWIST]
    if i.family == "odom" and pose and twist:
        out.append(_warn(i.config_line, config, f"{i.name} fuses both its pose ({', '.join(pose)}) and its twist "
                                                f"({', '.join(twist)}): an odometry integrates its pose from its "
                                                "twist, so one measurement counts twice; fuse the twist only "
                                                "(robot_localization's advice for wheel odometry)"))  # fmt: skip
    if node.two_d_mode:
        thrown = [v for v in i.carried if v in TWO_D_FIXED]
        if thrown:
            out.append(_warn(i.line_of(thrown[0]), config, f"two_d_mode replaces {', '.join(thrown)} with 0 in "
                                                           f"every measurement, so what {i.name} reads of "
                                                           f"{'it' if len(thrown) == 1 else 'them'} is thrown "
                                                           f"away; set {'it' if len(thrown) == 1 else 'them'} false"))  # fmt: skip
    accel = [v for v in i.carried if v in ACCELERATION and not (node.two_d_mode and v in TWO_D_FIXED)]
    if i.family == "imu" and accel and not i.remove_gravity:
        out.append(_warn(i.line_of(accel[0]), config, f"{i.name} fuses {', '.join(accel)} without "
                                                      f"{i.name}_remove_gravitational_acceleration: true, so "
                                                      f"the node takes gravity ({node.gravity:g} m/s² up) for "
                                                      "an acceleration; set it true"))  # fmt: skip
    return out


def _absolute_sources(node) -> list:
    out = []
    for v, inputs in absolute_pose(node).items():
        if len(inputs) < 2 or (node.two_d_mode and v in TWO_D_FIXED):
            continue
        names = ", ".join(i.name for i in inputs)
        last = inputs[-1]
        if v in ORIENTATION:
            advice = (f"robot_localization's advice: one absolute source and {len(inputs) - 1} differential "
                      f"(set _differential: true on {len(inputs) - 1} of them)")  # fmt: skip
        else:
            advice = "make all but one differential, or fuse it from one"
        out.append(_warn(last.line_of(v), f"{last.name}_config", f"{v} has {len(inputs)} absolute sources ({names}), "
                                                                 "none differential: unless their covariances "
                                                                 f"agree they fight and the estimate jumps; "
                                                                 f"{advice}"))  # fmt: skip
    return out


def _unmeasured(node) -> list:
    """robot_localization's start-up check: 'Neither X nor its velocity is being measured'."""
    out = []
    absolute, velocity = absolute_pose(node), velocity_sources(node)
    for v in POSE:
        if node.two_d_mode and v in TWO_D_FIXED:
            continue
        rate = DIFFERENTIATED[v]
        if not absolute[v] and not velocity[rate]:
            out.append(_warn(node.line, node.name, f"neither {v} nor {rate} is fused: robot_localization warns of "
                                                   "'unbounded error growth'"))  # fmt: skip
    return out


def _field(v: str) -> str:
    if v in POSITION:
        return "position"
    if v in ORIENTATION:
        return "orientation"
    if v in ANGULAR_VELOCITY:
        return "angular velocity"
    if v in ACCELERATION:
        return "acceleration"
    return "linear velocity"
