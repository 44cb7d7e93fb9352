"""``observa check`` on a robot_localization parameter file: each filter node
judged against requirements on its 15 variables, as a layout is.

A required variable holds when the node bounds it (or ``two_d_mode`` fixes
it); with ``tier = "smooth_motion"`` a variable learnt only with motion
holds too.  ``max_sigma`` bounds its σ after ``duration`` seconds (60 by
default), SI, angles and their rates in degrees as a layout writes them.
Requirements come from ``--require x,y,yaw`` or a sidecar,
``<file>.requirements.toml``, whose ``[requirements]`` takes
``observable``, ``tier``, ``max_sigma``, ``duration`` and ``node`` (the
nodes it is for, by default every one).  A failure is annotated at the
parameter file's line of the flag at fault: the variable's flag in the
``_config`` of the input that reads it (or its rate), else the node.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from observa.analysis.check.judging import Failure, LayoutCheck, Outcome
from observa.layout import Requirements
from observa.layout.ros.params import VARIABLES

SIDECAR = ".requirements.toml"
SIDECAR_KEYS = ("observable", "tier", "max_sigma", "duration", "node")
DEFAULT_DURATION = 60.0
ANGULAR = ("roll", "pitch", "yaw", "vroll", "vpitch", "vyaw")


@dataclass(frozen=True)
class RosJob:
    """One filter node of a parameter file to judge (what the check pool runs)."""

    source: str
    config: object  # RosConfig
    node: str
    requirements: Requirements
    stated_in: str = ""
    with_sigma: bool = False  # a layout job's: no baseline compares a parameter file

    def cost(self) -> float:
        """Rough seconds: the bound's samples when σ is judged, else the verdicts."""
        n = self.config.node(self.node)
        seconds = 0.2
        if self.requirements.max_sigma:
            seconds += (self.requirements.duration or DEFAULT_DURATION) * n.frequency * 5e-4
        return seconds

    def judge(self) -> LayoutCheck:
        return judge_node(self.source, self.config, self.node, self.requirements, self.stated_in)


def sidecar_of(path: str) -> Path:
    p = Path(path)
    return p.with_name(p.name.rsplit(".", 1)[0] + SIDECAR)


def read_requirements(path: str) -> tuple:
    """``(Requirements or None, nodes or None, problems)`` of ``path``'s sidecar."""
    from observa.errors import LayoutError
    from observa.layout.decoding import read_table
    from observa.vocabulary import did_you_mean

    side = sidecar_of(path)
    if not side.is_file():
        return None, None, []
    try:
        table = read_table(side)
    except LayoutError as exc:
        return None, None, exc.problems
    problems = []
    req = table.get("requirements")
    for key in table:
        if key != "requirements":
            problems.append(f"{side}: {key}: unknown key; a sidecar holds [requirements]")
    if not isinstance(req, dict):
        return None, None, problems + [f"{side}: expected a [requirements] table"]
    for key in req:
        if key not in SIDECAR_KEYS:
            problems.append(f"{side}: requirements.{key}: unknown key{did_you_mean(key, SIDECAR_KEYS)}")
    observable = req.get("observable", [])
    if not isinstance(observable, list) or not all(isinstance(v, str) for v in observable):
        problems.append(f"{side}: requirements.observable: expected a list of variable names (x, y, yaw, ...)")
        observable = []
    problems += variable_problems(observable, f"{side}: requirements.observable")
    bounds = req.get("max_sigma", {})
    if not isinstance(bounds, dict):
        problems.append(f"{side}: requirements.max_sigma: expected a table, variable = σ (SI, angles in degrees)")
        bounds = {}
    problems += variable_problems(list(bounds), f"{side}: requirements.max_sigma")
    for v, b in bounds.items():
        if isinstance(b, bool) or not isinstance(b, (int, float)) or not b > 0 or not math.isfinite(b):
            problems.append(f"{side}: requirements.max_sigma.{v}: expected a σ above 0, got {b!r}")
    tier = req.get("tier", "any_motion")
    if tier not in ("any_motion", "smooth_motion"):
        problems.append(f"{side}: requirements.tier: 'any_motion' (bounded only) or 'smooth_motion' (learnt "
                        f"with motion too), got {tier!r}")  # fmt: skip
    duration = req.get("duration")
    if duration is not None and (isinstance(duration, bool) or not isinstance(duration, (int, float))
                                 or not 0 < duration <= 3600):  # fmt: skip
        problems.append(f"{side}: requirements.duration: seconds above 0, at most 3600, got {duration!r}")
    nodes = req.get("node")
    if isinstance(nodes, str):
        nodes = [nodes]
    if not observable and not bounds:
        problems.append(f"{side}: requirements: nothing to check: give observable or max_sigma")
    if problems:
        return None, None, problems
    return Requirements(view="ros", observable=tuple(observable), tier=tier,
                        max_sigma=tuple((v, float(b)) for v, b in bounds.items()),
                        duration=None if duration is None else float(duration)), nodes, []  # fmt: skip


def variable_problems(names, where: str) -> list:
    from observa.vocabulary import did_you_mean

    return [f"{where}: {v!r} is not one of robot_localization's variables{did_you_mean(v, VARIABLES)}"
            for v in names if v not in VARIABLES]  # fmt: skip


def judge_node(source: str, config, name: str, req: Requirements, stated_in: str = "") -> LayoutCheck:
    from observa.analysis.ros import analyze_node

    node = config.node(name)
    duration = (req.duration or DEFAULT_DURATION) if req.max_sigma else None
    report = analyze_node(node, duration)
    variables = report.variables
    held = {v for v, x in variables.items()
            if x.verdict in ("bounded", "fixed") or (req.tier == "smooth_motion" and x.verdict == "with_motion")}
    stated = ("requirements",) if not stated_in else ()
    outcomes = []
    if req.observable:
        missing = [v for v in req.observable if v not in held]
        failures = tuple(Failure(_why(v, variables[v], node), stated + ("observable",) if stated else (),
                                 _line(node, report, v)) for v in missing)  # fmt: skip
        summary = (f"{len(req.observable)} variables held" if not missing else
                   f"{len(missing)} of {len(req.observable)} not held: {' '.join(missing)}")
        outcomes.append(Outcome("observable", "failed" if missing else "passed", summary,
                                stated + ("observable",) if stated else (), failures))  # fmt: skip
    for v, bound in req.max_sigma:
        sigma = variables[v].sigma
        shown = math.degrees(sigma) if sigma is not None and v in ANGULAR else sigma
        unit = _unit(v)
        ok = shown is not None and shown <= bound
        text = (f"σ({v}) = {shown:.3g} {unit} after {duration:g} s, above {bound:g}" if shown is not None
                else f"σ({v}): no finite bound after {duration:g} s")
        where = stated + ("max_sigma", v) if stated else ()
        outcomes.append(Outcome(f"max_sigma.{v}", "passed" if ok else "failed",
                                f"σ({v}) = {shown:.3g} {unit} ≤ {bound:g}" if ok else text, where,
                                () if ok else (Failure(text, where, _line(node, report, v)),), bound, shown, unit))
    from observa.layout.ros.params import UNITS

    return LayoutCheck(
        source=source, name=node.name, view="ros", requirements=req, outcomes=tuple(outcomes),
        states=VARIABLES, verdicts={v: x.verdict for v, x in variables.items()}, tier={},
        sigma={v: x.sigma for v, x in variables.items()} if duration else {},
        sigma_basis=f"bound after {duration:g} s of motion" if duration else "",
        units=dict(UNITS) if duration else {}, shown_units={v: _unit(v) for v in VARIABLES},
        stated_in=stated_in,
    )  # fmt: skip


def _why(v: str, x, node) -> str:
    if x.verdict == "drifting":
        growth = f", σ growing as t^{x.growth['power']:.2f}" if x.growth else ""
        read = f"read by {', '.join(x.sources)} only as a rate" if x.sources else "no input reads it or its rate"
        return f"{v} drifts ({read}{growth})"
    if x.verdict == "with_motion":
        return f"{v} is learnt only while the robot moves (tier = \"smooth_motion\" accepts that)"
    return f"{v}: {x.verdict}"


def _line(node, report, v: str) -> int:
    """The flag at fault: ``v``'s flag in the config of the input that reads it
    or its rate, else the first input's, else the node's line."""
    sources = [i for i in node.inputs if i.name in report.variables[v].sources] or list(node.inputs)
    for i in sources:
        if i.config_line:
            return i.line_of(v)
    return node.line


def _unit(v: str) -> str:
    from observa.layout.ros.params import UNITS

    unit = UNITS[v]
    return {"rad": "deg", "rad/s": "deg/s"}.get(unit, unit)
