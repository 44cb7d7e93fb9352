"""Global ambiguities that a local rank cannot see.

From a true state, a multi-start Levenberg-Marquardt search looks for other
states that explain the same noiseless readings at one instant.  Only the
states the local view calls observable move; the rest stay at the truth
(they are free anyway).  A solution counts when its weighted residual is at
rounding level, and it is an ambiguity when its physical meaning differs
from the truth: attitudes are compared as rotations (or, when yaw is not
observable, as the gravity direction in the body), never as Euler triples,
so that the chart's own aliases are not reported.

The seed page's examples: three depth sensors leave a mirror attitude
(reflected in the sensors' plane), which a fourth, non-coplanar one
removes; an accelerometer array cannot tell the sign of the rates, since
the centripetal terms are quadratic.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from observa.model.kinematics import rotation_zyx_rad, zyx_from_matrix
from observa.layout import Layout
from observa.model.physical import ANGLES, PhysicalModel, random_state
from observa.sensors import REGISTRY, measurement_order

STARTS = 24
ITERATIONS = 80


@dataclass(frozen=True)
class Ambiguity:
    state: dict  # state -> value (angles in degrees), the observable states only
    differs_in: tuple  # what tells it from the truth


def _weights(layout: Layout, model: PhysicalModel) -> np.ndarray:
    w = []
    for s in measurement_order(layout):  # the order of the model's rows
        kind = REGISTRY[s.type]
        w += [1.0 / (sd or kind.noise) for sd in kind.noise_of(s)]  # a zero noise still needs a finite weight
    return np.array(w)


def _world_scale(layout: Layout, truth: np.ndarray) -> float | None:
    """How far the known world points of the layout (a beacon, landmarks:
    keys in metres) lie from the true position; ``None`` without any.  A
    second pose that sees them alike (perspective-three-point) is that far
    off, beyond the reach of starts near the truth."""
    points = []
    for s in layout.sensors:
        for key in REGISTRY[s.type].keys:
            value = s.option(key.name)
            if key.form in ("triple", "points") and key.limit and key.limit[1] == "m" and value is not None:
                points += [value] if key.form == "triple" else list(value)
    if not points:
        return None
    return float(np.linalg.norm(np.array(points, float) - truth[:3], axis=1).max())


def _readable(layout: Layout, x: np.ndarray) -> bool:
    """Every sensor has a reading at ``x`` (a camera's landmarks in front of
    it, a rangefinder's ray on the floor): a state where one has none is no
    ambiguity, even if the formula agrees."""
    return all(REGISTRY[s.type].valid is None or bool(np.all(REGISTRY[s.type].valid(s, layout, x[:18])))
               for s in layout.sensors)  # fmt: skip


def _solve(model, x, free, z, weights) -> tuple[np.ndarray, float]:
    lam = 1e-3
    r = weights * (model.h(x) - z)
    cost = r @ r
    for _ in range(ITERATIONS):
        J = weights[:, None] * model.jacobian(x)[:, free]
        A = J.T @ J
        g = J.T @ r
        step = np.linalg.solve(A + lam * np.diag(np.diag(A) + 1e-12), -g)
        trial = x.copy()
        trial[free] += step
        rt = weights * (model.h(trial) - z)
        if rt @ rt < cost:
            x, r, cost, lam = trial, rt, rt @ rt, lam / 3
            if cost < 1e-24:
                break
        else:
            lam *= 4
    return x, float(cost)


def _meaning(model, x, free_names) -> dict:
    """What a state means physically, for comparing solutions."""
    out = {s: x[model.states.index(s)] for s in free_names if s not in ANGLES}
    angles = [a for a in ANGLES if a in free_names]
    if angles:
        R = rotation_zyx_rad(*x[9:12])
        if "yaw" in angles:
            out["R"] = R.ravel()
        else:
            out["R3"] = R[2]  # the gravity direction in the body
    return out


def find_ambiguities(layout: Layout, observable: tuple, seed: int = 0, starts: int = STARTS) -> tuple:
    """Other states that give the same readings as a random true state."""
    model = PhysicalModel.of(layout)
    truth = random_state(model, seed)
    free = [model.states.index(s) for s in observable]
    if not free:
        return ()
    z = model.h(truth)
    weights = _weights(layout, model)
    rng = np.random.default_rng(seed + 11)
    names = [model.states[j] for j in free]
    reference = _meaning(model, truth, names)
    scale = _world_scale(layout, truth)
    found: list = []
    for k in range(starts):
        start = truth.copy()
        for j, s in zip(free, names):
            if s == "pitch":
                start[j] = rng.uniform(-1.4, 1.4)
            elif s in ANGLES:
                start[j] = rng.uniform(-np.pi, np.pi)
            elif s in ("p_x", "p_y", "p_z") and scale is not None and k % 2:  # every other start: as far as the world points
                start[j] = truth[j] + rng.normal(0, scale)
            else:
                start[j] = truth[j] + rng.normal(0, 1.0 + abs(truth[j]))
        x, cost = _solve(model, start, free, z, weights)
        if cost > 1e-16 * max(1.0, float((weights * z) @ (weights * z))) or not _readable(layout, x):
            continue
        meaning = _meaning(model, x, names)
        differs = tuple(k for k in reference if np.abs(np.asarray(meaning[k]) - reference[k]).max() > 1e-4)
        if not differs:
            continue
        if any(all(np.abs(np.asarray(meaning[k]) - f[1][k]).max() < 1e-4 for k in meaning) for f in found):
            continue
        found.append((x, meaning, differs))
    out = []
    for x, _, differs in found:
        state = {s: float(x[j]) for j, s in zip(free, names)}
        if all(a in names for a in ANGLES):  # the chart's own angles (pitch within 90 degrees), not an alias
            state.update(zip(ANGLES, zyx_from_matrix(rotation_zyx_rad(*x[9:12]))))
        else:  # the angles not searched stay at the truth: only turns of 360 degrees are aliases
            state.update({a: float((np.degrees(state[a]) + 180.0) % 360.0 - 180.0) for a in ANGLES if a in state})
        pretty = tuple("attitude" if k in ("R", "R3") else k for k in differs)
        out.append(Ambiguity(state, pretty))
    return tuple(out)
