"""Verdicts, groups, directions and combinations, read off a factorization.

Every view reports the same things about its matrix: which states are
observable, which are unseen, and which are confounded, grouped by the
connected components of the column matroid, each group with its
elementary unobservable directions and its observable combinations.  Only
the matrix differs between views; this module reads the answer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from observa.analysis.linalg import combinations, components


@dataclass(frozen=True)
class Group:
    """Confounded states that only combinations determine."""

    states: tuple
    directions: tuple  # ({state: coefficient}, ...) unobservable
    combinations: tuple  # ({state: coefficient}, ...) observable


class GroupedVerdicts:
    """What every view's report derives from its groups (a mixin)."""

    @property
    def confounded(self) -> tuple:
        return tuple(g.states for g in self.groups)

    @property
    def combinations(self) -> tuple:
        return tuple(c for g in self.groups for c in g.combinations)

    @property
    def learnt(self) -> tuple:
        """The observable states the readings determine: not those the
        ``[motion]`` envelope holds (``fixed``)."""
        held = set(getattr(self, "fixed", ()))
        return tuple(s for s in self.observable if s not in held)

    def verdict(self, state: str) -> str:
        """``fixed`` (held by the envelope), ``observable``, ``unseen`` or ``confounded``."""
        if state in getattr(self, "fixed", ()):
            return "fixed"
        if state in self.observable:
            return "observable"
        return "unseen" if state in self.unseen else "confounded"


def coefficients(vector, states) -> dict:
    """A direction or combination as ``{state: coefficient}`` (10 digits)."""
    return {states[j]: float(f"{vector[j]:.10g}") for j in np.flatnonzero(vector)}


def verdicts(states: tuple, st) -> tuple:
    """``(observable, unseen, groups, directions)`` read off a structure.

    Observable: no elementary direction involves the state (its unit vector
    lies in the row space).  Unseen: a zero column.  The rest are grouped
    by the connected components of the column matroid, each group with its
    elementary directions and its observable combinations.
    """
    n = len(states)
    zero = set(st.zero_columns)
    supports = [set(np.flatnonzero(d)) for d in st.directions]
    in_circuit = set().union(*supports) if supports else set()
    observable = tuple(states[j] for j in range(n) if j not in in_circuit and j not in zero)
    unseen = tuple(states[j] for j in sorted(zero))
    groups = []
    for comp in components(n, supports):
        if len(comp) < 2:
            continue
        dirs = tuple(coefficients(d, states) for d, s in zip(st.directions, supports) if s <= set(comp))
        combos = tuple(coefficients(row, states) for row in combinations(st.directions, st.pivots, comp))
        groups.append(Group(tuple(states[j] for j in comp), dirs, combos))
    directions = tuple(coefficients(d, states) for d in st.directions)
    return observable, unseen, tuple(groups), directions


def levels(states, observable, unseen) -> dict:
    """Verdicts as numbers (observable 2, confounded 1, unseen 0), to compare."""
    return {s: 2 if s in observable else 0 if s in unseen else 1 for s in states}


def verdict_map(states: tuple, st) -> dict:
    """``{state: verdict}`` of a structure, without the groups' combinations."""
    observable, unseen, _, _ = verdicts(states, st)
    return {s: "observable" if s in observable else "unseen" if s in unseen else "confounded" for s in states}
