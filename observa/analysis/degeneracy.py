"""Why a placement loses rank: the states lost, the geometry, the exact condition.

Three answers, from cheap to exact:

- :func:`lost_states`: what the same sensor mix observes in general
  position but this layout does not;
- :func:`geometry_findings`: named geometric causes (coincident, collinear
  or coplanar sensors of a kind, an accelerometer at the origin, a field
  parallel to gravity, measured axes that mounting rotations made parallel);
- :func:`exact_condition`: for small layouts, the factored polynomial in the
  sensor positions whose vanishing drops the rank (for four depth sensors,
  the coplanarity determinant ``det [p_i 1]``), each factor confirmed by
  evaluating the rank at a random point where it vanishes, under a time
  limit after which it says it gave up.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import random
import signal
import sys
import threading
import time
from dataclasses import dataclass, replace

import numpy as np

from observa.model.emission import EmissionModel, build_emission, exact_rational
from observa.model.kinematics import rotation_zyx
from observa.layout import Layout, symbol_value
from observa.analysis.kept import Kept
from observa.analysis.linalg import pivot_columns_mod_p, rank_mod_p, structure
from observa.seeds import SEED
from observa.sensors import REGISTRY

PRIME = 2_147_483_647
#: Above these sizes the exact condition is not attempted.
MAX_CONDITION_SENSORS = 8
MAX_CONDITION_RANK = 16


@dataclass(frozen=True)
class Condition:
    """The exact degeneracy condition of a sensor mix in its positions.

    ``status`` is ``found`` (``factors`` hold, each a polynomial whose
    vanishing drops the rank, printed; ``descriptions`` name them),
    ``none`` (no single polynomial does: the rank drops only on a smaller
    set), ``gave up`` (time limit) or ``skipped`` (layout too large).
    ``vanishing`` holds the descriptions of the factors that vanish at the
    layout's own numbers.
    """

    status: str
    factors: tuple = ()
    descriptions: tuple = ()
    vanishing: tuple = ()
    seconds: float = 0.0
    note: str = ""


def lost_states(model: EmissionModel, observable: tuple, unseen: tuple) -> tuple:
    """States whose verdict is worse here than in general position
    (observable > confounded > unseen), in state order."""
    generic = structure(model.random_numeric())
    D = generic.directions
    zero = set(generic.zero_columns)

    def level(j: int, name: str, here: bool) -> int:
        if here:
            return 2 if name in observable else 0 if name in unseen else 1
        return 0 if j in zero else 1 if np.any(D[:, j]) else 2

    return tuple(s for j, s in enumerate(model.states) if level(j, s, True) < level(j, s, False))


def _positions(sensors) -> np.ndarray:
    return np.array([s.numeric_position() for s in sensors], float)


def _affine_rank(points: np.ndarray, tol: float = 1e-9) -> int:
    if len(points) < 2:
        return 0
    spread = points[1:] - points[0]
    scale = max(np.abs(points).max(), 1e-12)
    sv = np.linalg.svd(spread, compute_uv=False)
    return int(np.sum(sv > tol * scale))


def geometry_findings(layout: Layout) -> tuple:
    """Named geometric reasons a placement may lose rank, as sentences."""
    found = []
    by_type: dict = {}
    for s in layout.sensors:
        by_type.setdefault(s.type, []).append(s)
    for kind, sensors in by_type.items():
        names = ", ".join(s.name for s in sensors)
        # where instruments sit: one point each (a DVL's beams leave from the instrument's)
        placed = list({s.unit: s for s in reversed(sensors)}.values())[::-1]
        if REGISTRY[kind].position_required and len(placed) >= 2:
            names = ", ".join(s.unit for s in placed)
            r = _affine_rank(_positions(placed))
            if r == 0:
                found.append(f"the {kind} sensors {names} sit at one point")
            elif r == 1 and len(placed) >= 3:
                found.append(f"the {kind} sensors {names} are collinear")
            elif r == 2 and len(placed) >= 4:
                found.append(f"the {kind} sensors {names} are coplanar")
        if REGISTRY[kind].geometry is not None:
            found.extend(REGISTRY[kind].geometry(sensors))
        if REGISTRY[kind].selectable_axes and REGISTRY[kind].mounted and REGISTRY[kind].rows == ("x", "y", "z"):
            names = ", ".join(s.name for s in sensors)
            axes = [rotation_zyx(*s.rotation)[:, "xyz".index(a)] for s in sensors for a in s.axes]
            span = np.linalg.matrix_rank(np.array(axes), tol=1e-9)
            if span < min(3, len(axes)):
                found.append(
                    f"the measured axes of {names} span {span} direction(s) of the "
                    f"{min(3, len(axes))} they could: their mounting makes them parallel"
                )
    return tuple(found)


# --------------------------------------------------------------------------
# The exact condition


def symbolize(layout: Layout) -> tuple[Layout, dict]:
    """The layout with every numeric position coordinate made a symbol
    (``px_<sensor>`` ...), and the layout's numbers as a point."""
    point, sensors = {}, []
    for s in layout.sensors:
        if not REGISTRY[s.type].position_required:
            sensors.append(s)
            continue
        coords = []
        for axis, c in zip("xyz", s.position):
            if isinstance(c, str):
                coords.append(c)
                point[c] = symbol_value(c)
            else:
                name = f"p{axis}_{s.name}"
                coords.append(name)
                point[name] = c
        sensors.append(replace(s, position=tuple(coords)))
    return replace(layout, sensors=tuple(sensors)), point


def exact_condition(layout: Layout, centripetal: str | None = None, seconds: float = 5.0) -> Condition:
    """The polynomial in the positions whose vanishing drops the generic rank.

    Positions are made symbols; rotations and fields keep the layout's
    numbers (as exact rationals).  A nonzero maximal minor is chosen at a
    random point and the gcd of several such minors (different random column
    orders) is factored; every factor is then checked by evaluating the rank
    mod p at a random point on its zero set (solving it for a variable it
    holds to the first power).  Factors that survive are reported.

    The symbolic search runs in a worker process that is killed after
    ``seconds`` of wall time (``gave up``); the caller's thread, signal
    handlers and timers are never touched, so this is safe from any thread.
    The size checks (``skipped``) run here and cost no worker.
    """
    start = time.perf_counter()
    problem = _prepare(layout, centripetal)
    if isinstance(problem, Condition):
        return problem
    # imported here, once, so that every forked worker inherits them
    import sympy  # noqa: F401
    import sympy.polys.matrices  # noqa: F401

    # the search is deterministic (seeded) in what enters the model: a process that asks again
    # (a test suite, a sweep, the report's pages) gets the same answer without a second search.
    # The centripetal model enters only through the rate products' columns (an accelerometer's
    # reading): the same columns, the same model, so a layout without them searches once for both
    key = (repr(replace(layout, name="", source="", requirements=None, prior=())), problem[1].states)
    found = _FOUND.get(key) if seconds > 0 else None  # no time is no answer, as before
    if found is None:
        found = _within(seconds, _search, layout, centripetal)
        if found is None:
            return Condition("gave up", seconds=seconds, note=f"no exact condition within {seconds:g} s")
        _FOUND[key] = found
    # a condition found before is returned whatever ``seconds`` now (it needs no search);
    # ``seconds`` is then this call's own time
    return replace(found, seconds=time.perf_counter() - start)


#: Conditions found in this process, by what enters the search (not timed-out ones: a
#: longer limit may find them), the newest 256.
_FOUND = Kept(256)


def _prepare(layout: Layout, centripetal: str | None):
    """``(sym_layout, model, point, names, A, r, rng)``, or the Condition
    when the layout is too large or has no position symbol."""
    if len(layout.sensors) > MAX_CONDITION_SENSORS:
        return Condition("skipped", note=f"more than {MAX_CONDITION_SENSORS} sensors")
    sym_layout, point = symbolize(layout)
    model = build_emission(sym_layout, centripetal)
    names = sorted(point)
    if not names:
        return Condition("none", note="no sensor position enters this layout's model")
    rng = random.Random(SEED)
    generic = {n: rng.randrange(1, PRIME) for n in names}
    A = model.modular_at(PRIME, generic)
    r = rank_mod_p(A, PRIME)
    if r > MAX_CONDITION_RANK:
        return Condition("skipped", note=f"rank {r} is above {MAX_CONDITION_RANK}")
    return sym_layout, model, point, names, A, r, rng


def _search(layout: Layout, centripetal: str | None) -> Condition:
    """The exact condition without a time limit (run by :func:`_within`).

    It takes the layout rather than the prepared model because a sympy
    ring does not pickle; preparing again is a few milliseconds and, seeded,
    the same."""
    import sympy as sp
    from sympy.polys.matrices import DomainMatrix

    problem = _prepare(layout, centripetal)
    if isinstance(problem, Condition):
        return problem
    sym_layout, model, point, names, A, r, rng = problem

    def rank_at(values: dict) -> int:
        return rank_mod_p(model.modular_at(PRIME, values), PRIME)

    H = model.symbolic(exact=True)
    symbols = {n: sp.Symbol(n, real=True) for n in names}
    gcd = None
    for attempt in range(3):
        order = list(range(A.shape[1]))
        if attempt:
            rng.shuffle(order)
        cols = [order[c] for c in pivot_columns_mod_p(A[:, order], PRIME)]
        rows = pivot_columns_mod_p(A[:, cols].T, PRIME)
        sub = H.extract(rows, cols)
        dm = DomainMatrix.from_Matrix(sub)
        det = sp.expand(dm.domain.to_sympy(dm.det()))
        gcd = det if gcd is None else sp.gcd(gcd, det)
        if gcd.free_symbols == set():
            break
    _, factors = sp.factor_list(gcd)
    confirmed = [f for f, _mult in factors if f.free_symbols and _drops_on(f, symbols, names, r, rank_at, rng)]
    if not confirmed:
        return Condition("none", note="no single polynomial in the positions drops the rank")
    at = {symbols[n]: exact_rational(point[n]) for n in names}
    descriptions = tuple(describe_factor(f, sym_layout) for f in confirmed)
    vanishing = tuple(d for f, d in zip(confirmed, descriptions) if f.xreplace(at) == 0)
    factors = tuple(sp.sstr(sp.factor(f)) for f in confirmed)
    return Condition("found", factors, descriptions, vanishing)


# --------------------------------------------------------------------------
# A time limit that cannot leak
#
# An exception raised from a SIGALRM handler lands wherever the interpreter
# happens to be (inside sympy, in a ``finally``, in another library's
# cleanup) and a broad ``except`` there swallows it; it also works only in
# the main thread.  A sympy determinant or gcd is one call that no deadline
# checked between steps can bound.  A worker process can be stopped at any
# point without leaving anything half-done in the caller.

#: How long an orphaned worker (its caller killed outright) may outlive
#: its deadline before it ends itself.
ORPHAN_GRACE = 5.0


def _context():
    # fork costs ~10-30 ms and copies the imported sympy; spawn would import
    # it again (~0.5 s, taken out of the limit).  macOS and Windows spawn.
    if sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("fork")
    return multiprocessing.get_context("spawn")


def _within(seconds: float, fn, *args):
    """``fn(*args)`` computed in a worker process, or None when it has not
    answered ``seconds`` (wall time) after the call; the worker is then
    killed.  ``fn``, ``args`` and the result must pickle (for spawn); an
    exception in the worker is raised here."""
    if not seconds > 0:
        return None
    ctx = _context()
    receive, send = ctx.Pipe(duplex=False)
    worker = ctx.Process(target=_serve, args=(send, seconds, fn, args), daemon=True)
    worker.start()
    send.close()  # the worker holds the only writer: its death reads as EOF
    try:
        if not receive.poll(None if math.isinf(seconds) else seconds):
            return None
        try:
            ok, value = receive.recv()
        except EOFError:
            worker.join()
            raise RuntimeError(f"the exact-condition worker died (exit code {worker.exitcode})") from None
        if not ok:
            raise value
        return value
    finally:
        if worker.is_alive():
            worker.kill()
        worker.join()
        receive.close()


def _serve(send, seconds: float, fn, args) -> None:
    """The worker's side of :func:`_within`."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the caller's; it kills us
    if not math.isinf(seconds):
        guard = threading.Timer(seconds + ORPHAN_GRACE, os._exit, (1,))
        guard.daemon = True
        guard.start()
    try:
        reply = (True, fn(*args))
    except Exception as exc:  # handed to the caller, who raises it
        reply = (False, exc)
    try:
        send.send(reply)
    except Exception as exc:  # an exception or result that does not pickle
        send.send((False, RuntimeError(f"exact-condition worker: {exc!r}")))
    send.close()


def _drops_on(f, symbols: dict, names: list, r: int, rank_at, rng) -> bool:
    """Does the rank drop at a random point of ``f = 0``?"""
    import sympy as sp

    for n in names:
        x = symbols[n]
        if sp.degree(f, x) != 1:
            continue
        others = {m: rng.randrange(1, 1000) for m in names if m != n}
        lin = sp.Poly(f.xreplace({symbols[m]: v for m, v in others.items()}), x)
        a, b = lin.all_coeffs()
        if a == 0:
            continue
        root = sp.Rational(-b, a)
        values = {m: v % PRIME for m, v in others.items()}
        values[n] = int(root.p) * pow(int(root.q), -1, PRIME) % PRIME
        return rank_at(values) < r
    return False


def describe_factor(f, sym_layout: Layout) -> str:
    """A readable name for a condition factor (a sympy expression), when it
    is a known geometric one.

    Recognizes ``det [p_i 1]`` of four sensor points (zero exactly when they
    are coplanar) and the components of ``(p_b - p_a) x (p_c - p_a)`` for
    three points (zero when their plane contains that body axis); anything
    else is returned factored.
    """
    import sympy as sp

    points = {
        s.name: sp.Matrix([sp.Symbol(c, real=True) for c in s.position])
        for s in sym_layout.sensors
        if REGISTRY[s.type].position_required
    }
    names = [n for n, v in points.items() if set(v) & f.free_symbols]

    def same(expr) -> bool:
        return sp.expand(f - expr) == 0 or sp.expand(f + expr) == 0

    if len(names) == 4:
        M = sp.Matrix([[*points[n], 1] for n in names])
        if same(M.det()):
            return f"det[p_i 1] of {', '.join(names)}: zero when they are coplanar"
    if len(names) == 3:
        a, b, c = (points[n] for n in names)
        normal = (b - a).cross(c - a)
        for k, axis in enumerate("xyz"):
            if same(sp.expand(normal[k])):
                return (
                    f"[(p_{names[1]} − p_{names[0]}) × (p_{names[2]} − p_{names[0]})]_{axis}: "
                    f"zero when the plane of {', '.join(names)} contains the body {axis} axis"
                )
    return sp.sstr(sp.factor(f))
