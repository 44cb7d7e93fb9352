"""The ``--json`` output of every command, built in one place, and its schema.

Each builder turns the result object a command computed into the plain
data its ``--json`` prints (:func:`observa.render.terminal.print_json`
writes it with sorted keys, a non-finite number as ``null``); a command's
spec names its builder (:mod:`observa.cli.commands`, whose ``to_json``
dispatches by command name).  ``schema(command)`` is the JSON Schema
(draft 2020-12) that data follows, shipped as
``observa/report/schemas/<command>.json``.  Change a report here and in its
schema together: ``tests/report/test_report.py`` holds them to each other.

>>> sorted(schema("deps")["required"])[:3]
['codependent_pairs', 'groups', 'rank']
"""

from __future__ import annotations

import json

from observa.report.check import check_json  # noqa: F401  (observa check's builder, with the others)
from observa.report.text import linear_text
from observa.vocabulary import CENTRIPETAL_MODELS
from observa.numbers import finite


#: The ``$id`` of the definitions every schema shares (``schemas/defs.json``:
#: a state, a unit, a verdict, a tier, a view, defined once).
DEFS = "urn:observa:schema:defs"


def schema(command: str) -> dict:
    """The JSON Schema of ``command``'s ``--json`` output (a KeyError for a
    command without one), standing alone: the shared definitions it refers
    to (``urn:observa:schema:defs#/$defs/...``) bundled under
    ``$defs.observa``, as JSON Schema 2020-12 bundles a resource (it keeps
    its ``$id``, so the references resolve without fetching anything).

    >>> s = schema("deps")
    >>> s["$defs"]["observa"]["$id"], s["$defs"]["observa"]["$defs"]["state"]["type"]
    ('urn:observa:schema:defs', 'string')
    """
    text = _schema_text(command)
    data = json.loads(text)
    if DEFS in text:
        data.setdefault("$defs", {})["observa"] = json.loads(_schema_text("defs"))
    return data


def _schema_text(name: str) -> str:
    from importlib.resources import files

    path = files(__name__).joinpath("schemas", f"{name}.json")
    if not name.isidentifier() or not path.is_file():
        raise KeyError(name)
    return path.read_text(encoding="utf-8")


# --------------------------------------------------------------------------
# rank: one builder for the emission view, one for the local and dynamic
# views; the contract keys they share come from verdict_json


def rank_or_view_json(r, units: dict | None = None) -> dict:
    """``observa rank``: the emission view's report or another view's."""
    from observa.analysis.rank import RankReport

    return rank_json(r, units) if isinstance(r, RankReport) else view_json(r, units)


def verdict_json(r) -> dict:
    """The contract keys every view shares (SPEC section 4, ``rank``)."""
    return {
        "view": r.view,
        "layout": r.layout,
        "states": list(r.states),
        "measurements": list(r.measurements),
        "rank": r.rank,
        "rank_tolerance": r.rtol,
        "generic_rank": r.generic_rank,
        "observable": list(r.learnt),
        "fixed": list(r.fixed),
        "confounded": [list(g) for g in r.confounded],
        "unseen": list(r.unseen),
        "directions": [dict(d) for d in r.directions],
        "combinations": [dict(c) for c in r.combinations],
        "groups": [
            {
                "states": list(g.states),
                "directions": [dict(d) for d in g.directions],
                "combinations": [dict(c) for c in g.combinations],
                "combinations_text": [linear_text(c) for c in g.combinations],
            }
            for g in r.groups
        ],
    }


def sigma_keys(r, units: dict | None = None) -> dict:
    """With the snapshot bound: ``sigma``, ``combination_sigma`` and the SI
    unit of each state (``units``: from the layout, which knows its biases)."""
    if r.sigma is None:
        return {}
    from observa.model.units import state_units

    return {"sigma": dict(r.sigma), "combination_sigma": list(r.combination_sigma),
            "sigma_units": dict(units) if units else state_units(r.states)}


def rank_json(r, units: dict | None = None) -> dict:
    return {
        **verdict_json(r),
        **sigma_keys(r, units),
        "left_out": list(r.left_out),
        "centripetal": r.centripetal,
        "generic_draws": r.generic.draws,
        "generic_failure_bound": r.generic.failure_bound,
        "degenerate": r.degenerate,
        "symbol_values": dict(r.symbol_values),
        "other_model": r.other_model,
        "lost": list(r.lost),
        "geometry": list(r.geometry),
        "condition": condition_json(r.condition),
    }


def condition_json(c) -> dict | None:
    if c is None:
        return None
    return {
        "status": c.status,
        "factors": list(c.factors),
        "descriptions": list(c.descriptions),
        "vanishing": list(c.vanishing),
        "note": c.note,
    }


def view_json(r, units: dict | None = None) -> dict:
    return {
        **verdict_json(r),
        **sigma_keys(r, units),
        "operating_point": dict(r.operating_point),
        "rank_drops": [dict(d) for d in r.rank_drops],
        "emission_differs": [{"state": st, "here": here, "emission": em} for st, here, em in r.emission_differs],
        **(
            {"only_over_time": list(r.only_over_time), "never": list(r.never), "window": dict(r.window),
             "tier": dict(r.tier), "symmetries": [{"name": d["name"], "states": list(d["states"])}
                                                  for d in r.symmetries],
             "smooth_rank": r.smooth_rank, "jets": dict(r.jets), "unexplained": list(r.unexplained)}
            if r.window
            else {}
        ),
        **(
            {"ambiguities": [{"state": a.state, "differs_in": list(a.differs_in)} for a in r.ambiguities]}
            if r.ambiguities is not None
            else {}
        ),
    }


# --------------------------------------------------------------------------
# deps


def deps_json(d) -> dict:
    return {
        "layout": d.ranking.layout,
        "view": d.ranking.view,
        "centripetal": getattr(d.ranking, "centripetal", "full"),
        "states": list(d.states),
        "rank": d.rank,
        "single": dict(d.single),
        "independent": list(d.independent),
        "codependent_pairs": [list(p) for p in d.codependent_pairs],
        "groups": [list(g) for g in d.groups],
        "unseen": list(d.ranking.unseen),
    }


# --------------------------------------------------------------------------
# verify


def verify_json(v, units: dict | None = None) -> dict:
    """``units``: the SI unit of each state (angles in rad); without it a
    bias's unit is named as its sensor's reading unit."""
    from observa.model.units import state_units

    return {
        "units": {**state_units([c.state for c in v.checks]), **(units or {})},
        "view": v.view,
        "layout": v.layout,
        "motion": v.motion,
        "duration": v.duration,
        "rate": v.rate,
        "seed": v.seed,
        "states": [
            {"state": c.state, "predicted": c.predicted, "emission": c.emission, "converged": c.converged,
             "agrees": c.agrees, "initial_error": c.initial_error, "final_error": c.final_error,
             "sigma": c.sigma, "sigma_wide_prior": c.sigma_wide, "prior": c.prior,
             "sigma_uninformed": c.sigma_uninformed, "within_3_sigma": c.within_3_sigma,
             "judged_on": "state" if c.hidden is None else "hidden direction", "hidden_direction": c.hidden,
             "judged": {"sigma": c.judged.sigma, "sigma_wide_prior": c.judged.sigma_wide,
                        "prior": c.judged.prior, "sigma_uninformed": c.judged.uninformed},
             "tier": c.tier or None, "expected": c.expected, "slow": c.slow, "consistent": c.consistent,
             "attains_bound": c.attains,
             "standard_sigma": c.standard.sigma if c.standard is not None else None,
             "standard_final_error": c.standard_error, "standard_final_sigma": c.standard_sigma}
            for c in v.checks
        ],  # fmt: skip
        "agreement": v.agreement,
        "passed": v.passed,
        "false_confidence": list(v.false_confidence),
        "overconfident_learnt": list(v.overconfident_learnt),
        "diverged": dict(v.diverged),
        "diverged_reasons": dict(v.reasons),
        "checked": v.checked,
        "ran_away": list(v.ran_away),
        "restarted": v.restarted,
        "lost_lock": list(v.lost_lock),
        "lost_lock_again": list(v.lost_lock_again),
    }


# --------------------------------------------------------------------------
# minimum: for a sensor TYPE, or the spare sensors of a LAYOUT


def minimum_or_spare_json(m) -> dict:
    """``observa minimum``: the report for a sensor TYPE or for a LAYOUT."""
    from observa.analysis.minimum import SpareReport

    return spare_json(m) if isinstance(m, SpareReport) else minimum_json(m)


def minimum_json(m) -> dict:
    return {
        "sensor": m.sensor,
        "view": m.view,
        "centripetal": m.centripetal,
        "options": m.options,
        "counts": [dict(c) for c in m.counts],
        "minimum": m.minimum,
        "max_rank": m.max_rank,
        "residual": [dict(d) for d in m.residual],
        "residual_states": list(m.residual_states),
        "condition": m.condition,
    }


def spare_json(s) -> dict:
    return {
        "layout": s.layout,
        "view": s.view,
        "centripetal": s.centripetal,
        "generic_rank": s.generic_rank,
        "deficiency": s.deficiency,
        "types": [dict(t) for t in s.types],
    }


# --------------------------------------------------------------------------
# matrix and sensors


def matrix_json(model) -> dict:
    import sympy as sp

    H = model.symbolic()

    return {
        "layout": model.layout.name or model.layout.source,
        "centripetal": model.centripetal,
        "states": list(model.states),
        "measurements": list(model.measurements),
        "matrix": [[sp.sstr(e, full_prec=False) for e in H.row(i)] for i in range(H.rows)],
    }


def sensors_json(kinds, explained=None) -> dict:
    """The kinds; with ``explained`` (a layout, ``--explain``) also its
    sensors' noise keys as every command reads them, in SI units, and the
    conversions of values given with units or taken from ``noise_from``."""
    from observa.model.symbols import group_states

    out = {} if explained is None else {"layout": explain_json(explained)}
    return out | {
        "sensors": [
            {
                "type": k.name,
                "measures": k.measures,
                "position_matters": k.position_required,
                "parameters": [p for p in k.allowed_keys if p != "type"],
                "states": {c: [s for g in k.brings for s in group_states(g, c)] for c in CENTRIPETAL_MODELS},
                "bias_states": "bias" in k.key_names,
            }
            for k in kinds
        ]
    }


def explain_json(layout) -> dict:
    from observa.sensors import REGISTRY

    rows = []
    for s in layout.sensors:
        kind = REGISTRY[s.type]
        keys = {}
        for key in kind.keys:
            value = s.option(key.target) if key.form == "number" and key.unit else None
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                unit = kind.unit if key.unit == "reading" else key.unit
                keys[key.name] = {"value": float(value), "unit": unit + {"density": "/√Hz", "walk": "/√s"}.get(
                    key.meaning, "")}  # fmt: skip
        if s.option("noise_density") is not None:
            keys["noise_density"] = {"value": float(s.option("noise_density")), "unit": f"{kind.unit}/√Hz"}
            keys["rate"] = {"value": float(s.option("rate")), "unit": "Hz"}
        noise = None if kind.row_noise is not None else {"value": float(s.noise_sd), "unit": kind.unit,
                                                         "default": s.noise is None}  # fmt: skip
        rows.append({"name": s.name, "type": s.type, "noise": noise, "keys": keys})
    prefix = f"{layout.source}: "
    return {"path": str(layout.source), "sensors": rows,
            "conversions": [n[len(prefix):] if n.startswith(prefix) else n for n in layout.notes]}  # fmt: skip


def sigma_json(b) -> dict:
    """``observa sigma``: SI units (angles in radians), times in seconds."""
    num = finite

    return {
        "layout": b.layout,
        "motion": b.motion,
        "duration": b.duration,
        "rate": b.rate,
        "seed": b.seed,
        "states": list(b.states),
        "times": [float(t) for t in b.times],
        "sigma": {s: [num(v) for v in b.sigma[:, j]] for j, s in enumerate(b.states)},
        "prior": {s: float(b.prior[j]) for j, s in enumerate(b.states)},
        "steady_state": {s: num(v) for s, v in b.steady_state.items()},
        "targets": [{"state": s, "sigma": b.targets[s], "reached_at": t} for s, t in b.reached.items()],
        "units": dict(b.units),
        "drift": {s: {"rate": d.rate, "power": d.power, "percent_of_distance": d.percent_of_distance}
                  for s, d in b.drift.items()},  # fmt: skip
        "sensors": {name: {"rate": r, "available": [list(w) for w in windows] or None}
                    for name, (r, windows) in b.sensors.items()},  # fmt: skip
        "ended": None if b.ended is None else {"time": b.ended[0], "reason": b.ended[1]},
    }


def resolve_json(r) -> dict:
    """``observa resolve``: each sensor's pose in numbers, position in metres
    (a symbol stays its name), rotation in degrees (roll, pitch, yaw, sensor
    to body); ``null`` for what its kind does not take; ``link``: the URDF
    link the pose came from."""
    from observa.sensors import REGISTRY

    def pose(sensor, key):
        return list(getattr(sensor, key)) if key in REGISTRY[sensor.type].key_names else None

    return {
        "layout": r.layout.source,
        "frame": r.layout.frame,
        "urdf": r.urdf,
        "base_link": r.base_link,
        "sensors": [{"name": s.name, "type": s.type, "position": pose(s, "position"), "rotation": pose(s, "rotation"),
                     "link": link} for s, link in zip(r.layout.sensors, r.links)],  # fmt: skip
    }


def suggest_json(s) -> dict:
    """``observa suggest``: positions in metres (body frame), rotations in
    degrees, σ in SI units (angles in radians)."""
    from observa.sensors import REGISTRY

    num = finite

    def snap(b):
        return None if b is None else {"rank": b.rank, "sigma": {t: num(v) for t, v in b.sigma.items()}}

    return {
        "layout": s.layout,
        "view": s.view,
        "criterion": s.criterion,
        "targets": list(s.targets),
        "target_rule": s.target_rule,
        "asked": s.asked,
        "count": s.count,
        "feasible": s.feasible,
        "helpful_types": list(s.helpful_types),
        "needs": [{"type": r.kind, "count": r.count, "per_target": dict(r.per_target)} for r in s.reaches],
        "pairs": [{"types": [a, b], "counts": [na, nb]} for a, na, b, nb in s.pairs],
        "added": [{"type": a.type, "name": a.name, "rotation": list(a.rotation), "options": dict(a.options),
                   "invented": list(a.invented),
                   "position": list(a.position) if REGISTRY[a.type].position_required else None}
                  for a in s.added],  # fmt: skip
        "removable": list(s.removable),
        "drop": list(s.drop),
        "removals": [{"name": r.name, "type": r.type, "loses": list(r.loses), "cost": num(r.criterion_loss),
                      "sigma": {t: num(v) for t, v in r.sigma.items()}} for r in s.removals],  # fmt: skip
        "before": snap(s.before),
        "after": snap(s.after),
        "criterion_before": num(s.criterion_before),
        "criterion_after": num(s.criterion_after),
        "bound_gap": num(s.bound_gap),
        "refined_gain": None if s.refined is None else (num(s.refined) if abs(s.refined) >= 1e-9 else 0.0),
        "bound_method": s.bound_method,
        "needs_mounting": s.needs_mounting,
        "candidates": s.candidate_count,
        "sigma_over": s.over,
        "search_proxy": s.proxy,
        "reason": s.reason,
        "warnings": list(s.warnings),
        "units": {t: s.units.get(t, "") for t in s.targets},
    }



def examples_json(found) -> dict:
    """``observa examples``: each bundled layout's name (what to type), title, sensor count, first comment line."""
    return {"examples": [{"name": e.name, "title": e.title, "sensors": e.sensors, "about": e.about} for e in found]}
