"""The physical views, ``local`` and ``dynamic``: physical states at an
operating point, and over time under the motion model.

- ``local``: the Jacobian of the measurement function at one operating point
  (a seeded generic point by default, or ``--at name=value,...``).
- ``dynamic``: the linearised discrete-time observability matrix over a
  window, ``[J_0; J_1 F_0; J_2 F_1 F_0; ...]``, along the noise-free
  motion from the operating point (``F_k`` the exact Jacobians of the
  forward-Euler step of :func:`observa.model.physical.motion_step`), with the
  random walks of ``a`` and ``alpha`` as *unknown inputs*: every output
  direction an arbitrary input sequence can produce is projected out before
  the rank is read.  Treating them as constants instead would let a
  layout "know" things only a perfectly constant angular acceleration
  reveals (three depth sensors would seem to sense the vertical rate);
  no filter with process noise can use that, and ``verify`` shows it.
  A state is observable over time when its unit vector lies in the row
  space of what remains.

Both report the same verdicts, groups and directions as the emission view,
read by the same code (:func:`observa.analysis.verdicts.verdicts`), and the special
operating points at which the rank drops.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from observa.analysis.linalg import RTOL, equilibrate, orthonormal, right_svd, structure, without_negligible
from observa.analysis.verdicts import GroupedVerdicts, levels, verdict_map, verdicts
from observa.analysis.views.base import View
from observa.errors import InputError
from observa.layout import Layout
from observa.model.physical import ANGLES, PhysicalModel, random_state
from observa.vocabulary import CONDITION_SECONDS

#: Operating points tested for a rank drop: name -> states set to zero.
SPECIAL_POINTS = {
    "w = 0 (not rotating)": ("w_x", "w_y", "w_z"),
    "alpha = 0 (constant rates)": ("alpha_x", "alpha_y", "alpha_z"),
    "a = 0 (no acceleration)": ("a_x", "a_y", "a_z"),
    "level (roll = pitch = 0)": ("roll", "pitch"),
}
WINDOW_STEPS = 30
#: Operating-point values past this overflow the window's products.
POINT_LIMIT = 1e4
WINDOW_DT = 0.1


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
    symmetries: tuple = ()  # over time: ({"name", "states"}, ...) the symmetries the layout does not break
    sigma: dict | None = None  # with the snapshot bound: {state: σ or None}, SI (radians)
    combination_sigma: tuple = ()
    emission: dict = field(default_factory=dict)  # the emission view's verdicts of the states both views have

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


def dynamic_matrix(model: PhysicalModel, x: np.ndarray, steps: int = WINDOW_STEPS, dt: float = WINDOW_DT):
    """The observability matrix over ``steps`` samples ``dt`` apart, with the
    output directions of unknown ``a``/``alpha`` increments projected out."""
    return dynamic_matrices(model, x, steps, dt)[0]


def dynamic_matrices(model: PhysicalModel, x: np.ndarray, steps: int = WINDOW_STEPS, dt: float = WINDOW_DT):
    """``(any motion, smooth motion)``: the observability matrix over the
    window with the inputs' output directions projected out (what holds
    whatever ``a`` and ``alpha`` do), and the same matrix with the inputs
    held at their values (the drift alone, what a Lie-derivative test
    holding the inputs constant reads)."""
    from observa.model.physical import motion_step

    n = len(x)
    inputs = [model.states.index(s) for s in ("a_x", "a_y", "a_z", "alpha_x", "alpha_y", "alpha_z")]
    J, F = [], []
    for _ in range(steps):
        Jk = model.jacobian(x)
        if Jk.shape[0] > 2 * n:
            # Many readings, few states: the triangular factor of J_k (J_k = Q R) has the same
            # null space, so every product below and the hidden directions are the same, with
            # n rows a step instead of one per reading.
            Jk = np.linalg.qr(Jk, mode="r")
        J.append(Jk)
        x, Fk = motion_step(x, dt, scheme="euler")
        F.append(Fk)
    m = J[0].shape[0]
    O = np.zeros((steps * m, n))
    T = np.zeros((steps * m, len(inputs) * (steps - 1)))
    Phi = np.eye(n)
    # carried[j] = F_{k-1} ... F_{j+1} G: how the input entering after step j reaches step k
    carried = []
    for k in range(steps):
        rows = slice(k * m, (k + 1) * m)
        O[rows] = J[k] @ Phi
        for j, C in enumerate(carried):
            T[rows, j * len(inputs) : (j + 1) * len(inputs)] = J[k] @ C
        Phi = F[k] @ Phi
        carried = [F[k] @ C for C in carried] + [np.eye(n)[:, inputs]]
    return (modulo_inputs(O, T) if T.size else O), O


def modulo_inputs(O: np.ndarray, T: np.ndarray, rtol: float = RTOL) -> np.ndarray:
    """A matrix whose null space is ``{d : O d = T u for some u}``: the state
    directions that some input sequence can hide.

    Read from the null space of ``[O T]`` (rows and columns equilibrated,
    one SVD): its state parts span the hidden directions, and the result is
    the orthogonal projector onto their complement (singular values 0 or 1).
    Projecting the inputs out of ``O`` instead and handing the remainder on
    leaves rows that are mostly cancellation (their rounding is that of the
    rows before the projection), and equilibrating them blew rounding up
    into rank: four accelerometers "observed" yaw along a tumbling window.
    """
    n = O.shape[1]
    M, _ = without_negligible(np.hstack([O, T]), rtol)
    M, scale = equilibrate(M)
    # every right singular vector, and no more left ones than needed (U of a tall M is big)
    _, sv, vt = right_svd(M)
    rank = int(np.sum(sv > rtol * sv[0])) if sv.size and sv[0] > 0 else 0
    hidden = vt[rank:, :n].T  # state parts of unit null vectors, in scaled coordinates
    if hidden.size == 0:
        return np.eye(n)
    U, s2, _ = np.linalg.svd(hidden, full_matrices=False)
    # state parts of rounding size belong to input sequences that reach no reading (d = 0)
    basis = U[:, s2 > np.sqrt(rtol)] / scale[:n, None]  # back to the caller's coordinates
    Q = orthonormal(basis)
    return np.eye(n) - Q @ Q.T


#: Continuous symmetries of the physics a layout may fail to break, each
#: with the generators of its action on the state at the start of the
#: window: a state's unit change, or ``turn <axis>`` (the whole path turned
#: about a world axis through the origin: positions, velocities and
#: accelerations turn with it, body rates do not), or ``tilt <axis>`` (the
#: same turn with a constant horizontal acceleration standing in for the
#: gravity that did not turn: what an accelerometer cannot tell apart).
SYMMETRIES = (
    ("moving the whole path horizontally", ("p_x", "p_y")),
    ("moving the whole path vertically", ("p_z",)),
    ("adding a constant horizontal velocity", ("v_x", "v_y")),
    ("adding a constant vertical velocity", ("v_z",)),
    ("adding a constant horizontal acceleration", ("a_x", "a_y")),
    ("adding a constant vertical acceleration", ("a_z",)),
    ("turning about the vertical", ("turn z",)),
    ("turning about a horizontal axis", ("turn x", "turn y")),
    ("tilting, with an acceleration standing in for gravity", ("tilt x", "tilt y")),
    ("turning about the magnetic field", ("turn field",)),
    ("turning about the magnetic field, with an acceleration standing in for gravity", ("tilt field",)),
)
#: A generator is hidden when the window's matrix moves it by less than this,
#: relative to the matrix's largest gain (columns at unit norm).
SYMMETRY_RTOL = 1e-8


def _generator(model: PhysicalModel, x: np.ndarray, name: str) -> np.ndarray | None:
    """The state perturbation of one generator at ``x`` (``None``: it does
    not apply to this layout, e.g. no magnetic field)."""
    from observa.model.kinematics import rotation_zyx_rad, zyx_from_matrix

    g = np.zeros(len(x))
    if " " not in name:
        g[model.states.index(name)] = 1.0
        return g
    how, axis_name = name.split()
    if axis_name == "field":
        fields = [s.field for s in model.layout.sensors if s.field is not None]
        if not fields:
            return None
        axis = np.array(fields[0], float) / np.linalg.norm(fields[0])
    else:
        axis = np.eye(3)["xyz".index(axis_name)]
    lay = model.layout
    felt = np.array([0.0, 0.0, lay.gravity_sign * lay.gravity])  # a + this is what accelerometers feel
    for k in (0, 3, 6):  # p, v, a in the world frame
        g[k : k + 3] = np.cross(axis, x[k : k + 3] + (felt if how == "tilt" and k == 6 else 0.0))
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R = rotation_zyx_rad(*x[9:12])

    def angles(t):  # the attitude turned by t about the world axis (Rodrigues, exact)
        return np.radians(zyx_from_matrix((np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K) @ R))

    eps = 1e-5
    step = angles(eps) - angles(-eps)
    g[9:12] = ((step + np.pi) % (2 * np.pi) - np.pi) / (2 * eps)  # central, wrapped at ±180 degrees
    return g


def hidden_symmetries(model: PhysicalModel, x: np.ndarray, O: np.ndarray) -> tuple:
    """``({"name", "states"}, ...)``: the symmetries of :data:`SYMMETRIES`
    whose every generator the matrix ``O`` does not see, with the states
    they move."""
    scale = np.linalg.norm(O, axis=0)
    scale[scale == 0] = 1.0
    Os = O / scale
    top = np.linalg.norm(Os, 2) if Os.size else 0.0
    found = []
    for name, generators in SYMMETRIES:
        gens = [_generator(model, x, g) for g in generators]
        if any(g is None for g in gens):
            continue
        if top == 0 or all(np.linalg.norm(Os @ (g * scale)) <= SYMMETRY_RTOL * top * np.linalg.norm(g * scale)
                           for g in gens):  # fmt: skip
            moved = [s for j, s in enumerate(model.states) if any(abs(g[j]) > 1e-9 for g in gens)]
            found.append({"name": name, "states": moved})
    return tuple(found)


def emission_verdicts(layout: Layout, states: tuple) -> dict:
    """The emission view's verdicts (full physics) of the physical states it
    also has: ``p_z``, ``alpha``, ``w``, biases (its ``a`` is body-frame and
    its attitude is R's entries, so those are not the same states).  Only
    the verdicts: no generic rank, no degeneracy search."""
    from observa.analysis.rank import emission_structure

    model, _, st = emission_structure(layout, "full")
    found = verdict_map(model.states, st)
    return {s: found[s] for s in states if s in found and not s.startswith("a_")}


def tiers(states: tuple, observable: tuple, held: np.ndarray) -> dict:
    """``{state: any_motion | smooth_motion | never}``: ``observable`` with
    the inputs unknown, and what ``held`` (the window with the inputs held,
    :func:`dynamic_matrices`) adds."""
    smooth = set(verdicts(states, structure(held))[0])
    return {s: "any_motion" if s in observable else "smooth_motion" if s in smooth else "never" for s in states}


def view_structure(view, layout: Layout, at: dict | None = None, seed: int = 0,
                   x: np.ndarray | None = None, ambiguities: bool = False, compare: bool = False):  # fmt: skip
    """``(report, structure)`` of a physical ``view``: the report and the
    factorization it was read from; ``compare`` adds the emission view's
    verdicts of the states both views have."""
    model = PhysicalModel.of(layout)
    at = check_point(at, model.states)
    explicit = x is not None or bool(at)
    if x is None:
        x = random_state(model, seed, at)
    st = structure(view.matrix_at(model, x))
    generic = structure(view.matrix_at(model, random_state(model, seed))).rank if explicit else st.rank
    return _report(view, layout, model, x, st, generic, seed, ambiguities, compare), st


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
    tier, symmetries = {}, ()
    if view.over_time:
        local_obs, _, _, _ = verdicts(states, structure(local_matrix(model, x)))
        window = {"steps": WINDOW_STEPS, "dt": WINDOW_DT}
        _, O = dynamic_matrices(model, x)
        tier = tiers(states, observable, O)
        symmetries = hidden_symmetries(model, x, O)
    found = None
    if ambiguities:
        from observa.analysis.ambiguity import find_ambiguities

        found = find_ambiguities(layout, local_obs if view.over_time else observable, seed)
    point = {s: float(np.degrees(v)) if s in ANGLES else float(v) for s, v in zip(states, x)}
    return ViewReport(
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
    summary = "the observability matrix over {steps} samples {dt} s apart, under the motion model"
    assumption = "a and alpha may change in any way (unknown inputs); biases are constant"
    over_time = True

    def matrix_at(self, model: PhysicalModel, x: np.ndarray) -> np.ndarray:
        return dynamic_matrix(model, x)


__all__ = ["DynamicView", "LocalView", "ViewReport", "check_point", "dynamic_matrix", "local_matrix", "tiers",
           "view_structure"]
