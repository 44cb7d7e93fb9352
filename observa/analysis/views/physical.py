"""The physical views, ``local`` and ``dynamic``: physical states at an
operating point, and over time under the motion model.

- ``local``: the Jacobian of the measurement function at one operating point
  (a seeded generic point by default, or ``--at name=value,...``).
- ``dynamic``: the readings' Taylor jets at the operating point under the
  continuous-time motion model, with the Taylor coefficients of ``a`` and
  ``alpha`` as *unknown inputs* (:mod:`observa.analysis.jets`): a state
  direction is hidden when some change of the inputs hides it, along a
  path whose inputs are constant (the verdicts, tier ``any_motion``) or
  along a generic smooth motion (tier ``smooth_motion``); what no generic
  motion reveals is ``never``, with the symmetry that hides it named
  (:mod:`observa.analysis.symmetries`).  No step in time: the rank is the
  continuous model's.

Both report the same verdicts, groups and directions as the emission view,
read by the same code (:func:`observa.analysis.verdicts.verdicts`), and the special
operating points at which the rank drops.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np

from observa.analysis.jets import ORDER, frequency, generic_inputs, hidden, jet_matrix, modulo_inputs, projector
from observa.analysis.jets import tier_matrices
from observa.analysis.kept import Kept
from observa.analysis.linalg import RTOL, structure
from observa.analysis.symmetries import hidings
from observa.analysis.verdicts import GroupedVerdicts, levels, verdict_map, verdicts
from observa.analysis.views.base import View
from observa.errors import InputError
from observa.layout import Layout
from observa.model.physical import ANGLES, PhysicalModel, random_state
from observa.sensors import REGISTRY
from observa.vocabulary import CONDITION_SECONDS

#: Operating points tested for a rank drop: name -> states set to zero.
SPECIAL_POINTS = {
    "w = 0 (not rotating)": ("w_x", "w_y", "w_z"),
    "alpha = 0 (constant rates)": ("alpha_x", "alpha_y", "alpha_z"),
    "a = 0 (no acceleration)": ("a_x", "a_y", "a_z"),
    "level (roll = pitch = 0)": ("roll", "pitch"),
}
#: The window of the bound ``rank --view dynamic --sigma`` reports (samples, seconds apart).
WINDOW_STEPS = 30
WINDOW_DT = 0.1
#: Operating-point values past this overflow the jets' products.
POINT_LIMIT = 1e4


@dataclass(frozen=True)
class ViewReport(GroupedVerdicts):
    view: str
    layout: str
    states: tuple
    measurements: tuple
    rank: int
    generic_rank: int  # at a generic operating point
    rtol: float
    observable: tuple
    unseen: tuple
    groups: tuple
    directions: tuple
    operating_point: dict  # state -> value (angles in degrees)
    rank_drops: tuple = ()  # ({"at", "rank", "lost"}, ...)
    local_observable: tuple = ()  # dynamic view: what one instant already gives
    window: dict = field(default_factory=dict)
    ambiguities: tuple | None = None  # local view, when searched: ambiguity.Ambiguity
    tier: dict = field(default_factory=dict)  # over time: {state: any_motion | smooth_motion | never}
    symmetries: tuple = ()  # over time: ({"name", "states"}, ...) the symmetries hiding the never states
    unexplained: tuple = ()  # over time: never states moved by a hidden direction no named symmetry spans
    smooth_rank: int = 0  # over time: the rank along a generic smooth motion
    jets: dict = field(default_factory=dict)  # over time: {"order", "time_unit" (s)} of the jets
    sigma: dict | None = None  # with the snapshot bound: {state: σ or None}, SI (radians)
    combination_sigma: tuple = ()
    emission: dict = field(default_factory=dict)  # the emission view's verdicts of the states both views have
    fixed: tuple = ()  # states the [motion] envelope holds at zero (in observable too: they are known)

    @property
    def emission_differs(self) -> tuple:
        """``(state, verdict here, emission verdict)`` where the views disagree."""
        return tuple((st, self.verdict(st), v) for st, v in self.emission.items() if v != self.verdict(st))

    @property
    def only_over_time(self) -> tuple:
        return tuple(s for s in self.observable if s not in self.local_observable)

    @property
    def never(self) -> tuple:
        """Over time: the states no motion reveals (tier ``never``); at an
        instant: every state not observable."""
        if self.tier:
            return tuple(s for s in self.states if self.tier[s] == "never")
        return tuple(s for s in self.states if s not in self.observable)


def check_point(at: dict, states: tuple) -> dict:
    """An operating point ``{state: value}`` (angles in degrees), checked
    against the view's states; raises :class:`~observa.errors.InputError`."""
    from observa.vocabulary import did_you_mean

    out = {}
    for name, value in (at or {}).items():
        if name not in states:
            raise InputError(f"operating point {name}: not a state of this view{did_you_mean(name, states)}")
        number = float(value)
        if not np.isfinite(number):
            raise InputError(f"operating point {name}={value}: not a finite number")
        if abs(number) > POINT_LIMIT:
            raise InputError(f"operating point {name}={value}: beyond ±{POINT_LIMIT:g} (SI units; degrees for angles)")
        if name == "pitch" and abs(number) >= 89.0:
            raise InputError("operating point pitch: within ±89 degrees (the Z-Y-X chart is singular at ±90)")
        out[name] = number
    return out


def local_matrix(model: PhysicalModel, x: np.ndarray) -> np.ndarray:
    return model.jacobian(x)


def dynamic_matrix(model: PhysicalModel, x: np.ndarray) -> np.ndarray:
    """The dynamic view's matrix at ``x``: its null space is what some change
    of the inputs hides along the constant-input path (tier ``any_motion``)."""
    return modulo_inputs(*jet_matrix(model, x))


def dynamic_matrices(model: PhysicalModel, x: np.ndarray, seed: int = 0):
    """``(any motion, smooth motion)``: the matrices of the two tests
    (:func:`observa.analysis.jets.tier_matrices`)."""
    return tier_matrices(model, x, seed)


def emission_verdicts(layout: Layout, states: tuple) -> dict:
    """The emission view's verdicts (full physics) of the physical states it
    also has: ``p_z``, ``alpha``, ``w``, biases (its ``a`` is body-frame and
    its attitude is R's entries, so those are not the same states).  Only
    the verdicts: no generic rank, no degeneracy search."""
    from observa.analysis.rank import emission_structure

    from observa.model.envelope import fixed_states

    model, _, st = emission_structure(layout, "full")
    found = verdict_map(model.states, st)
    found.update({s: "fixed" for s in fixed_states(layout.envelope, model.states)})
    return {s: found[s] for s in states if s in found and not s.startswith("a_")}


def tiers(states: tuple, observable: tuple, smooth: np.ndarray) -> dict:
    """``{state: any_motion | smooth_motion | never}``: ``observable`` along
    the constant-input path, and what ``smooth`` (the smooth-motion test's
    matrix, :func:`dynamic_matrices`) adds."""
    smooth = set(verdicts(states, structure(smooth))[0])
    return {s: "any_motion" if s in observable else "smooth_motion" if s in smooth else "never" for s in states}


def tiers_at(model: PhysicalModel, x: np.ndarray, seed: int = 0) -> dict:
    """The tiers of every state at ``x`` (as :func:`view_structure` reads
    them, without the rest of the report)."""
    any_motion, smooth = dynamic_matrices(model, x, seed)
    return tiers(model.states, verdicts(model.states, structure(any_motion))[0], smooth)


def view_structure(view, layout: Layout, at: dict | None = None, seed: int = 0,
                   x: np.ndarray | None = None, ambiguities: bool = False, compare: bool = False):  # fmt: skip
    """``(report, structure)`` of a physical ``view``: the report and the
    factorization it was read from; ``compare`` adds the emission view's
    verdicts of the states both views have."""
    kinds = tuple(REGISTRY.get(s.type) for s in layout.sensors)  # kept with the entry: their ids stay theirs
    key = (view.name, repr(layout), tuple(map(id, kinds)), repr(sorted((at or {}).items())), seed,
           None if x is None else np.asarray(x, float).tobytes(), ambiguities, compare)  # fmt: skip
    kept = _SEEN.get(key)
    if kept is not None:
        return copy.deepcopy(kept[1])  # each caller its own: what one changes, the next is not given
    model = PhysicalModel.of(layout)
    at = check_point(at, model.states)
    explicit = x is not None or bool(at)
    if x is None:
        x = random_state(model, seed, at)
    st = structure(view.matrix_at(model, x))
    generic = structure(view.matrix_at(model, random_state(model, seed))).rank if explicit else st.rank
    found = _report(view, layout, model, x, st, generic, seed, ambiguities, compare), st
    _SEEN[key] = (kinds, copy.deepcopy(found))
    return found


#: The reports made in this process, by everything they are made of (the layout whole, its
#: kinds, the point, the seed, the options), the newest 64: a review, a check of many views,
#: or a test suite asks for one layout's view several times.  Each is handed out as a copy
#: (0.15 ms), never itself.
_SEEN = Kept(64)


def forget() -> None:
    """Drop the reports kept: what follows is made afresh, as in a new process
    (a benchmark's repeats)."""
    _SEEN.clear()


def _report(view, layout, model, x, st, generic: int, seed: int, ambiguities: bool, compare: bool) -> ViewReport:
    states = model.states
    observable, unseen, groups, directions = verdicts(states, st)
    here = levels(states, observable, unseen)
    drops = []
    for name, zeroed in SPECIAL_POINTS.items():
        special = x.copy()
        for s in zeroed:
            special[states.index(s)] = 0.0
        sst = structure(view.matrix_at(model, special))
        if sst.rank < st.rank:
            obs, uns, _, _ = verdicts(states, sst)
            there = levels(states, obs, uns)
            drops.append({"at": name, "rank": sst.rank, "lost": [s for s in states if there[s] < here[s]]})
    local_obs = ()
    window = {}
    tier, symmetries, unexplained, smooth_rank, jet = {}, (), (), 0, {}
    if view.over_time:
        local_obs, _, _, _ = verdicts(states, structure(local_matrix(model, x)))
        window = {"steps": WINDOW_STEPS, "dt": WINDOW_DT}
        inputs = generic_inputs(seed)
        Q, scale = hidden(*jet_matrix(model, x, inputs))
        smooth = projector(Q, scale)
        smooth_rank = structure(smooth).rank
        tier = tiers(states, observable, smooth)
        found, unexplained = hidings(model, x, Q, scale)
        never = {s for s in states if tier[s] == "never"}
        symmetries = tuple({"name": h.symmetry.name, "states": [s for s in h.states if s in never]}
                           for h in found if never & set(h.states))  # fmt: skip
        jet = {"order": ORDER, "time_unit": 1.0 / frequency(x, inputs)}
    found = None
    if ambiguities:
        from observa.analysis.ambiguity import find_ambiguities

        found = find_ambiguities(layout, local_obs if view.over_time else observable, seed)
    point = {s: float(np.degrees(v)) if s in ANGLES else float(v) for s, v in zip(states, x)}
    from observa.model.envelope import fixed_states

    return ViewReport(
        fixed=fixed_states(layout.envelope, states),
        emission=emission_verdicts(layout, states) if compare else {},
        view=view.name,
        layout=layout.name or layout.source,
        states=states,
        measurements=model.measurements,
        rank=st.rank,
        generic_rank=generic,
        rtol=RTOL,
        observable=observable,
        unseen=unseen,
        groups=groups,
        directions=directions,
        operating_point=point,
        rank_drops=tuple(drops),
        local_observable=local_obs,
        window=window,
        ambiguities=found,
        tier=tier,
        symmetries=symmetries,
        unexplained=tuple(s for s in unexplained if tier.get(s) == "never"),
        smooth_rank=smooth_rank,
        jets=jet,
    )




class _PhysicalView(View):
    physical = True

    def states(self, layout, centripetal=None) -> tuple:
        self.centripetal(layout, centripetal)
        return PhysicalModel.of(layout).states

    def analyze(self, layout, *, centripetal=None, at=None, x=None, seed=0,
                condition_seconds=CONDITION_SECONDS, ambiguities=False, compare=True, sigma=False):  # fmt: skip
        from dataclasses import replace

        from observa.analysis.bounds import snapshot_bound

        self.centripetal(layout, centripetal)
        if sigma and self.over_time:  # one notice on a cold cache: the view's kernels, the window's and the filter's
            from observa.filter.ekf import ready

            ready(PhysicalModel.of(layout), "measure", "motion")
        report, st = view_structure(self, layout, at, seed, x, ambiguities, compare)
        if sigma:
            model = PhysicalModel.of(layout)
            point = x if x is not None else random_state(model, seed, check_point(at, model.states))
            if self.over_time:  # the bound the window reaches, from the filter's prior
                from observa.filter.bound import bound_over_window

                b = bound_over_window(model, point, report.combinations, WINDOW_STEPS, WINDOW_DT)
            else:
                b = snapshot_bound(self.matrix_at(model, point), model.noise, report.states, report.observable,
                                   report.combinations, report.rank)  # fmt: skip
            report = replace(report, sigma=b.sigma, combination_sigma=b.combination_sigma)
        return report, st

    def rank_and_observable(self, layout, seed: int = 0) -> tuple:
        """:meth:`View.rank_and_observable` from the one matrix the verdicts
        are read from (no rank drops, tiers or symmetries: a dynamic report
        builds eight windows)."""
        model = PhysicalModel.of(layout)
        st = structure(self.matrix_at(model, random_state(model, seed, check_point(None, model.states))))
        return st.rank, tuple(verdicts(model.states, st)[0])

    def generic_rank(self, layout, centripetal=None) -> int:
        """The rank at the seeded generic operating point, at the layout's placement."""
        model = PhysicalModel.of(layout)
        return structure(self.matrix_at(model, random_state(model, 0))).rank

    def general_structure(self, layout, centripetal=None):
        model = PhysicalModel.of(layout)
        return model.states, structure(self.matrix_at(model, random_state(model, 0)))


class LocalView(_PhysicalView):
    name = "local"
    summary = "the Jacobian of the readings at one operating point"
    assumption = "one instant: nothing is learnt from how the readings change"

    def matrix_at(self, model: PhysicalModel, x: np.ndarray) -> np.ndarray:
        return local_matrix(model, x)


class DynamicView(_PhysicalView):
    name = "dynamic"
    summary = f"the readings' Taylor jets to order {ORDER} at the operating point, under the motion model"
    assumption = "a and alpha may change in any way (unknown inputs); biases are constant"
    over_time = True

    def matrix_at(self, model: PhysicalModel, x: np.ndarray) -> np.ndarray:
        return dynamic_matrix(model, x)


__all__ = ["DynamicView", "LocalView", "ViewReport", "check_point", "dynamic_matrix", "local_matrix", "tiers",
           "view_structure"]
