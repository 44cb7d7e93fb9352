"""``observa witness``: two motions whose readings agree while a state differs.

For a state the dynamic view calls ``never``, the witness takes a generic
smooth motion *a* (the simulator's sinusoids, small enough that every
reading exists along it) and builds a motion *b* that starts apart from it
along the named symmetry that hides the state (the direction of its hidden
part that moves the state most) and reads the same: *b* is *a* plus
Chebyshev polynomials in the position and the Z-Y-X angles, and biases of
its own, found by Gauss–Newton (minimum-norm steps) on the model's readings
at Chebyshev points of the window, the state's start held apart.  Then both
go through the independent simulator (:func:`observa.filter.simulate.record`,
finite differences of the two trajectories, no model), and the witness
reports the largest difference of any reading over its noise σ and the
start states' difference.  The model builds *b*; the simulator judges it:
a wrong model, or a state hidden by mistake, shows as readings that differ.

A state the view calls observable (``any_motion`` or ``smooth_motion``)
has no witness: the answer says so, and for ``smooth_motion`` which special
motion hides it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import chebyshev as cheb

from observa.errors import InputError
from observa.layout import Layout
from observa.model.physical import PhysicalModel, euler_to_body

#: The window (s), the simulator's sample rate (Hz) and the polynomials' degree.
DURATION = 1.5
RATE = 50.0
DEGREE = 14
#: Readings that differ by less than this many σ agree (rounding of the
#: simulator's finite differences sits near 1e-8 σ).
AGREE = 1e-3
#: How far the start moves: no state by more than this fraction of its prior σ.
MOVE = 0.5
#: A witness shows a state differs when it moves by at least this fraction
#: of its prior σ (the readings agree within 1e-3 σ, mostly near 1e-8 σ).
MOVED = 1e-4
#: The motion's size (the simulator's random motion scaled down, so that
#: rays meet the floor and landmarks stay in view).
SCALE = 0.3
#: The special motion that hides a smooth_motion state.
SPECIAL = "a motion whose acceleration and angular acceleration stay constant (the any-motion test's path)"


@dataclass(frozen=True)
class Witness:
    """The answer of ``observa witness``.

    ``a`` and ``b``: ``{"initial": {state: value}, "inputs": {"times": [...],
    "a": [[x, y, z], ...], "alpha": [...]}}`` (SI, angles in radians; the
    inputs of the motion model along the motion, world ``a`` and body
    ``alpha``, every 0.1 s), from the simulator's trajectories; ``None``
    for an observable state.
    """

    layout: str
    state: str
    tier: str
    observable: bool
    symmetry: str | None
    special: str | None
    a: dict | None
    b: dict | None
    max_reading_difference: float | None  # largest |b − a| of any reading over its σ
    worst_reading: str | None
    state_difference: dict | None  # state -> b − a at the start, SI (radians)
    residual: float | None  # the model's readings of b against a's at the solve's points, σ
    duration: float
    rate: float
    seed: int

    @property
    def indistinguishable(self) -> bool:
        return self.max_reading_difference is not None and self.max_reading_difference <= AGREE


def _motion_a(seed: int):
    from observa.filter.simulate import Motion

    return Motion.random(seed, scale=SCALE)


def _jets_of(motion, t: np.ndarray) -> tuple:
    """Position and angles of a :class:`Motion` with their first two time
    derivatives, in closed form: ``(c, c', c'')`` each ``(len(t), 6)``."""
    arg = motion.frequencies[None] * t[:, None, None] + motion.phases[None]
    A, f = motion.amplitudes[None], motion.frequencies[None]
    c = motion.offsets + (A * np.sin(arg)).sum(axis=2)
    d1 = (A * f * np.cos(arg)).sum(axis=2)
    d2 = -(A * f**2 * np.sin(arg)).sum(axis=2)
    if motion.drift is not None:
        c, d1 = c + t[:, None] * motion.drift, d1 + motion.drift
    return c, d1, d2


def _rates(ang, d1, d2):
    """Body rate and angular acceleration from Z-Y-X angles and their
    derivatives (``w = E(roll, pitch) θ'``), arrays ``(..., 3)``; complex-safe."""
    r, p = ang[..., 0], ang[..., 1]
    cr, sr, cp, sp = np.cos(r), np.sin(r), np.cos(p), np.sin(p)
    dr, dp, dy = d1[..., 0], d1[..., 1], d1[..., 2]
    w = np.stack([dr - sp * dy, cr * dp + sr * cp * dy, -sr * dp + cr * cp * dy], axis=-1)
    e1 = d2[..., 0] - sp * d2[..., 2] - cp * dp * dy
    e2 = cr * d2[..., 1] - sr * dr * dp + sr * cp * d2[..., 2] + (cr * cp * dr - sr * sp * dp) * dy
    e3 = -sr * d2[..., 1] - cr * dr * dp + cr * cp * d2[..., 2] + (-sr * cp * dr - cr * sp * dp) * dy
    return w, np.stack([e1, e2, e3], axis=-1)


class _Solve:
    """Motion *b* = *a* + Chebyshev offsets in position and angles (degree
    :data:`DEGREE` on ``[0, T]``) and its biases, as a vector of unknowns."""

    def __init__(self, model: PhysicalModel, motion, T: float, biases_a: np.ndarray, scale_b: np.ndarray):
        self.model, self.motion, self.T = model, motion, T
        self.nb = len(model.states) - 18
        self.biases_a, self.scale_b = biases_a, scale_b
        nodes = np.cos(np.pi * (np.arange(2 * DEGREE + 2) + 0.5) / (2 * DEGREE + 2))  # Chebyshev points
        self.times = np.concatenate([[0.0], np.sort((nodes + 1) * T / 2)])
        s = 2 * self.times / T - 1
        eye = np.eye(DEGREE + 1)
        self.V = [cheb.chebval(s, cheb.chebder(eye, k) if k else eye).T * (2 / T) ** k for k in range(3)]
        self.base = _jets_of(motion, self.times)
        self.size = 6 * (DEGREE + 1) + self.nb

    def states(self, theta: np.ndarray) -> np.ndarray:
        """``(..., len(times), n)`` states of *b* for unknowns ``(..., size)`` (complex-safe)."""
        theta = np.asarray(theta)
        coef = theta[..., : 6 * (DEGREE + 1)].reshape(theta.shape[:-1] + (6, DEGREE + 1))
        c, d1, d2 = (self.base[k] + np.swapaxes(coef @ self.V[k].T, -1, -2) for k in range(3))
        w, alpha = _rates(c[..., 3:], d1[..., 3:], d2[..., 3:])
        b = self.biases_a + theta[..., 6 * (DEGREE + 1) :] * self.scale_b
        b = np.broadcast_to(b[..., None, :], c.shape[:-1] + (self.nb,))
        return np.concatenate([c[..., :3], d1[..., :3], d2[..., :3], c[..., 3:], w, alpha, b], axis=-1)

    def offsets(self, theta: np.ndarray):
        coef = theta[: 6 * (DEGREE + 1)].reshape(6, DEGREE + 1)
        return lambda t: cheb.chebval(2 * np.asarray(t) / self.T - 1, coef.T).T


def _readings(model, X) -> tuple:
    out, jac = [], []
    for x in X:
        h, H = model.h_and_jacobian(x)
        out.append(h)
        jac.append(H)
    return np.array(out), np.array(jac)


class _Case:
    """What every witness on one layout along one motion *a* shares: the
    solve's points, *a*'s readings there and simulated, the hidden
    subspace at *a*'s start and the symmetries that hide it."""

    def __init__(self, layout, model, seed: int, attempt: int, duration: float, rate: float, prior):
        from observa.analysis.jets import generic_inputs, hidden, jet_matrix
        from observa.analysis.symmetries import hidings
        from observa.filter.simulate import record

        self.layout, self.model, self.prior, self.seed = layout, model, prior, seed
        self.duration, self.rate = duration, rate
        self.motion = _motion_a(seed + attempt)
        c, d1, d2 = _jets_of(self.motion, np.zeros(1))
        w, alpha = _rates(c[:, 3:], d1[:, 3:], d2[:, 3:])
        n = len(model.states)
        self.x0 = np.concatenate([c[0, :3], d1[0, :3], d2[0, :3], c[0, 3:], w[0], alpha[0], np.zeros(n - 18)])
        self.solve = _Solve(model, self.motion, duration, np.zeros(n - 18), prior[18:])
        zero = np.zeros(self.solve.size)
        X = self.solve.states(zero)
        self.want, H = _readings(model, X.real)
        self.jacobian, self.dX = self._jacobian(zero, H)
        self.Q, self.scale = hidden(*jet_matrix(model, self.x0, generic_inputs(seed)))
        self.found = hidings(model, self.x0, self.Q, self.scale)[0]
        self.rec_a = record(layout, self.motion, duration, rate, seed, turn_on={}, noisy=False)

    def _jacobian(self, theta, H) -> np.ndarray:
        """d (readings / σ) / d theta at the solve's points, by complex steps on the states."""
        step = 1e-30
        C = self.solve.size
        dX = np.moveaxis(self.solve.states(theta + 1j * step * np.eye(C)).imag / step, 0, -1)  # (T, n, C)
        return (np.einsum("tmn,tnc->tmc", H, dX) / self.model.noise[None, :, None]).reshape(-1, C), dX

    def direction(self, j: int, every: tuple = ()):
        """``(symmetry name or None, direction with 1 at state j)``: the
        hidden direction that moves state ``j`` most, within the first
        named symmetry that moves it; with ``every`` (state indices), a
        hidden direction that moves each of them (seeded signs)."""
        e = np.zeros(len(self.scale))
        if every:  # seeded signs, then weights that even out each state's move (in prior units)
            idx = list(every)
            weights = np.random.default_rng([self.seed, 29]).choice([-1.0, 1.0], len(idx))
            for _ in range(3):
                e[:] = 0.0
                e[idx] = weights * self.scale[idx]
                d = (self.Q @ (self.Q.T @ e)) / self.scale
                size = np.abs(d[idx] / self.prior[idx])
                weights = weights / np.maximum(size / size.max(), 0.05)
            return None, d / d[j]
        e[j] = self.scale[j]
        for h in self.found:
            if self.model.states[j] in h.states:
                B = np.linalg.qr((h.directions * self.scale).T)[0]
                d = (B @ (B.T @ e)) / self.scale
                if abs(d[j]) > 1e-9 * np.abs(d).max():
                    return h.symmetry.name, d / d[j]
        d = (self.Q @ (self.Q.T @ e)) / self.scale  # no named symmetry moves it: the hidden subspace itself
        return None, d / d[j]

    def solve_b(self, j: int, target: float, theta: np.ndarray):
        """Newton on *b*'s readings (the chord's Jacobian kept while it
        halves the residual, renewed when it does not; minimum-norm steps,
        columns equilibrated; each step halved until the residual falls):
        *b* reads as *a* at the solve's points, state ``j`` ``target`` apart
        at the start."""
        solve, model = self.solve, self.model
        start = solve.states(np.zeros(solve.size))[0, j].real + target
        weight = 1e3 / max(abs(target), 1e-300)

        def residual_of(theta):
            X = solve.states(theta).real
            got, H = _readings(model, X)
            gap = model.angle_difference(got - self.want, self.want)  # angles: the small difference
            return np.concatenate([(gap / model.noise).ravel(), [weight * (X[0, j] - start)]]), H

        def solver(A, pin):  # the minimum-norm step's operator (columns equilibrated), kept while A is
            M = np.vstack([A, weight * pin])
            norms = np.linalg.norm(M, axis=0)
            norms[norms == 0] = 1.0
            return np.linalg.pinv(M / norms, rcond=1e-10) / norms[:, None]

        step_of = solver(self.jacobian, self.dX[0, j][None])
        r, H = residual_of(theta)
        fresh = False
        for _ in range(40):
            if np.abs(r[:-1]).max() < 1e-11 and abs(r[-1]) < 1e-9:
                break
            delta = step_of @ r
            before = np.linalg.norm(r)
            for _ in range(12):  # halve the step until the residual falls
                r2, H2 = residual_of(theta - delta)
                if np.linalg.norm(r2) < before:
                    theta, r, H = theta - delta, r2, H2
                    break
                delta = delta / 2
            if np.linalg.norm(r) > 0.5 * before:  # slow: a Jacobian at the point reached
                if fresh and np.linalg.norm(r) >= 0.99 * before:
                    break  # renewed and still stalled
                A, dX = self._jacobian(theta, H)
                step_of, fresh = solver(A, dX[0, j][None]), True
            else:
                fresh = False
        return theta, float(np.abs(r[:-1]).max())

    def witness_of(self, j: int, sign: float, size: float, every: tuple = ()):
        """One try: *b* moved ``sign * size`` of the way, simulated."""
        from observa.filter.simulate import Path, record

        symmetry, d = self.direction(j, every)
        target = sign * size * MOVE / np.abs(d / self.prior).max()  # d[j] = 1: the state's own move
        theta = _guess(self.solve, self.model, self.x0, d * target / 4)
        for part in (0.25, 0.5, 1.0):  # continuation: a quarter of the move, a half, all of it
            theta, residual = self.solve_b(j, part * target, theta)
            theta = theta * 2 if part < 1 else theta
        if residual > 1e3 * AGREE:
            return np.inf, None, symmetry, residual, None  # the model's own readings disagree
        offsets = self.solve.offsets(theta)
        motion = self.motion
        path = Path(lambda t: motion.coordinates_many(t) + offsets(t))
        biases_b = dict(zip(self.model.states[18:], self.solve.states(theta)[0, 18:].real))
        rec_b = record(self.layout, path, self.duration, self.rate, self.seed, turn_on=biases_b, noisy=False)
        diff, worst = _difference(self.model, self.rec_a, rec_b)
        return diff, worst, symmetry, residual, rec_b


def witness(layout: Layout, state: str, seed: int = 0, duration: float = DURATION, rate: float = RATE) -> Witness:
    """Two motions, simulated, whose readings agree while ``state`` differs
    (a ``never`` state); for an observable state the tier and why."""
    return witnesses(layout, (state,), seed, duration, rate)[0]


def witnesses(layout: Layout, states=None, seed: int = 0, duration: float = DURATION,
              rate: float = RATE) -> tuple:  # fmt: skip
    """A :class:`Witness` per state of ``states`` (each a state of the
    layout), each along the named symmetry that moves it most; or with
    ``states=None`` witnesses that cover every ``never`` state: each along
    a hidden direction that moves every never state not yet covered
    (symmetries combined, so ``symmetry`` is None), covering every state it
    moves by at least :data:`MOVED` of its prior σ (one witness, mostly)."""
    from observa.analysis.views.physical import tiers_at
    from observa.filter.stochastic import prior_sigma
    from observa.model.physical import random_state
    from observa.vocabulary import did_you_mean

    model = PhysicalModel.of(layout)
    for state in states or ():
        if state not in model.states:
            raise InputError(f"{state!r}: not a state of this layout{did_you_mean(state, model.states)}",
                             about="state")  # fmt: skip
    if not (np.isfinite(duration) and duration > 0 and np.isfinite(rate) and rate > 0 and duration * rate >= 10):
        raise InputError("duration and rate: finite, above zero, and at least 10 samples", about="duration")
    name = layout.name or layout.source
    tier = tiers_at(model, random_state(model, seed), seed)
    prior = prior_sigma(model)
    cases: dict = {}
    out, covered = [], set()
    never = tuple(s for s in model.states if tier[s] == "never")
    wanted = states if states is not None else never
    for state in wanted:
        if states is None and state in covered:
            continue
        if tier[state] != "never":
            out.append(Witness(name, state, tier[state], True, None,
                               SPECIAL if tier[state] == "smooth_motion" else None, None, None, None, None, None,
                               None, duration, rate, seed))  # fmt: skip
            continue
        j = model.states.index(state)
        # without states asked: one direction that moves every never state not yet moved
        every = tuple(model.states.index(s) for s in never if s not in covered) if states is None else ()
        best = None
        # a motion along which every reading exists, for a and for b; the move either way, then a
        # quarter of it (a finite symmetry may bend away from its first-order direction)
        for attempt, size, sign in ((a, z, g) for a in range(3) for z in (1.0, 0.25) for g in (1.0, -1.0)):
            if attempt not in cases:
                cases[attempt] = _Case(layout, model, seed, attempt, duration, rate, prior)
            case = cases[attempt]
            if every:  # the state pinned: the one this direction moves most, in prior units
                _, d = case.direction(j, every)
                j = max(every, key=lambda i: abs(d[i] / prior[i]))
            diff, worst, symmetry, residual, rec_b = case.witness_of(j, sign, size, every)
            if best is None or diff < best[0]:
                best = (diff, worst, symmetry, residual, case.rec_a, rec_b, j)
            if np.isfinite(diff) and diff <= AGREE:
                break
        diff, worst, symmetry, residual, rec_a, rec_b, j = best
        state = model.states[j]
        if rec_b is None:
            out.append(Witness(name, state, "never", False, symmetry, None, _motion_json(model, rec_a), None,
                               None, None, None, residual, duration, rate, seed))  # fmt: skip
            continue
        moved = rec_b.truth[0] - rec_a.truth[0]
        covered |= {s for s, v, p in zip(model.states, moved, prior) if abs(v) >= MOVED * p} | {state}
        out.append(Witness(name, state, "never", False, symmetry, None, _motion_json(model, rec_a),
                           _motion_json(model, rec_b), float(diff), worst, dict(zip(model.states, map(float, moved))),
                           residual, duration, rate, seed))  # fmt: skip
    return tuple(out)


def _guess(solve: _Solve, model, x0: np.ndarray, dx: np.ndarray) -> np.ndarray:
    """Offsets whose start jets are ``dx``'s (position, velocity and
    acceleration; angles, and their rates from ``w`` and ``alpha``), and
    the biases ``dx`` moves: a start for Gauss–Newton."""
    t = solve.times
    E = euler_to_body(x0[9], x0[10])
    rate_d = np.linalg.solve(E, dx[12:15])
    acc_d = np.linalg.solve(E, dx[15:18])
    p = dx[0:3] + np.outer(t, dx[3:6]) + np.outer(t**2 / 2, dx[6:9])
    a = dx[9:12] + np.outer(t, rate_d) + np.outer(t**2 / 2, acc_d)
    fit = np.linalg.lstsq(solve.V[0], np.hstack([p, a]), rcond=None)[0]  # (DEGREE + 1, 6)
    return np.concatenate([fit.T.ravel(), dx[18:] / solve.scale_b if solve.nb else np.zeros(0)])


def _difference(model, rec_a, rec_b) -> tuple:
    """The largest reading difference over its σ, and which reading."""
    with np.errstate(invalid="ignore"):
        gap = model.angle_difference(rec_b.readings - rec_a.readings, rec_a.readings)  # angles: the small difference
        gap = np.abs(gap) / np.where(model.noise > 0, model.noise, 1.0)
    both = np.isnan(rec_a.readings) & np.isnan(rec_b.readings)
    gap = np.where(both, 0.0, gap)
    gap = np.where(np.isnan(gap), np.inf, gap)  # a reading one motion has and the other not
    k = np.unravel_index(int(np.argmax(gap)), gap.shape)
    return float(gap[k]), model.measurements[k[1]]


def _motion_json(model, rec) -> dict:
    every = max(1, int(round(0.1 * (len(rec.times) - 1) / max(rec.times[-1], 1e-9))))
    pick = slice(None, None, every)
    return {"initial": {s: float(v) for s, v in zip(model.states, rec.truth[0])},
            "inputs": {"times": [float(t) for t in rec.times[pick]],
                       "a": rec.truth[pick, 6:9].tolist(), "alpha": rec.truth[pick, 15:18].tolist()}}  # fmt: skip


__all__ = ["AGREE", "MOVED", "Witness", "witness", "witnesses"]
