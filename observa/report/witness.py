"""``observa witness --json``."""

from __future__ import annotations


def witness_json(w, units: dict | None = None) -> dict:
    return {
        "layout": w.layout,
        "state": w.state,
        "tier": w.tier,
        "observable": w.observable,
        "indistinguishable": w.indistinguishable,
        "symmetry": w.symmetry,
        "special_motion": w.special,
        "a": w.a,
        "b": w.b,
        "max_reading_difference": w.max_reading_difference,
        "worst_reading": w.worst_reading,
        "state_difference": w.state_difference,
        "residual": w.residual,
        "duration": w.duration,
        "rate": w.rate,
        "seed": w.seed,
        "units": dict(units or {}),
    }
