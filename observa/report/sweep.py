"""``observa sweep --json``: what was swept, where the rows are, and the front."""

from __future__ import annotations


def target_units(spec) -> dict:
    """``{target: unit}`` of the σ in the results (SI: angles in radians,
    a bias in its sensor's reading unit)."""
    from observa.layout.reading import layout_from_dict
    from observa.report.units import state_units

    lay = layout_from_dict(spec.base, spec.base_source, spec.urdf)
    units = state_units(spec.targets, lay)
    return {t: units.get(t, "") for t in spec.targets}


def sweep_json(r) -> dict:
    spec = r.spec
    columns = list(spec.columns)
    return {
        "spec": spec.source,
        "base": spec.base_source,
        "analysis": spec.analysis,
        "view": spec.view if spec.analysis == "rank" else None,
        "designs": spec.designs,
        "computed": r.computed,
        "kept": r.kept,
        "feasible": r.feasible,
        "output": r.output or None,
        "columns": columns,
        "targets": list(spec.targets),
        "max_sigma": dict(spec.max_sigma),
        "units": target_units(spec),
        "vary": [{"column": v.column, "key": v.key, "values": [_plain(x) for x in v.values], "cost": list(v.cost)}
                 for v in spec.vary],  # fmt: skip
        "front": [dict(zip(columns, row)) for row in r.front],
        "meeting": None if r.meeting is None else r.meeting[0],
    }


def _plain(value):
    return [_plain(v) for v in value] if isinstance(value, tuple) else value
