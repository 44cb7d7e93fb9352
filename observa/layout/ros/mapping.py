"""A robot_localization filter node as an observa layout.

What each input fuses, after the node's own masking, becomes a sensor of
the kind that reads it:

- an absolute pose (``odomN``, ``poseN``): ``pose``, axes among ``x y z roll
  pitch yaw`` (``_relative``: with an offset per reading, anchored by the
  node's start as robot_localization anchors it: its prior σ is the
  ``initial_estimate_covariance`` of that variable); a position alone
  (GPS odometry from navsat_transform) is the same reading as a ``gnss``
  fix of that point, and becomes one;
- a ``_differential`` pose, which the node differentiates and fuses as a
  velocity: ``twist`` (x → vx, ..., yaw → wz), an IMU's orientation as a
  ``gyroscope``;
- a twist (``twistN``, an odometry's twist): ``twist``, vroll vpitch vyaw
  → wx wy wz;
- an IMU: ``orientation`` (its attitude), ``gyroscope`` (angular
  velocity), ``accelerometer`` with ``gravity_removed`` (the node fuses the
  reading as the body's linear acceleration: with
  ``_remove_gravitational_acceleration`` it subtracts gravity with the
  IMU's own attitude, without it it takes gravity for acceleration; either
  way nothing of tilt reaches the state from it).

``two_d_mode`` is the ``[motion]`` envelope ``planar = true``; what it
overwrites (z, roll, pitch, vz, vroll, vpitch, az) no sensor reads.  Each
sensor sits at the origin, in the body frame (the node transforms every
message into ``base_link``), unless the noise file names its topic's link
in ``--urdf``.  Noise: the message's covariance, which exists only at run
time, so the noise file's σ or the kind's default, said as assumed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from observa.layout.ros.params import DIFFERENTIATED, ORIENTATION, POSE, TWIST, TWO_D_FIXED

def kind_for(role: str):
    """``(name, SensorKind)`` of the kind that stands for ``role`` of a node's
    inputs (:class:`observa.sensors.kind.RosInput`)."""
    from observa.sensors import REGISTRY

    found = [(name, k) for name, k in REGISTRY.items() if k.ros is not None and k.ros.role == role]
    if len(found) != 1:
        raise LookupError(f"{len(found)} sensor kinds stand for a node's {role}: one should")
    return found[0]


#: A noise file's families of variables, by the ROS messages' field names (pairs: "orientation" is
#: also the name of a kind, which no module outside it may key a table by).
FAMILY_VARIABLES = dict((("position", ("x", "y", "z")), ("orientation", ORIENTATION),
                         ("linear_velocity", ("vx", "vy", "vz")), ("angular_velocity", ("vroll", "vpitch", "vyaw")),
                         ("linear_acceleration", ("ax", "ay", "az"))))  # fmt: skip


@dataclass(frozen=True)
class Part:
    """One sensor a node's input becomes."""

    name: str
    type: str
    input: str  # odom0, imu1, ...
    topic: str
    variables: tuple  # robot_localization variables it reads
    table: dict  # its [[sensors]] table
    line: int  # the _config line
    assumed: tuple = ()  # variables whose σ is the kind's default


@dataclass(frozen=True)
class Plan:
    """A node as a layout table, and where each sensor came from."""

    node: str
    table: dict
    parts: tuple
    notes: tuple = field(default=())

    @property
    def assumed(self) -> tuple:
        return tuple(p for p in self.parts if p.assumed)


def plan(node, noise: dict | None = None, links: dict | None = None) -> Plan:
    """The layout of a :class:`~observa.layout.ros.config.FilterNode`.

    ``noise``: ``{topic: {variable: σ}}`` (SI; :func:`~observa.layout.ros.noise.read_noise`);
    ``links``: ``{topic: (position, rotation)}``, the poses of the topics'
    frames in the body frame (from ``--urdf``).
    """
    noise, links = noise or {}, links or {}
    parts: list = []
    for i in node.inputs:
        kept = [v for v in i.carried if not (node.two_d_mode and v in TWO_D_FIXED)]
        pose = [v for v in kept if v in POSE]
        rates = [v for v in kept if v in TWIST]
        accel = [v for v in kept if v not in POSE and v not in TWIST]
        sigma = noise.get(i.topic, {})
        where = links.get(i.topic)

        def part(role: str, suffix: str, variables: list, sources: list | None = None, relative: bool = False):
            return _split(i, role, suffix, variables, sigma, where, sources, relative, node)

        if pose and i.differential:  # the node differentiates the pose: rates
            parts += part("rates" if i.family == "imu" else "twist", "delta", [DIFFERENTIATED[v] for v in pose], pose)
        elif pose and i.family == "imu":
            parts += part("attitude", "attitude", pose, relative=i.relative)
        elif pose and set(pose) <= {"x", "y", "z"} and not i.relative:  # where a point is: a GNSS fix's reading
            parts += part("position", "position", pose)
        elif pose:
            parts += part("pose", "pose", pose, relative=i.relative)
        if rates:
            parts += part("rates" if i.family == "imu" else "twist", "gyro" if i.family == "imu" else "twist", rates)
        if accel:
            parts += part("acceleration", "accel", accel)
    table: dict = {"name": node.name}
    walk = acceleration_walk(node)
    if walk is not None:
        table["model"] = {"a_random_walk": walk}
    if node.two_d_mode:
        table["motion"] = {"planar": True}
    table["sensors"] = [p.table for p in parts]
    notes = []
    if not parts:
        notes.append("no input fuses anything the node keeps: the layout has no sensor")
    return Plan(node.name, table, tuple(parts), tuple(notes))


def _split(i, role: str, suffix: str, variables: list, sigma: dict, where, sources: list | None, relative: bool,
           node) -> list:  # fmt: skip
    """The kind that stands for ``role`` reading ``variables``: one sensor per
    distinct σ among them (a layout gives one σ per sensor)."""
    kind, k = kind_for(role)
    rows = k.ros.row_of()
    sources = sources or variables  # the variables of the message they come from (a differential pose's)
    groups: dict = {}
    for v, source in zip(variables, sources):
        groups.setdefault(sigma.get(source), []).append((v, source))
    out = []
    for n, (sd, members) in enumerate(groups.items()):
        name = f"{i.name}_{suffix}" + (f"{n + 1}" if len(groups) > 1 else "")
        table: dict = {"type": kind, "name": name}
        if k.position_required:  # its point enters its reading
            table["position"] = list(where[0]) if where else [0.0, 0.0, 0.0]
        if where and any(where[1]) and k.mounted:  # a fix is in world axes: no mounting
            table["rotation"] = list(where[1])
        table["axes"] = [rows[v] for v, _ in members]
        if sd is not None:
            table["noise"] = float(sd)
        table.update(dict(k.ros.options))
        if relative and k.ros.relative:  # its offset: the key that stores the bias, and the one of its prior
            keys = {key.target: key.name for key in k.keys}
            table[keys["bias"]] = True
            table[keys["bias_sigma"]] = _start_sigma(node, [s for _, s in members])
        assumed = () if sd is not None else tuple(s for _, s in members)
        out.append(Part(name, kind, i.name, i.topic, tuple(s for _, s in members), table,
                        i.config_line or i.line, assumed))  # fmt: skip
    return out


def _start_sigma(node, variables: list) -> float:
    """The largest initial σ among ``variables``: how well the node's start
    anchors a relative input (robot_localization's default variance 1e-9)."""
    from observa.layout.ros.params import INITIAL_COVARIANCE_DEFAULT, VARIABLES

    P = node.initial_covariance
    variances = [P[VARIABLES.index(v)][VARIABLES.index(v)] if P else INITIAL_COVARIANCE_DEFAULT for v in variables]
    return float(max(variances)) ** 0.5


def acceleration_walk(node) -> float | None:
    """observa's acceleration random walk (m/s² per √s) from the node's process
    noise of ax ay az (m²/s⁴ per s, robot_localization's default where it
    gives none): the largest of those it estimates.  The rest of its process
    noise has no counterpart in observa's motion model (white jerk)."""
    from observa.layout.ros.params import PROCESS_NOISE_DEFAULT

    if node.process_noise is None:
        q = list(PROCESS_NOISE_DEFAULT[12:])
    else:
        q = [node.process_noise[k][k] for k in (12, 13, 14)]
    if node.two_d_mode:
        q = q[:2]
    top = max(q)
    return float(top**0.5) if top > 0 else None
