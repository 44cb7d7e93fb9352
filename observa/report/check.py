"""``observa check --json``: each layout's requirements judged, SI units
(σ of an angle in radians), with the contract keys ``layouts`` and
``passed`` (SPEC section 4)."""

from __future__ import annotations

from observa.numbers import finite


def key_text(path: tuple) -> str | None:
    """A key path as a layout file reads: ``("sensors", 3, "name")`` ->
    ``sensors[3].name``; ``None`` for no key (a command-line requirement).

    >>> key_text(("requirements", "max_sigma", "p_z")), key_text(("sensors", 3, "name")), key_text(())
    ('requirements.max_sigma.p_z', 'sensors[3].name', None)
    """
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or None


_number = finite


def _outcome(o) -> dict:
    out = {
        "requirement": o.requirement,
        "status": o.status,
        "summary": o.summary,
        "key": key_text(o.where),
        "failures": [{"text": f.text, "key": key_text(f.where), **({"line": f.line} if f.line else {})}
                     for f in o.failures],
    }
    if o.bound is not None:
        out.update(bound=o.bound, value=_number(o.value), unit=o.unit)
    return out


def layout_json(c, changes=None) -> dict:
    data = {
        "layout": c.source,
        "name": c.name,
        "view": c.view,
        "passed": c.passed,
        "failures": list(c.failures),
        "requirements": [_outcome(o) for o in c.outcomes],
        "required": list(c.requirements.observable),
        "verdicts": dict(c.verdicts),
        "tier": dict(c.tier),
        "single_points_of_failure": list(c.single_points_of_failure),
        "breaking_sets": [{"sensors": list(names), "lost": list(lost)} for names, lost in c.breaking_sets],
        "sigma": {s: _number(v) for s, v in c.sigma.items()},
        "sigma_basis": c.sigma_basis,
        "units": {s: u for s, u in c.units.items() if s in c.sigma},
        "requirements_from": c.stated_in or "[requirements]",
    }
    if changes is not None:
        data["changes"] = [{"kind": x.kind, "text": x.text, "regression": x.regression} for x in changes]
    return data


def check_json(run) -> dict:
    """``observa check``: ``layouts`` in the order given, ``passed`` for all."""
    return {
        "passed": run.passed,
        "layouts": [layout_json(c, run.changes.get(c.source) if run.against else None) for c in run.checks],
        "against": run.against or None,
        "unchanged": list(run.unchanged),
        "deleted": list(run.deleted),
        "tolerance": run.tolerance,
    }
