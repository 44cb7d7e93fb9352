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
  ``_remove_gravitational_acceleration`` it subtracts gravity turned by the
  message's orientation, or by its own estimate when the message has none,
  a correction it does not linearise; without it it takes gravity for
  acceleration; either way nothing of tilt reaches the state from it).

``two_d_mode`` is the ``[motion]`` envelope ``planar = true``; what it
overwrites (z, roll, pitch, vz, vroll, vpitch, az) no sensor reads.  Each
sensor sits at the origin, in the body frame (the node transforms every
message into ``base_link``), unless ``--urdf`` gives its topic's link; a
pose only with ``odomN_pose_use_child_frame`` (else the node takes it as
the base link's own, and a warning says the offset is not removed).
Noise: the message's covariance, which exists only at run time, so the
noise file's σ or the kind's default, said as assumed.

The node's numbers become the layout's: ``frequency`` is ``[model] rate``
(the steps, and every input's rate where the noise file gives none: the
node takes each message when it arrives, and a parameter file does not
say how often that is); ``initial_estimate_covariance`` is ``[prior]``
(:func:`start_prior`); ``process_noise_covariance`` is the acceleration's
random walk, the rest of it dropped (:func:`process_model`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from observa.layout.ros.params import ACCELERATION, DIFFERENTIATED, ORIENTATION, POSE, TWIST, TWO_D_FIXED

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
    rate: float = 0.0  # Hz: how often it reads
    rate_assumed: bool = True  # the node's frequency, no --noise rate for its topic
    derived: tuple = ()  # sentences: σ worked out from what the noise file gave


@dataclass(frozen=True)
class Plan:
    """A node as a layout table, and where each sensor came from.

    ``notes``: what of the node's parameters the layout cannot say, or says
    differently (for ``observa ros import``'s comments and the docs);
    ``findings``: warnings at a line of the parameter file (``Problem``)."""

    node: str
    table: dict
    parts: tuple
    notes: tuple = field(default=())
    findings: tuple = field(default=())

    @property
    def assumed(self) -> tuple:
        return tuple(p for p in self.parts if p.assumed)

    @property
    def rate_assumed(self) -> tuple:
        """The inputs read at the node's frequency for want of a rate of their own."""
        return tuple(dict.fromkeys(p.input for p in self.parts if p.rate_assumed))


def plan(node, noise: dict | None = None, links: dict | None = None) -> Plan:
    """The layout of a :class:`~observa.layout.ros.config.FilterNode`.

    ``noise``: ``{topic: {"sigma": {variable: σ}, "rate": Hz, "correlation_time": s}}``
    (SI; :func:`~observa.layout.ros.noise.read_noise`; any key may be absent);
    ``links``: ``{topic: (position, rotation)}``, the poses of the topics'
    frames in the body frame (from ``--urdf``).
    """
    noise, links = noise or {}, links or {}
    parts: list = []
    findings: list = []
    for i in node.inputs:
        kept = [v for v in i.carried if not (node.two_d_mode and v in TWO_D_FIXED)]
        pose = [v for v in kept if v in POSE]
        rates = [v for v in kept if v in TWIST]
        accel = [v for v in kept if v not in POSE and v not in TWIST]
        entry = noise.get(i.topic, {})
        sigma = entry.get("sigma", {})
        timing = Timing(entry.get("rate"), entry.get("correlation_time"), node.frequency)
        where = links.get(i.topic)
        at_body = _pose_frame(node, i, pose, where, findings)

        def part(role: str, suffix: str, variables: list, sds: list, relative: bool = False, frame=where,
                 sources: list | None = None, derived: tuple = ()):  # fmt: skip
            return _split(i, role, suffix, variables, sds, frame, timing, relative, node, sources, derived)

        if pose and i.differential:  # the node differentiates the pose: rates
            velocity = [DIFFERENTIATED[v] for v in pose]
            sds, derived = _differential_sigma(i, pose, sigma, timing.rate)
            parts += part("rates" if i.family == "imu" else "twist", "delta", velocity, sds, sources=pose,
                          derived=derived)
        elif pose and i.family == "imu":
            parts += part("attitude", "attitude", pose, [sigma.get(v) for v in pose], relative=i.relative)
        elif pose and set(pose) <= {"x", "y", "z"} and not i.relative:  # where a point is: a GNSS fix's reading
            parts += part("position", "position", pose, [sigma.get(v) for v in pose], frame=at_body)
        elif pose:
            parts += part("pose", "pose", pose, [sigma.get(v) for v in pose], relative=i.relative, frame=at_body)
        if rates:
            parts += part("rates" if i.family == "imu" else "twist", "gyro" if i.family == "imu" else "twist", rates,
                          [sigma.get(v) for v in rates])  # fmt: skip
        if accel:
            parts += part("acceleration", "accel", accel, [sigma.get(v) for v in accel])
    table: dict = {"name": node.name}
    prior, notes = start_prior(node)
    table["prior"] = prior
    model, dropped = process_model(node)
    table["model"] = model
    notes += dropped
    if node.two_d_mode:
        table["motion"] = {"planar": True}
    table["sensors"] = [p.table for p in parts]
    if not parts:
        notes.insert(0, "no input fuses anything the node keeps: the layout has no sensor")
    return Plan(node.name, table, tuple(parts), tuple(notes), tuple(findings))


@dataclass(frozen=True)
class Timing:
    """When an input's messages come: ``given`` Hz from the noise file (else
    the node's ``frequency``), and their error's correlation time (s)."""

    given: float | None
    correlation_time: float | None
    frequency: float

    @property
    def rate(self) -> float:
        return self.given or self.frequency


def _pose_frame(node, i, pose: list, where, findings: list):
    """The frame a pose input's reading is taken at.  robot_localization takes
    a pose (``poseN``, an odometry's pose) as the base link's own, unless
    ``odomN_pose_use_child_frame`` says it is the message's child frame
    (which it then moves to the base link by tf): so its link counts only then."""
    from observa.layout.ros.yamltext import Problem

    if not pose or i.differential or i.family == "imu" or where is None:
        return where
    if i.family == "odom" and i.pose_use_child_frame:
        return where
    if any(abs(float(c)) > 1e-9 for c in list(where[0]) + list(where[1])):
        key = f"{i.name}_pose_use_child_frame" if i.family == "odom" else i.name
        how = (f"set {key}: true to have it move the pose from the child frame by tf" if i.family == "odom"
               else "publish the base link's pose, or fuse it from an odometry input with _pose_use_child_frame")
        findings.append(Problem(i.lines.get(key, i.config_line or i.line), key,
                                f"robot_localization takes {i.name}'s pose ({i.topic}) as {node.base_link}'s own, "
                                f"so its frame's offset from --urdf ({_pose_text(where)}) is not removed; observa "
                                f"reads it at {node.base_link}; {how}", "warning"))  # fmt: skip
    return None


def _pose_text(where) -> str:
    position, rotation = where
    return f"at [{', '.join(f'{float(c):g}' for c in position)}] m, turned [{', '.join(f'{float(c):g}' for c in rotation)}]°"


def _differential_sigma(i, pose: list, sigma: dict, rate: float) -> tuple:
    """σ of the velocities a ``_differential`` pose is fused as: the noise file's
    velocity σ for them, else the pose's turned into the σ of the change between
    two messages over their interval (``√2 σ · rate``, white pose errors)."""
    sds, derived = [], []
    for v in pose:
        velocity = DIFFERENTIATED[v]
        if sigma.get(velocity) is not None:
            sds.append(sigma[velocity])
        elif sigma.get(v) is not None:
            sds.append(2**0.5 * sigma[v] * rate)
            derived.append(v)
        else:
            sds.append(None)
    said = ()
    if derived:
        said = (f"σ of {' '.join(DIFFERENTIATED[v] for v in derived)} from the pose's σ of {' '.join(derived)}: "
                f"√2 σ · {rate:g} Hz, the change between two messages over their interval (white pose errors)",)
    return sds, said


def _split(i, role: str, suffix: str, variables: list, sds: list, where, timing: Timing, relative: bool, node,
           sources: list | None = None, derived: tuple = ()) -> list:  # fmt: skip
    """The kind that stands for ``role`` reading ``variables`` (σ ``sds``, None
    where not given): one sensor per distinct σ among them (a layout gives one
    σ per sensor).  ``sources``: the variables of the message they come from
    (a differential pose's, for its velocities)."""
    kind, k = kind_for(role)
    rows = k.ros.row_of()
    groups: dict = {}
    for v, source, sd in zip(variables, sources or variables, sds):
        groups.setdefault(sd, []).append((v, source))
    out = []
    for n, (sd, pairs) in enumerate(groups.items()):
        members, sources = [v for v, _ in pairs], [s for _, s in pairs]
        name = f"{i.name}_{suffix}" + (f"{n + 1}" if len(groups) > 1 else "")
        table: dict = {"type": kind, "name": name}
        if k.position_required:  # its point enters its reading
            table["position"] = list(where[0]) if where else [0.0, 0.0, 0.0]
        if where and any(where[1]) and k.mounted:  # a fix is in world axes: no mounting
            table["rotation"] = list(where[1])
        table["axes"] = [rows[v] for v in members]
        if sd is not None:
            table["noise"] = float(sd)
        table.update(dict(k.ros.options))
        if timing.given is not None:
            table["rate"] = float(timing.given)
        if timing.correlation_time is not None:
            table["correlation_time"] = float(timing.correlation_time)
        if relative and k.ros.relative:  # its offset: the key that stores the bias, and the one of its prior
            keys = {key.target: key.name for key in k.keys}
            table[keys["bias"]] = True
            table[keys["bias_sigma"]] = _start_sigma(node, sources)
        assumed = () if sd is not None else tuple(sources)
        out.append(Part(name, kind, i.name, i.topic, tuple(sources), table, i.config_line or i.line, assumed,
                        timing.rate, timing.given is None, derived if sd is not None else ()))  # fmt: skip
    return out


def _start_sigma(node, variables: list) -> float:
    """The largest initial σ among ``variables``: how well the node's start
    anchors a relative input."""
    from observa.layout.ros.params import VARIABLES

    variances = _start_variances(node)
    return float(max(variances[VARIABLES.index(v)] for v in variables)) ** 0.5


def _start_variances(node) -> list:
    """The diagonal of ``initial_estimate_covariance`` (robot_localization's
    default 1e-9 where the file gives none), each at least that default: a
    variance of 0 is a state known exactly, which the bound's square root
    cannot start from."""
    from observa.layout.ros.params import INITIAL_COVARIANCE_DEFAULT

    P = node.initial_covariance
    diagonal = [P[k][k] for k in range(15)] if P else [INITIAL_COVARIANCE_DEFAULT] * 15
    return [max(float(d), INITIAL_COVARIANCE_DEFAULT) for d in diagonal]


#: robot_localization's variables → observa's states, where one is the other.
STATES = {"x": "p_x", "y": "p_y", "z": "p_z", "roll": "roll", "pitch": "pitch", "yaw": "yaw", "vroll": "w_x",
          "vpitch": "w_y", "vyaw": "w_z"}  # fmt: skip
#: Body-frame triples and the world-frame states they turn into.
TURNED = {("vx", "vy", "vz"): ("v_x", "v_y", "v_z"), ("ax", "ay", "az"): ("a_x", "a_y", "a_z")}


def start_prior(node) -> tuple:
    """``([prior] table, notes)`` from ``initial_estimate_covariance``: σ of each
    state at the start (SI, angles in degrees, as ``[prior]`` is written).

    Position, angles and body rates are states of both; the node's ``vx vy vz``
    and ``ax ay az`` are in the body frame and observa's ``v``, ``a`` in the
    world's, so each of those takes the largest σ of its triple (exact when the
    three agree, else a ball around the node's ellipsoid whatever the start
    attitude).  Angular acceleration is no variable of the node's: observa's
    default prior.  Off-diagonal terms are dropped (``[prior]`` is per state)."""
    import math

    from observa.layout.ros.params import INITIAL_COVARIANCE_DEFAULT, VARIABLES

    variances = _start_variances(node)
    sigma = {v: variances[k] ** 0.5 for k, v in enumerate(VARIABLES)}
    held = TWO_D_FIXED if node.two_d_mode else ()
    given: dict = {}
    for v, state in STATES.items():
        given[state] = math.degrees(sigma[v]) if v in ORIENTATION else sigma[v]
    notes = []
    for body, world in TURNED.items():
        kept = [v for v in body if v not in held]
        top = max(sigma[v] for v in kept)
        for state in world:
            given[state] = top
        if len({round(sigma[v], 12) for v in kept}) > 1:
            notes.append(f"initial_estimate_covariance: {' '.join(kept)} (body frame) differ; observa's "
                         f"{' '.join(world)} (world frame) each take the largest, {top:.3g}")  # fmt: skip
    P = node.initial_covariance
    if P and any(P[r][c] for r in range(15) for c in range(15) if r != c):
        notes.append("initial_estimate_covariance: its off-diagonal terms are dropped ([prior] is one σ per state)")
    if P and any(P[k][k] < INITIAL_COVARIANCE_DEFAULT for k in range(15)):
        zero = [VARIABLES[k] for k in range(15) if P[k][k] < INITIAL_COVARIANCE_DEFAULT]
        notes.append(f"initial_estimate_covariance: {' '.join(zero)} below 1e-9 taken as 1e-9 (a σ above zero)")
    from observa.vocabulary import KINEMATIC

    return {s: given[s] for s in KINEMATIC if s in given}, notes


def process_model(node) -> tuple:
    """``([model] table, notes)``: the node's ``frequency`` as the steps' rate, and
    its process noise as far as observa's motion model takes it.

    robot_localization adds ``Q dt`` to each of its 15 variables every step: a
    random walk on each.  observa's motion model drives the acceleration
    (white jerk: ``a_random_walk``, m/s² per √s) and the angular acceleration
    (``alpha_random_walk``), and integrates the rest exactly.  So the node's
    ``ax ay az`` terms are the acceleration's random walk (the largest, in the
    world frame, as for the prior); its terms on position, angles and
    velocities (an allowance for model error: wheel slip, a bump) have no
    counterpart and are dropped, and so are those on ``vroll vpitch vyaw`` (a
    random walk of the rates, where observa's rates integrate a random-walk
    angular acceleration): ``alpha_random_walk`` keeps observa's default."""
    from observa.layout.ros.params import PROCESS_NOISE_DEFAULT, VARIABLES

    q = list(PROCESS_NOISE_DEFAULT) if node.process_noise is None else [node.process_noise[k][k] for k in range(15)]
    held = TWO_D_FIXED if node.two_d_mode else ()
    accel = [q[VARIABLES.index(v)] for v in ACCELERATION if v not in held]
    model: dict = {"rate": float(node.frequency)}
    if max(accel) > 0:
        model["a_random_walk"] = float(max(accel) ** 0.5)
    dropped = [v for k, v in enumerate(VARIABLES) if v not in ACCELERATION and v not in held and q[k] > 0]
    given = node.process_noise is not None
    where = "process_noise_covariance" if given else "robot_localization's default process noise"
    notes = [f"{where}: ax ay az as the acceleration's random walk; its terms on {' '.join(dropped)} have no "
             "counterpart in observa's motion model (exact kinematics, white jerk) and are dropped"]  # fmt: skip
    if max(accel) <= 0:
        notes[0] = f"{where}: no process noise on ax ay az: observa's default acceleration random walk"
    return model, notes
