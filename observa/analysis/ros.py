"""What a robot_localization filter node can and cannot estimate, and how well.

Each node becomes a layout (:mod:`observa.layout.ros.mapping`); each of its
15 variables is a function ``g(x)`` of observa's physical state (``x y z``
the position, ``roll pitch yaw``, ``vx vy vz`` the body-frame velocity
``R^T v``, ``vroll vpitch vyaw`` the body rates, ``ax ay az`` the
body-frame acceleration ``R^T a``), and its verdict is read off the dynamic
view's observability matrices: ``g`` is determined when its gradient lies
in their row space.

- ``fixed``: ``two_d_mode`` holds it at zero (z, roll, pitch, vz, vroll,
  vpitch, az): not learnt from any input.
- ``bounded``: determined whatever the motion, and also while the robot
  stands still: its σ stays bounded.
- ``with_motion``: determined along a generic motion (whatever the motion,
  or through its smoothness: the dynamic view's tiers) but not at rest: a
  heading from GPS positions and the body's velocity is learnt only while
  the robot moves.
- ``drifting``: determined by no motion: its σ grows, as the bound shows.

A ``_relative`` input's offset is anchored by the node's start, as
robot_localization anchors it (its first measurement is the state's
start): the verdicts hold it known, the bound gives it the start's σ.

σ is the posterior Cramér–Rao bound (the best any filter can do with these
inputs at the assumed noise) after ``duration`` seconds of the simulator's
generic motion (held to ``two_d_mode``'s plane), every input read at the
node's ``frequency``, from the node's ``initial_estimate_covariance``, with
its acceleration process noise as observa's acceleration random walk.  It
is not robot_localization's own covariance, which adds its
``process_noise_covariance`` to every variable.  A drifting variable's
growth is the power law ``σ ≈ rate · t^power`` fitted over the second half.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from observa.errors import InputError
from observa.layout.ros.params import TWO_D_FIXED, VARIABLES

VERDICTS = ("bounded", "with_motion", "drifting", "fixed")
#: The bound's checkpoints over a run (σ of every variable at each).
CHECKPOINTS = 12
#: Longest run (s) ``duration`` may ask for.
MAX_DURATION = 3600.0


@dataclass(frozen=True)
class Variable:
    name: str
    verdict: str
    sigma: float | None  # SI (radians for angles), at the end of the run
    growth: dict | None = None  # drifting: {"rate": σ at 1 s, "power": k}
    sources: tuple = ()  # the inputs that read it or its rate


@dataclass(frozen=True)
class NodeReport:
    node: object  # FilterNode
    variables: dict  # name -> Variable, in state order
    plan: object  # mapping.Plan
    duration: float
    rate: float
    warnings: tuple = ()

    @property
    def name(self) -> str:
        return self.node.name


@dataclass(frozen=True)
class RosReport:
    source: str
    ros: int
    nodes: tuple
    skipped: tuple
    notes: tuple = field(default=())


def analyze_ros(config, node: str | None = None, duration: float | None = 60.0, noise: dict | None = None,
                links: dict | None = None, seed: int = 0) -> RosReport:  # fmt: skip
    """Every filter node of ``config`` (:class:`~observa.layout.ros.RosConfig`), or the one named ``node``;
    ``duration`` None: the verdicts alone, no σ."""
    from observa.vocabulary import did_you_mean

    if duration is not None and not (np.isfinite(duration) and 0 < duration <= MAX_DURATION):
        raise InputError(f"duration {duration:g} s: above 0 and at most {MAX_DURATION:g} s", about="duration")
    nodes = config.nodes
    if node is not None:
        try:
            nodes = (config.node(node),)
        except KeyError:
            names = [n.name for n in config.nodes]
            raise InputError(f"no filter node {node!r} in {config.source}{did_you_mean(node, names)}",
                             about="node") from None  # fmt: skip
    reports = tuple(analyze_node(n, duration, noise, links, seed) for n in nodes)
    return RosReport(config.source, config.ros, reports, config.skipped)


def analyze_node(node, duration: float | None = 60.0, noise: dict | None = None, links: dict | None = None,
                 seed: int = 0) -> NodeReport:  # fmt: skip
    from observa.layout import layout_from_dict
    from observa.layout.ros.mapping import plan

    p = plan(node, noise, links)
    if not p.parts:
        variables = {v: Variable(v, "fixed" if node.two_d_mode and v in TWO_D_FIXED else "drifting", None)
                     for v in VARIABLES}  # fmt: skip
        return NodeReport(node, variables, p, duration, node.frequency, node.findings)
    layout = layout_from_dict(p.table, node.name)
    verdicts = _verdicts(node, layout, seed)
    if duration is None:
        variables = {v: Variable(v, verdicts[v], None, None, _sources(p, v)) for v in VARIABLES}
        return NodeReport(node, variables, p, 0.0, node.frequency, node.findings)
    sigmas, times = _bound(node, layout, duration, seed)
    variables = {}
    for v in VARIABLES:
        growth = _growth(times, sigmas[v]) if verdicts[v] == "drifting" else None
        end = float(sigmas[v][-1]) if np.isfinite(sigmas[v][-1]) else None
        variables[v] = Variable(v, verdicts[v], end, growth, _sources(p, v))
    return NodeReport(node, variables, p, duration, node.frequency, node.findings)


def _sources(p, variable: str) -> tuple:
    """The inputs that read ``variable``, or its rate (a differential pose reads a rate)."""
    from observa.layout.ros.params import DIFFERENTIATED

    rate = DIFFERENTIATED.get(variable)
    return tuple(dict.fromkeys(part.input for part in p.parts if variable in part.variables or rate in part.variables))


# -- verdicts ----------------------------------------------------------------------------------------


def gradients(model, x: np.ndarray) -> dict:
    """``{variable: dg/dx}`` of robot_localization's 15 variables at ``x``."""
    from observa.model.physical import FEATURES, phi_and_jacobian

    n = len(model.states)
    _, dphi = phi_and_jacobian(x)
    out = {}
    unit = {"x": "p_x", "y": "p_y", "z": "p_z", "roll": "roll", "pitch": "pitch", "yaw": "yaw",
            "vroll": "w_x", "vpitch": "w_y", "vyaw": "w_z"}  # fmt: skip
    body = {"vx": "u_x", "vy": "u_y", "vz": "u_z", "ax": "a_x", "ay": "a_y", "az": "a_z"}  # the feature map's R^T v, R^T a
    for v in VARIABLES:
        g = np.zeros(n)
        if v in unit:
            g[model.states.index(unit[v])] = 1.0
        else:
            g[:18] = dphi[FEATURES.index(body[v])]
        out[v] = g
    return out


def _verdicts(node, layout, seed: int) -> dict:
    from observa.analysis.views.physical import dynamic_matrices
    from observa.model.physical import PhysicalModel, random_state

    model = PhysicalModel.of(layout)
    x = random_state(model, seed)
    rest = x.copy()
    for s in ("v_x", "v_y", "v_z", "a_x", "a_y", "a_z", "w_x", "w_y", "w_z", "alpha_x", "alpha_y", "alpha_z"):
        rest[model.states.index(s)] = 0.0
    anchored = _anchored(layout)
    keep = [j for j, s in enumerate(model.states) if s not in anchored]
    any_motion, smooth = dynamic_matrices(model, x)
    still = dynamic_matrices(model, rest)[0]
    grads, grads_rest = gradients(model, x), gradients(model, rest)
    moving = [_hidden(any_motion[:, keep]), _hidden(smooth[:, keep])]
    resting = _hidden(still[:, keep])
    out = {}
    for v in VARIABLES:
        if node.two_d_mode and v in TWO_D_FIXED:
            out[v] = "fixed"
            continue
        learnt = any(_known(h, grads[v][keep]) for h in moving)
        at_rest = _known(resting, grads_rest[v][keep])
        out[v] = "bounded" if at_rest else "with_motion" if learnt else "drifting"
    return out


#: A gradient is in the row space when its part along the hidden directions is
#: below this, relative (both in the equilibrated coordinates the rank is read in).
KNOWN_RTOL = 1e-6


def _hidden(M: np.ndarray):
    """``(hidden directions, column scale)``: an orthonormal basis of the null
    space of ``M`` in the coordinates :func:`observa.analysis.linalg.structure`
    reads its rank in (rows, then columns, at unit norm), and that scale."""
    from observa.analysis.linalg import RTOL, equilibrate, right_svd, without_negligible

    cleaned, _ = without_negligible(M)
    scaled, scale = equilibrate(cleaned)
    _, sigma, vt = right_svd(scaled)
    rank = int(np.sum(sigma > RTOL * sigma[0])) if sigma.size and sigma[0] > 0 else 0
    return vt[rank:], scale


def _known(hidden, g: np.ndarray) -> bool:
    """Whether ``g · x`` is determined: ``g`` has no part along a hidden direction
    (``d = d' / scale``, so ``g · d = (g / scale) · d'``)."""
    basis, scale = hidden
    gs = g / scale
    norm = np.linalg.norm(gs)
    return norm == 0 or np.linalg.norm(basis @ gs) <= KNOWN_RTOL * norm


def _anchored(layout) -> set:
    """The offset states of relative inputs: anchored by the node's start."""
    from observa.model.symbols import bias_state
    from observa.sensors import REGISTRY

    return {bias_state(s.name, a) for s in layout.sensors if s.bias and not REGISTRY[s.type].linear for a in s.axes}


# -- the bound ---------------------------------------------------------------------------------------


def start_covariance(node, model, x0: np.ndarray) -> np.ndarray:
    """The node's ``initial_estimate_covariance`` as the covariance of observa's
    states at ``x0``: position, angles and rates as they are; the body-frame
    velocity and acceleration turned into the world frame by the start
    attitude; the angular acceleration (not a state of the node's) and the
    offsets of relative inputs (their start's σ) from the layout."""
    from observa.filter.stochastic import prior_sigma
    from observa.layout.ros.params import INITIAL_COVARIANCE_DEFAULT
    from observa.model.kinematics import rotation_zyx_rad

    C = np.array(node.initial_covariance, float) if node.initial_covariance else np.eye(15) * INITIAL_COVARIANCE_DEFAULT
    n = len(model.states)
    G = np.zeros((n, 15))  # observa's state = G · robot_localization's, to first order at x0
    R = rotation_zyx_rad(*x0[9:12])
    G[0:3, 0:3] = np.eye(3)
    G[9:12, 3:6] = np.eye(3)
    G[3:6, 6:9] = R
    G[12:15, 9:12] = np.eye(3)
    G[6:9, 12:15] = R
    P = G @ C @ G.T
    sigma = prior_sigma(model)
    for j in list(range(15, 18)) + list(range(18, n)):  # alpha, offsets, biases
        P[j, j] = sigma[j] ** 2
    return P


def _bound(node, layout, duration: float, seed: int):
    """σ of every variable at :data:`CHECKPOINTS` times: the bound's recursion
    run in segments, each from the covariance the one before ended with."""
    from observa.filter.ekf import run_filter
    from observa.filter.simulate import Motion, record
    from observa.filter.stochastic import process_model
    from observa.filter.verify import check_size
    from observa.model.physical import PhysicalModel

    model = PhysicalModel.of(layout)
    rate = node.frequency
    check_size(len(model.states), duration, rate)
    if duration * rate < 10:
        raise InputError(f"{duration:g} s at the node's {rate:g} Hz is fewer than 10 samples: give a longer one",
                         about="duration")  # fmt: skip
    rec = record(layout, Motion.named("excite", seed), duration, rate, seed)
    absent = np.where(np.isnan(rec.readings), np.nan, 0.0)
    P = start_covariance(node, model, rec.truth[0])
    process = process_model(layout)
    segments = min(CHECKPOINTS, (len(rec.times) - 1) // 4)
    edges = np.unique(np.linspace(0, len(rec.times) - 1, segments + 1).round().astype(int))
    times, track = [], {v: [] for v in VARIABLES}
    for a, b in zip(edges[:-1], edges[1:]):
        readings = absent[a : b + 1].copy()
        if a:
            readings[0] = np.nan  # read at the end of the segment before
        run = run_filter(model, rec.times[a : b + 1], readings, rec.noise, rec.truth[a : b + 1], rec.truth[a], P,
                         process, ideal=True)  # fmt: skip
        P = run.covariance
        grads = gradients(model, rec.truth[b])
        times.append(float(rec.times[b]))
        for v in VARIABLES:
            g = grads[v]
            track[v].append(float(np.sqrt(max(g @ P @ g, 0.0))) if np.all(np.isfinite(P)) else np.inf)
    return {v: np.array(s) for v, s in track.items()}, np.array(times)


def _growth(times: np.ndarray, sigma: np.ndarray) -> dict | None:
    """``{"rate", "power"}`` of ``σ ≈ rate · t^power`` over the run's second half."""
    half = times >= times[-1] / 2
    t, s = times[half], sigma[half]
    if len(t) < 3 or not np.all(np.isfinite(s)) or np.any(s <= 0):
        return None
    power, log_rate = np.polyfit(np.log(t), np.log(s), 1)
    return {"rate": float(np.exp(log_rate)), "power": float(power)}
