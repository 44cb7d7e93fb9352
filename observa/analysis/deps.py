"""``observa deps``: the seed page's column-removal analysis, made exact.

The page removes each column of the emission matrix, then each pair, and
watches the rank: a column whose removal lowers the rank is an independent
state; two columns that lower it only together are co-dependent (``a_x``
and ``R31``: gravity and acceleration are felt alike).  observa computes
every single and pair removal from the one factorization ``rank`` already
made (:func:`observa.analysis.linalg.removal_drops`); the literal loop of re-ranks is
kept as the reference (:func:`observa.analysis.linalg.removal_drops_naive`).
"""

from __future__ import annotations

from dataclasses import dataclass

from observa.layout import Layout
from observa.analysis.linalg import removal_drops
from observa.analysis.views import View, as_view


@dataclass(frozen=True)
class DepsReport:
    states: tuple
    rank: int
    single: dict  # {state: rank drop when removed alone}
    codependent_pairs: tuple  # ((a, b), ...): drop together, neither alone
    ranking: object  # the view's report: the groups these pairs live in

    @property
    def independent(self) -> tuple:
        return tuple(s for s in self.states if self.single[s])

    @property
    def groups(self) -> tuple:
        return self.ranking.confounded

    def group_of(self, state: str) -> int | None:
        for k, g in enumerate(self.groups, 1):
            if state in g:
                return k
        return None


def analyze_deps(layout: Layout, centripetal: str | None = None, view: View | str | None = None,
                 at: dict | None = None) -> DepsReport:  # fmt: skip
    """Single and pair removals of a layout's emission matrix.

    >>> from observa.layout import layout_from_dict
    >>> lay = layout_from_dict({"model": {"centripetal": "diagonal"}, "sensors": [
    ...     {"type": "accelerometer", "name": f"a{i}", "position": "generic"} for i in range(3)]})
    >>> d = analyze_deps(lay)
    >>> d.codependent_pairs
    (('a_x', 'R31'), ('a_y', 'R32'), ('a_z', 'R33'))
    """
    view = as_view(view)
    ranking, st = view.analyze(layout, centripetal=centripetal, at=at, compare=False)
    single, pairs = removal_drops(st)
    states = ranking.states
    return DepsReport(
        states=states,
        rank=st.rank,
        single={s: int(d) for s, d in zip(states, single)},
        codependent_pairs=tuple((states[i], states[j]) for i, j in pairs),
        ranking=ranking,
    )
