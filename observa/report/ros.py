"""``observa ros --json``: per filter node, each of robot_localization's 15
variables with its verdict, σ (SI: m, rad, m/s, rad/s, m/s²) and growth,
the inputs as read, and the node's own rules as warnings at their line."""

from __future__ import annotations

from observa.numbers import finite



_number = finite


def ros_json(r) -> dict:
    from observa.layout.ros.params import UNITS  # inside: the command's spec imports this module for --help

    return {
        "file": r.source,
        "ros": r.ros,
        "nodes": [node_json(n) for n in r.nodes],
        "skipped": [{"name": s.name, "why": s.why, "line": s.line} for s in r.skipped],
        "units": dict(UNITS),
    }


def node_json(n) -> dict:
    node = n.node
    return {
        "name": node.name,
        "kind": node.kind,
        "two_d_mode": node.two_d_mode,
        "world_frame": node.world_frame,
        "frame_role": node.frame_role,
        "frequency": node.frequency,
        "duration": n.duration,
        "inputs": [{"name": i.name, "topic": i.topic, "message": i.message, "fuses": list(i.carried),
                    "differential": i.differential, "relative": i.relative, "line": i.line} for i in node.inputs],
        "variables": {v.name: {"verdict": v.verdict, "sigma": _number(v.sigma),
                               "growth": None if v.growth is None else {k: _number(x) for k, x in v.growth.items()},
                               "sources": list(v.sources)} for v in n.variables.values()},
        "warnings": [{"key": p.key, "line": p.line, "message": p.message} for p in n.warnings],
        "sensors": [{"name": p.name, "type": p.type, "input": p.input, "topic": p.topic,
                     "variables": list(p.variables), "assumed_noise": list(p.assumed), "rate": p.rate,
                     "assumed_rate": p.rate_assumed} for p in n.plan.parts],
    }  # fmt: skip
