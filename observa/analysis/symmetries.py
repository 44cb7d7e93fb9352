"""The symmetries that hide what no motion reveals, named.

A symmetry is a change of the motion (the path, the attitude, the biases)
that leaves every reading as it was.  Its *generators* are the changes it
makes to the start state, to first order, at the generic point: closed
forms of the kinematics (the bias trades take the readings' Jacobian at
the start to say what a bias must take up).  A symmetry is *hidden* by a
layout where some combination of its generators lies in the hidden
subspace of the dynamic view's smooth-motion test
(:mod:`observa.analysis.jets`).  The symmetries are tried from the most
specific to the widest, each said when it hides something the ones before
it did not, and their hidden parts must span the whole subspace (a test
holds every bundled layout and random layouts of every kind to it).
:mod:`observa.analysis.witness` then builds two motions that differ along
one of them and runs both through the independent simulator.

The families, in the order they are tried:

- **moving the whole path** by a constant, a constant velocity or a
  constant acceleration (horizontally, vertically, along one world axis);
- **turning the whole path** by a constant rotation about the vertical, a
  horizontal axis or the magnetic field, through the origin or through a
  beacon or landmark, or about the line through two of them; with an
  acceleration standing in for gravity (*tilting*) when the axis is not
  vertical;
- **turning the body at any rate** ``ψ(t)`` about a world axis (its start
  value, rate and angular acceleration are three generators), with a
  point's path keeping its specific force turned with it (a sensor that
  reads one), its velocity (one that reads a velocity), or its place (the
  body origin, or a sensor that reads where its point is);
- **bias trades**: a constant body rate, a constant body-frame
  acceleration or a vertical move of the path, the biases taking up what
  it changes in their readings;
- **what a partial sensor does not read** along its missing axes (its
  point's acceleration or velocity, the body rate, the attitude);
- **the widest**: the attitude turned by a constant rotation with the path
  moved to keep the readings, and last the body turned at any rate with
  the path moved to keep them: what is left when the readings pin neither
  the path nor the turning (a layout without rate or acceleration
  sensors), named by what is free.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from observa.model.physical import PhysicalModel, euler_to_body
from observa.model.kinematics import rotation_zyx, rotation_zyx_rad
from observa.sensors import REGISTRY

P, V, A, ANG, W, AL = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12), slice(12, 15), slice(15, 18)
#: A generator is hidden when the part of it outside the hidden subspace is
#: below this, relative to its size (scaled coordinates, as the rank's).
HIDDEN_RTOL = 1e-6
#: A hidden direction (unit, scaled) this far outside every named span is unexplained.
UNEXPLAINED = 1e-5
#: Entries of a hidden direction below this fraction of its largest are no movement.
MOVES = 1e-7
E3 = np.eye(3)


@dataclass(frozen=True)
class Symmetry:
    """One named symmetry: its generators at the start state (rows)."""

    name: str
    generators: np.ndarray  # (k, n)


@dataclass(frozen=True)
class Hiding:
    """A symmetry a layout does not break: the hidden part of its span."""

    symmetry: Symmetry
    directions: np.ndarray  # (d, n) hidden directions in its span, caller's units
    coefficients: np.ndarray  # (d, k) the same as combinations of its generators
    states: tuple  # states they move


def _cross(k, v):
    return np.cross(k, v)


def _attitude(x: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Z-Y-X angle change of turning the attitude by a world rotation about ``k``:
    ``E⁻¹ Rᵀ k`` (``E`` maps angle rates to body rates)."""
    R = rotation_zyx_rad(*x[ANG])
    return np.linalg.solve(euler_to_body(x[9], x[10]), R.T @ k)


def gravity(layout) -> np.ndarray:
    """The world gravity vector: what an accelerometer at rest reads, turned to the world and negated."""
    return np.array([0.0, 0.0, -layout.gravity_sign * layout.gravity])


def anchors(layout) -> list:
    """``[(words, world point)]``: the beacons and landmarks a layout's readings are tied to."""
    out = []
    for s in layout.sensors:
        kind = REGISTRY[s.type]
        if kind.anchors is not None:
            out += [(words, np.array(point, float)) for words, point in kind.anchors(s)]
    return out


def fields(layout) -> list:
    return [np.array(s.field, float) for s in layout.sensors if getattr(s, "field", None) is not None]


# --------------------------------------------------------------------------
# Generators at the start state


def rigid(model, x, k, o, tilt: bool) -> np.ndarray:
    """Turning the whole path about the world axis ``k`` through ``o``
    (tilting: with ``(I − Q) g t²/2`` added, so that ``a − g`` turns)."""
    g = np.zeros(len(model.states))
    g[P] = _cross(k, x[P] - o)
    g[V] = _cross(k, x[V])
    g[A] = _cross(k, x[A] - (gravity(model.layout) if tilt else 0.0))
    g[ANG] = _attitude(x, k)
    return g


def shift(model, order: int, e) -> np.ndarray:
    """Moving the whole path by ``e t^order / order!``."""
    g = np.zeros(len(model.states))
    g[(P, V, A)[order]] = e
    return g


def turning(model, x, k, level: str, r, order: int) -> np.ndarray:
    """Turning the body about the world axis ``k`` by ``ψ(t)`` with
    ``ψ^(j)(0) = [j == order]`` (j = 0, 1, 2), the pivot point ``r``'s path
    keeping its ``level`` (position, or velocity or acceleration turned)."""
    R = rotation_zyx_rad(*x[ANG])
    w, alpha = x[W], x[AL]
    u, wr, ar = R @ r, R @ np.cross(w, r), R @ (np.cross(alpha, r) + np.cross(w, np.cross(w, r)))
    kb = R.T @ k
    g = np.zeros(len(model.states))
    grav = gravity(model.layout)
    if order == 0:
        g[ANG] = _attitude(x, k)
        g[P] = -_cross(k, u)
        if level == "acceleration":
            g[V], g[A] = -_cross(k, wr), _cross(k, x[A] - grav)
        elif level == "velocity":
            g[V], g[A] = _cross(k, x[V]), _cross(k, x[A])
        else:
            g[V], g[A] = -_cross(k, wr), -_cross(k, ar)
    elif order == 1:
        g[W], g[AL] = kb, -np.cross(w, kb)
        g[V] = -_cross(k, u)
        g[A] = _cross(k, x[V]) - _cross(k, wr) if level == "velocity" else -2 * _cross(k, wr)
    else:
        g[AL] = kb
        g[A] = -_cross(k, u)
    return g


def bias_trade(J: np.ndarray, dx: np.ndarray) -> np.ndarray:
    """The motion change ``dx`` (kinematic states) with the biases taking up
    what it changes in their readings at the start (least squares over the
    bias columns of the readings' Jacobian ``J``: exact where a bias reads
    what changed)."""
    g = np.zeros(J.shape[1])
    g[:18] = dx
    g[18:] = -np.linalg.lstsq(J[:, 18:], J[:, :18] @ dx, rcond=None)[0]
    return g


def path(model, x) -> np.ndarray:
    """The attitude turned by a constant world rotation (three generators),
    and the path moved in any way (nine: its position, velocity and
    acceleration at the start)."""
    n = len(model.states)
    rows = []
    for k in E3:
        g = np.zeros(n)
        g[ANG] = _attitude(x, k)
        rows.append(g)
    for j in range(9):
        g = np.zeros(n)
        g[j] = 1.0
        rows.append(g)
    return np.array(rows)


# --------------------------------------------------------------------------
# The library of one layout


AXIS_WORDS = {"z": "the vertical", "xy": "a horizontal axis", "x": "the world x axis", "y": "the world y axis",
              "field": "the magnetic field"}  # fmt: skip


def _unit(n: int, j: int) -> np.ndarray:
    g = np.zeros(n)
    g[j] = 1.0
    return g


def pivots(layout) -> list:
    """``[(level, body point, words)]`` for turning the body at any rate:
    the point whose path keeps its acceleration turned (what reads a
    specific force), its velocity turned (what reads a velocity) or its
    place (the body origin, or what reads where its point is)."""
    levels = {"acceleration": "with {}'s acceleration turned with it", "velocity": "with {}'s velocity turned with it"}
    out = []
    for level, words in levels.items():
        out += [(level, np.array(s.numeric_position(), float), words.format(s.name))
                for s in layout.sensors if REGISTRY[s.type].motion == level]  # fmt: skip
    out.append(("position", np.zeros(3), "about the body origin"))
    out += [("position", np.array(s.numeric_position(), float), f"about {s.name}'s point")
            for s in layout.sensors if REGISTRY[s.type].motion == "point"]  # fmt: skip
    unique, seen = [], set()
    for level, r, words in out:
        key = (level, tuple(np.round(r, 12)))
        if key not in seen:
            seen.add(key)
            unique.append((level, r, words))
    return unique


def _unseen_axes(sensor) -> list:
    """Body-frame unit vectors of the axes a partial triaxial sensor does not read."""
    M = rotation_zyx(*sensor.rotation)
    return [M[:, "xyz".index(a)] for a in "xyz" if a not in sensor.axes]


def library(model: PhysicalModel, x: np.ndarray) -> list:
    """Every symmetry of the library that applies to this layout, at ``x``,
    the most specific first (the wide families of the layouts that read
    neither rates nor accelerations last)."""
    lay = model.layout
    n = len(model.states)
    R = rotation_zyx_rad(*x[ANG])
    out: list = []
    axes = {"z": [E3[2]], "xy": [E3[0], E3[1]]}
    for f in fields(lay)[:1]:
        axes["field"] = [f / np.linalg.norm(f)]
    # moving the whole path
    where = {"xy": ("horizontally", "horizontal {}"), "z": ("vertically", "vertical {}"),
             "x": ("along the world x axis", "{} along the world x axis"),
             "y": ("along the world y axis", "{} along the world y axis")}  # fmt: skip
    for order, what in enumerate(("", "velocity", "acceleration")):
        for key in ("xy", "z", "x", "y"):
            vecs = [E3["xyz".index(c)] for c in key]
            name = f"moving the whole path {where[key][0]}" if not what else \
                f"adding a constant {where[key][1].format(what)}"
            out.append(Symmetry(name, np.array([shift(model, order, e) for e in vecs])))
    # turning the whole path by a constant rotation
    for here, o in [("", np.zeros(3))] + anchors(lay):
        through = f" through {here}" if here else ""
        for key, ks in axes.items():
            out.append(Symmetry(f"turning about {AXIS_WORDS[key]}{through}",
                                np.array([rigid(model, x, k, o, False) for k in ks])))  # fmt: skip
            if key != "z" and not here:
                tilted = "tilting" if key == "xy" else f"turning about {AXIS_WORDS[key]}"
                out.append(Symmetry(f"{tilted}, with an acceleration standing in for gravity",
                                    np.array([rigid(model, x, k, o, True) for k in ks])))  # fmt: skip
    named = anchors(lay)
    for i, (wa, oa) in enumerate(named):
        for wb, ob in named[i + 1 :]:
            if np.linalg.norm(ob - oa) > 1e-9:
                k = (ob - oa) / np.linalg.norm(ob - oa)
                out.append(Symmetry(f"turning about the line through {wa} and {wb}",
                                    np.array([rigid(model, x, k, oa, False)])))  # fmt: skip
    # turning the body at any rate about a world axis
    turn_axes = [("z", E3[2]), ("x", E3[0]), ("y", E3[1])] + [("field", k) for k in axes.get("field", [])]
    for level, r, how in pivots(lay):
        for key, k in turn_axes:
            out.append(Symmetry(f"turning the body about {AXIS_WORDS[key]} at any rate, {how}",
                                np.array([turning(model, x, k, level, r, j) for j in range(3)])))  # fmt: skip
    # bias trades
    if n > 18:
        J = model.jacobian(x)
        trades = (("a constant body rate", [np.concatenate([np.zeros(12), e, np.zeros(3)]) for e in E3]),
                  ("a constant acceleration in the body frame",
                   [np.concatenate([np.zeros(6), -R @ e, np.zeros(9)]) for e in E3]),
                  ("moving the whole path vertically", [np.concatenate([E3[2], np.zeros(15)])]))  # fmt: skip
        for words, moves in trades:
            out.append(Symmetry(f"{words}, the biases taking it up", np.array([bias_trade(J, d) for d in moves])))
    # what a partial sensor does not read
    for s in lay.sensors:
        kind = REGISTRY[s.type]
        unseen = _unseen_axes(s) if kind.selectable_axes else []
        rows = []
        for e in unseen:
            if kind.motion == "acceleration":  # its point's acceleration changed along the axis at any rate
                rows.append(np.concatenate([np.zeros(6), R @ e, np.zeros(n - 9)]))
            elif kind.motion == "velocity":  # its point's velocity
                rows += [np.concatenate([np.zeros(3), R @ e, R @ np.cross(x[W], e), np.zeros(n - 9)]),
                         np.concatenate([np.zeros(6), R @ e, np.zeros(n - 9)])]
            elif kind.motion == "rate":  # the body rate about the axis
                rows += [np.concatenate([np.zeros(12), e, np.zeros(n - 15)]),
                         np.concatenate([np.zeros(15), e, np.zeros(n - 18)])]
            elif kind.motion == "attitude":  # the attitude turned about the axis
                rows.append(np.concatenate([np.zeros(9), np.linalg.solve(euler_to_body(x[9], x[10]), e),
                                            np.zeros(n - 12)]))  # fmt: skip
        if rows:
            out.append(Symmetry(f"what {s.name} does not read along its missing axes", np.array(rows)))
    # the wide families, last: what is left free where the readings do not pin the path or the turning
    biases = np.array([_unit(n, j) for j in range(18, n)]).reshape(-1, n)
    everything = np.array([_unit(n, j) for j in range(n)])
    out.append(Symmetry("turning the body by a constant rotation, the path moved to keep the readings",
                        np.vstack([path(model, x), biases])))  # fmt: skip
    out.append(Symmetry("turning the body at any rate, the path moved to keep the readings", everything))
    return out


# --------------------------------------------------------------------------
# Which of them a layout leaves hidden


def span_basis(vectors, tol: float = 1e-9) -> np.ndarray:
    """An orthonormal basis (columns) of the span of ``vectors`` (rows)."""
    M = np.asarray(vectors, float).reshape(len(vectors), -1) if len(vectors) else np.zeros((0, 0))
    if M.size == 0:
        return np.zeros((M.shape[1] if M.ndim == 2 else 0, 0))
    U, sv, _ = np.linalg.svd(M.T, full_matrices=False)
    return U[:, sv > tol * max(sv[0], 1e-300)]


def hidden_part(Q: np.ndarray, scale: np.ndarray, G: np.ndarray, rtol: float = HIDDEN_RTOL) -> np.ndarray:
    """Coefficients ``(d, k)`` of the combinations of the generators ``G``
    ``(k, n)`` that lie in the hidden subspace (orthonormal ``Q`` in the
    coordinates ``scale * x``): a combination is hidden when the part of it
    outside the subspace is below ``rtol`` of it (measured in an
    orthonormal basis of the generators' span)."""
    Gs = G * scale
    norms = np.linalg.norm(Gs, axis=1)
    keep = norms > 0
    if not keep.any() or Q.shape[1] == 0:
        return np.zeros((0, len(G)))
    Gn = Gs[keep] / norms[keep, None]
    Ug, sg, vgt = np.linalg.svd(Gn.T, full_matrices=False)
    good = sg > 1e-9 * sg[0]
    Ug, sg, vgt = Ug[:, good], sg[good], vgt[good]
    outside = Ug - Q @ (Q.T @ Ug)
    _, sv, vt = np.linalg.svd(outside, full_matrices=True)
    sv = np.concatenate([sv, np.zeros(Ug.shape[1] - len(sv))])
    y = vt[sv <= rtol]  # (d, kk) combinations of the orthonormal basis
    inner = (y / sg) @ vgt  # the same over the normalised generators
    coeff = np.zeros((len(y), len(G)))
    coeff[:, keep] = inner / norms[keep]
    return coeff


def hidings(model: PhysicalModel, x: np.ndarray, Q: np.ndarray, scale: np.ndarray) -> tuple:
    """``(hidings, unexplained)``: each symmetry of the library with a
    hidden part, and the states moved by hidden directions that no named
    symmetry spans (empty when the library explains the whole subspace)."""
    found: list = []
    spans: list = []
    for sym in library(model, x):
        coeff = hidden_part(Q, scale, sym.generators)
        if len(coeff) == 0:
            continue
        D = coeff @ sym.generators
        if spans:  # said already by the symmetries before it (the more specific): not said again
            B = span_basis(spans)
            Ds = D * scale
            if np.linalg.norm(Ds - (Ds @ B) @ B.T) <= HIDDEN_RTOL * np.linalg.norm(Ds):
                continue
        spans.extend(D * scale)
        found.append(Hiding(sym, D, coeff, moved(model.states, D)))
    unexplained: tuple = ()
    if Q.shape[1]:
        B = span_basis(spans) if spans else np.zeros((len(scale), 0))
        rest = Q - B @ (B.T @ Q)
        U, sv, _ = np.linalg.svd(rest, full_matrices=False)
        left = U[:, sv > UNEXPLAINED] / scale[:, None]
        unexplained = moved(model.states, left.T) if left.size else ()
    return tuple(found), unexplained


def moved(states: tuple, D: np.ndarray) -> tuple:
    """The states some row of ``D`` moves."""
    if D.size == 0:
        return ()
    top = np.abs(D).max(axis=1, keepdims=True)
    top[top == 0] = 1.0
    hit = (np.abs(D) > MOVES * top).any(axis=0)
    return tuple(s for s, h in zip(states, hit) if h)
