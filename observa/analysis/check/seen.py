"""What a layout's view sees, as ``observa check`` reads it: the verdicts
(and the dynamic view's tiers) from the matrices ``observa rank`` reads,
at the seeded generic operating point or at a given one."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from observa.layout import Layout

@dataclass(frozen=True)
class Seen:
    states: tuple
    verdicts: dict
    groups: tuple
    tier: dict
    matrix: object  # the matrix the verdicts were read from (for the snapshot bound)
    noise: object
    rank: int
    model: object
    point: object  # operating point of a physical view


def seen_in(view, layout: Layout, x: np.ndarray | None = None, full_states: tuple | None = None) -> Seen:
    """The verdicts of ``layout`` in ``view``: the matrices ``observa rank``
    reads, at the seeded generic point or at ``x`` (given over
    ``full_states``: a reduced layout takes the values of its remaining
    states)."""
    from observa.analysis.linalg import structure
    from observa.analysis.verdicts import verdicts

    if not view.physical:
        from observa.analysis.rank import emission_structure

        model, H, st = emission_structure(layout)
        states, tier, point, M = model.states, {}, None, H
    else:
        from observa.analysis.views.physical import dynamic_matrices, tiers
        from observa.model.physical import PhysicalModel, random_state

        model = PhysicalModel.of(layout)
        states = model.states
        if x is None:
            point = random_state(model, 0)
        else:
            index = {s: j for j, s in enumerate(full_states)}
            point = np.array([x[index[s]] for s in states])
        tier, held = {}, None
        if view.over_time:  # the window with the inputs projected out, and held (the tiers)
            M, held = dynamic_matrices(model, point)
        else:
            M = view.matrix_at(model, point)
        st = structure(M)
    observable, unseen, groups, _ = verdicts(states, st)
    found = {s: "observable" if s in observable else "unseen" if s in unseen else "confounded" for s in states}
    if view.physical and view.over_time:
        tier = tiers(states, observable, held)
    return Seen(states, found, groups, tier, M, model.noise, st.rank, model, point)


def held_states(states, verdicts, tier, required_tier) -> tuple:
    if tier and required_tier == "smooth_motion":
        return tuple(s for s in states if tier.get(s) in ("any_motion", "smooth_motion"))
    return tuple(s for s in states if verdicts.get(s) == "observable")


def why_not(state: str, seen: Seen) -> str:
    """Why ``state`` falls short, in a few words."""
    if state not in seen.verdicts:
        return f"{state} unseen: no sensor brings it"
    if seen.tier and seen.tier[state] != "any_motion":
        return (f"{state} only with smooth motion" if seen.tier[state] == "smooth_motion"
                else f"{state} never observable")  # fmt: skip
    verdict = seen.verdicts[state]
    if verdict == "confounded":
        group = next((g.states for g in seen.groups if state in g.states), ())
        others = [s for s in group if s != state][:3]
        return f"{state} confounded with {' '.join(others)}" + (" ..." if len(group) > 4 else "")
    return f"{state} {verdict}"
