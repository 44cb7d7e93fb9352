"""``observa ros export``: a layout as a robot_localization filter node
(ROS 2 parameters) whose inputs fuse exactly what each sensor can give,
with a comment on every flag.

Each sensor becomes the input its driver publishes: a gyroscope, an
accelerometer or an orientation an ``imuN`` (sensor_msgs/Imu), a twist or
a DVL a ``twistN``, a pose a ``poseN``, a GNSS fix an ``odomN`` (as
navsat_transform publishes it), a depth sensor or a barometer a ``poseN``
of z.  A flag is true where the sensor reads that variable in its own
frame (the message's frame: the node turns it into ``base_link`` with tf).
What robot_localization cannot take (a magnetometer's field, ranges,
bearings, a floor's distance, the zero-rate assumption) is named in a
comment, with why.  ``[motion] planar`` is ``two_d_mode``; ``nonholonomic``
has no parameter, said where it would be.  Topics are the sensors' names
(rename them to the drivers'); every number is written as a double, as
ROS 2 wants.
"""

from __future__ import annotations

from observa.layout.ros.params import FAMILIES, VARIABLES

def export_text(layout, node: str = "ekf_filter_node") -> str:
    """robot_localization parameters for ``layout``, as YAML text."""
    from observa.sensors import REGISTRY

    counts: dict = {}
    inputs = []  # (family, index, sensor, flags {variable: axis}, its kind's RosInput)
    notes = []
    for s in layout.sensors:
        ros = REGISTRY[s.type].ros
        if ros is None:
            notes.append(f"# {s.name} ({s.type}): {REGISTRY[s.type].ros_absent or 'robot_localization has no input for it'}")
            continue
        index = counts.get(ros.family, 0)
        counts[ros.family] = index + 1
        rows = dict(ros.variables)
        flags = {rows[a]: a for a in s.axes if a in rows}
        inputs.append((ros.family, index, s, flags, ros))
    env = layout.envelope
    out = [f"# robot_localization parameters for {layout.name or layout.source}, written by observa ros export:",
           "# each input fuses what its sensor reads, in the message's frame; rename the topics to your drivers'.",
           f"{node}:", "  ros__parameters:", "    frequency: 30.0",
           f"    two_d_mode: {'true' if env.planar else 'false'}" + ("  # [motion] planar: z, roll, pitch and their "
                                                                    "rates held at zero" if env.planar else ""),
           "    world_frame: odom", "    odom_frame: odom", "    base_link_frame: base_link"]  # fmt: skip
    if env.nonholonomic:
        out.append("    # [motion] nonholonomic has no parameter: fuse the wheel odometry's vy and vz (zero, with a "
                   "small covariance) to hold it")  # fmt: skip
    for family, index, s, flags, ros in inputs:
        name = f"{family}{index}"
        out += ["", f"    {name}: {s.name}/data  # {s.type} {s.name}: a {FAMILIES[family][0]}"]
        out += _config(name, family, s, flags)
        if family == "imu" and {"ax", "ay", "az"} & set(flags):
            remove = "false" if s.option("gravity_removed") else "true"
            why = "the driver removed it" if s.option("gravity_removed") else "the reading is specific force"
            out.append(f"    {name}_remove_gravitational_acceleration: {remove}  # {why}")
        if s.bias and ros.relative:
            out.append(f"    {name}_relative: true  # an unknown offset: its changes, from the first reading")
        elif s.bias:
            out.append(f"    # {s.name}'s bias (bias = true): robot_localization estimates none; its driver must "
                       "remove it")  # fmt: skip
    if notes:
        out += ["", *notes]
    return "\n".join(out) + "\n"


def _config(name: str, family: str, sensor, flags: dict) -> list:
    carried = FAMILIES[family][1]
    message = FAMILIES[family][0].split("/")[-1]
    opening = f"    {name}_config: ["
    lines = []
    for k, v in enumerate(VARIABLES):
        on = v in flags
        if on:
            why = f"{sensor.name}'s {flags[v]} reading" if flags[v] else f"{sensor.name}'s reading"
        elif v not in carried:
            why = f"{'an' if message[0] in 'AEIOU' else 'a'} {message} carries no {v}"
        else:
            why = f"{sensor.name} does not read it"
        head = opening if k == 0 else " " * len(opening)
        tail = "]" if k == len(VARIABLES) - 1 else ","
        lines.append(f"{head}{'true' if on else 'false'}{tail}".ljust(len(opening) + 7) + f"  # {v}: {why}")
    return lines
