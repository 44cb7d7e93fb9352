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

#: robot_localization's twist variables as a twist's readings.
TWIST_ROWS = {"vx": "vx", "vy": "vy", "vz": "vz", "vroll": "wx", "vpitch": "wy", "vyaw": "wz"}
GYRO_ROWS = {"vroll": "x", "vpitch": "y", "vyaw": "z", "roll": "x", "pitch": "y", "yaw": "z"}
ACCEL_ROWS = {"ax": "x", "ay": "y", "az": "z"}
ACCEL_POSITION = {"x": "x", "y": "y", "z": "z"}
#: A noise file's families of variables.
FAMILY_VARIABLES = {"position": ("x", "y", "z"), "orientation": ORIENTATION, "linear_velocity": ("vx", "vy", "vz"),
                    "angular_velocity": ("vroll", "vpitch", "vyaw"), "linear_acceleration": ("ax", "ay", "az")}  # fmt: skip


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
        if pose and i.differential:
            rates_of_pose = [DIFFERENTIATED[v] for v in pose]
            if i.family == "imu":
                parts += _split(i, "gyroscope", "rates", rates_of_pose, GYRO_ROWS, sigma, where, pose)
            else:
                parts += _split(i, "twist", "delta", rates_of_pose, TWIST_ROWS, sigma, where, pose)
        elif pose and i.family == "imu":
            parts += _split(i, "orientation", "attitude", pose, None, sigma, where, relative=i.relative, node=node)
        elif pose and set(pose) <= {"x", "y", "z"} and not i.relative:  # where a point is: a GNSS fix's reading
            parts += _split(i, "gnss", "position", pose, ACCEL_POSITION, sigma, where)
        elif pose:
            parts += _split(i, "pose", "pose", pose, None, sigma, where, relative=i.relative, node=node)
        if rates and i.family == "imu":
            parts += _split(i, "gyroscope", "gyro", rates, GYRO_ROWS, sigma, where)
        elif rates:
            parts += _split(i, "twist", "twist", rates, TWIST_ROWS, sigma, where)
        if accel:
            parts += _split(i, "accelerometer", "accel", accel, ACCEL_ROWS, sigma, where)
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


def _split(i, kind: str, suffix: str, variables: list, rows: dict | None, sigma: dict, where,
           sources: list | None = None, relative: bool = False, node=None) -> list:  # fmt: skip
    """One sensor per distinct σ among ``variables`` (a layout gives one σ per
    sensor, or one per family of rows)."""
    sources = sources or variables  # the variables of the message they come from (a differential pose's)
    groups: dict = {}
    for v, source in zip(variables, sources):
        groups.setdefault(sigma.get(source), []).append((v, source))
    out = []
    for k, (sd, members) in enumerate(groups.items()):
        name = f"{i.name}_{suffix}" + (f"{k + 1}" if len(groups) > 1 else "")
        table: dict = {"type": kind, "name": name}
        if kind in ("pose", "twist", "accelerometer", "gnss"):  # the kinds whose point enters their reading
            table["position"] = list(where[0]) if where else [0.0, 0.0, 0.0]
        if where and any(where[1]) and kind != "gnss":  # a fix is in world axes: no mounting
            table["rotation"] = list(where[1])
        table["axes"] = [rows[v] if rows else v for v, _ in members]
        if sd is not None:
            table["noise"] = float(sd)
        if kind == "accelerometer":
            table["gravity_removed"] = True
        if relative:
            table["relative"] = True
            table["offset_sigma"] = _start_sigma(node, [s for _, s in members])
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
