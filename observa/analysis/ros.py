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

σ is ``observa sigma``'s posterior Cramér–Rao bound of that layout (the
best any filter can do with these inputs at the assumed noise) after
``duration`` seconds of the simulator's generic motion (held to
``two_d_mode``'s plane): each input at its rate (the node's ``frequency``
where the noise file gives none), from ``[prior]`` (the node's
``initial_estimate_covariance``), with its acceleration process noise as
observa's acceleration random walk (:mod:`observa.layout.ros.mapping`).
It is not robot_localization's own covariance, which adds its
``process_noise_covariance`` to every variable.  A drifting variable's
growth is ``observa sigma``'s drift, the power law ``σ ≈ rate · t^power``
fitted over the second half of the run.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from observa.errors import InputError
from observa.layout.ros.params import TWO_D_FIXED, VARIABLES

VERDICTS = ("bounded", "with_motion", "drifting", "fixed")
#: Longest run (s) ``duration`` may ask for.
MAX_DURATION = 3600.0


@dataclass(frozen=True)
class Variable:
    name: str
    verdict: str
    sigma: float | None  # SI (radians for angles), at the end of the run
    growth: dict | None = None  # drifting: {"rate": σ at 1 s, "power": k, "percent_of_distance": % or None}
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
        return NodeReport(node, variables, p, duration, node.frequency, node.findings + p.findings)
    layout = layout_from_dict(p.table, node.name)
    verdicts = _verdicts(node, layout, seed)
    if duration is None:
        variables = {v: Variable(v, verdicts[v], None, None, _sources(p, v)) for v in VARIABLES}
        return NodeReport(node, variables, p, 0.0, node.frequency, node.findings + p.findings)
    bound = _bound(node, layout, duration, seed)
    variables = {}
    for v in VARIABLES:
        sigma, growth = bound[v]
        end = sigma if np.isfinite(sigma) else None
        variables[v] = Variable(v, verdicts[v], end, growth if verdicts[v] == "drifting" else None, _sources(p, v))
    return NodeReport(node, variables, p, duration, node.frequency, node.findings + p.findings)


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


def _bound(node, layout, duration: float, seed: int) -> dict:
    """``{variable: (σ at the end, growth or None)}``: ``observa sigma``'s bound
    of the node's layout (:func:`observa.filter.bound.bound_over_time`, the
    ``excite`` motion at the layout's rate, the node's ``frequency``).

    A variable that is a state of observa's (``x y z``, the angles, the body
    rates) has its σ and its drift; the body-frame velocity and acceleration
    are functions of the world's and of the attitude: σ ``√(gᵀ P g)`` from the
    covariance at the end, and the drift of the world-frame triple they are
    turned from (the fastest of the three)."""
    from observa.filter.bound import bound_over_time
    from observa.layout.ros.mapping import STATES, TURNED

    if duration * layout.rate < 10:
        raise InputError(f"{duration:g} s at the node's {layout.rate:g} Hz is fewer than 10 samples: give a longer "
                         "one", about="duration")  # fmt: skip
    b = bound_over_time(layout, "excite", duration, layout.rate, seed)
    end = b.sigma[-1]
    out = {}
    for v in VARIABLES:
        if v in STATES:
            j = b.states.index(STATES[v])
            out[v] = (float(end[j]), _growth(b.drift.get(STATES[v])))
    finite = b.end_covariance is not None and bool(np.all(np.isfinite(b.end_covariance)))
    if finite:
        from observa.model.physical import PhysicalModel

        grads = gradients(PhysicalModel.of(layout), b.end_state)
    for body, states in TURNED.items():
        drifts = [b.drift[s] for s in states if s in b.drift]
        fastest = max(drifts, key=lambda d: d.rate * duration**d.power) if drifts else None
        for v in body:
            g = grads[v] if finite else None
            sigma = float(np.sqrt(max(g @ b.end_covariance @ g, 0.0))) if finite else float("inf")
            out[v] = (sigma, _growth(fastest))
    return out


def _growth(drift) -> dict | None:
    """The bound's :class:`~observa.filter.bound.Drift` as ``{"rate", "power",
    "percent_of_distance"}`` (σ ≈ rate · t^power over the run's second half)."""
    if drift is None:
        return None
    return {"rate": drift.rate, "power": drift.power, "percent_of_distance": drift.percent_of_distance}
