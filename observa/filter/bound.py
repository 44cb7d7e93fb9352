"""How well over time: the posterior Cramér–Rao bound along a motion.

For the layout's stochastic model (the motion model with its process
noise, the sensors' noise, the filter's prior as the information at the
start), the bound on the error covariance of any estimator follows the
recursion of Tichavský, Muravchik and Nehorai (1998).  With additive
Gaussian noise and the Jacobians taken along the true trajectory it is the
Riccati recursion of a Kalman filter linearised about the truth:

    J₀ = P₀⁻¹,   J_{k+1} = (Q + F_k J_k⁻¹ F_kᵀ)⁻¹ + H_{k+1}ᵀ R⁻¹ H_{k+1},

so it is computed by the compiled filter loop in its ideal mode, which
never reads the readings' values for its covariance.  That mode holds
each step's process noise in the body frame
(:func:`observa.filter.ekf.ideal_transition`), which keeps the symmetries
of the physics in the linearisation: the recursion is the bound of that
linearised model along this trajectory, the filter's own best case, not a
bound proven for every estimator of the nonlinear system.  σ(t) is the square
root of the diagonal of ``J⁻¹``: a bound for each state with every other
state a nuisance.  It is an answer for *this* trajectory (seeded), and, as
the filter's, for the process model's smoothness: what the dynamic view's
"whatever the motion" refuses, this bound counts.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from observa.errors import InputError
from observa.filter.ekf import ready, run_filter
from observa.filter.simulate import Motion, record
from observa.layout import Layout
from observa.model.physical import PhysicalModel
from observa.vocabulary import MOTIONS

#: Times (s) the table shows, when the run is that long; the end is always shown.
SHOWN_TIMES = (1.0, 10.0, 60.0)
#: A steady state: over the last half of the run σ grows or shrinks no faster
#: than t to this power (a constant being learnt shrinks as t^-0.5, a drift
#: left unobserved grows as t^0.5 or faster; the motion makes σ wobble).
STEADY = 0.05
#: σ at or above this fraction of the prior's σ is held at the prior, not learnt.
HELD_AT_PRIOR = 0.9
#: A motion "with a mean speed": its horizontal displacement over the run at
#: least this (m/s); only then is a horizontal drift given as a share of the
#: distance travelled (the figure dead-reckoning designers quote).
MEAN_SPEED = 0.1


def learnt(sigma: float, prior: float) -> bool:
    """Whether the readings brought σ down from the filter's prior: below
    :data:`HELD_AT_PRIOR` of it (else held, not learnt).

    >>> learnt(0.5, 1.0), learnt(0.95, 1.0), learnt(3.0, 1.0)
    (True, False, False)
    """
    return sigma < HELD_AT_PRIOR * prior


@dataclass(frozen=True)
class Drift:
    """How a σ the readings do not hold grows: ``σ(t) ≈ rate · t^power``
    (``t`` in seconds, σ in the state's unit), fitted on log axes over the
    last half of the run; for horizontal position along a motion with a mean
    speed, σ at the end as a share of the distance travelled (%, else None)."""

    rate: float
    power: float
    percent_of_distance: float | None = None


@dataclass(frozen=True)
class BoundOverTime:
    """σ(t) of every state along one simulated motion.

    Attributes
    ----------
    states : tuple of str
    times : ndarray ``(T,)``
        Seconds.
    sigma : ndarray ``(T, n)``
        The bound at each time, SI units (angles in radians).
    prior : ndarray ``(n,)``
        σ at the start (the filter's prior).
    steady_state : dict
        ``{state: σ or None}``: σ at the end when, over the last half of
        the run, it follows ``t^k`` with ``|k| <`` :data:`STEADY` (fitted on
        log axes); ``None`` while it still grows or shrinks.
    reached : dict
        ``{state: seconds or None}`` for each ``--target``: when σ first fell
        to the target (``None``: not within the run).
    targets : dict
        ``{state: target σ}`` as asked, SI units.
    drift : dict
        ``{state: Drift}`` for each state whose σ still grows over the last
        half of the run (the readings do not hold it): σ ≈ ``rate · t^power``.
    ended : tuple or None
        ``(seconds, reason)`` when the run could not go on (a numerical
        reason, never a growing σ); σ is infinite from there.
    """

    layout: str
    motion: str
    duration: float
    rate: float
    seed: int
    states: tuple
    times: np.ndarray
    sigma: np.ndarray
    prior: np.ndarray
    steady_state: dict
    reached: dict
    targets: dict
    units: dict
    drift: dict = field(default_factory=dict)
    ended: tuple | None = None
    #: ``{sensor: (readings per second, windows)}``: when each reads.
    sensors: dict = field(default_factory=dict)
    #: The true state and the bound's covariance ``(n, n)`` (SI, angles) at the
    #: end: for the σ of a function of the states (``observa ros``: the body's velocity).
    end_state: np.ndarray | None = None
    end_covariance: np.ndarray | None = None

    def shown_times(self) -> list:
        """Indices of the times the table shows (1 s, 10 s, 60 s, the end)."""
        picks = [int(np.searchsorted(self.times, t - 1e-9)) for t in SHOWN_TIMES if t < self.times[-1] - 1e-9]
        return sorted(set(picks)) + [len(self.times) - 1]


@dataclass(frozen=True)
class WindowBound:
    """The bound at the end of the dynamic view's window: ``sigma``
    (``{state: σ}``) and ``combination_sigma`` (one per combination asked)."""

    sigma: dict
    combination_sigma: tuple


def bound_over_window(model: PhysicalModel, x: np.ndarray, combinations: tuple = (), steps: int = 30,
                      dt: float = 0.1):  # fmt: skip
    """The bound the dynamic view's window reaches: the same recursion from
    the filter's prior, along the noise-free motion from ``x`` (``steps``
    samples ``dt`` apart).  ``{state: σ}`` for every state (a number even
    where the view calls the state hidden: the prior and the smoothness of
    the motion bound it) and one σ per combination.

    >>> from observa.layout import layout_from_dict
    >>> from observa.model.physical import random_state
    >>> m = PhysicalModel.of(layout_from_dict({"sensors": [{"type": "depth", "position": [0, 0, 0]}]}))
    >>> b = bound_over_window(m, random_state(m, 0))
    >>> b.sigma["p_z"] < 0.01 < b.sigma["p_x"]
    True
    """
    from observa.filter.stochastic import prior_sigma, process_model
    from observa.model.physical import motion_step

    ready(model, "motion")  # one notice on a cold cache: the track's steps and the filter
    track = [np.asarray(x, float)]
    for _ in range(steps - 1):
        track.append(motion_step(track[-1], dt)[0])
    truth = np.array(track)
    times = np.arange(steps) * dt
    sigma0 = prior_sigma(model)
    run = run_filter(model, times, np.zeros((steps, len(model.measurements))), model.noise, truth, truth[0],
                     np.diag(sigma0**2), process_model(model.layout), ideal=True)  # fmt: skip
    P = run.covariance
    sigma = {s: float(run.sigmas[-1, j]) for j, s in enumerate(model.states)}
    combo = []
    for c in combinations:
        v = np.array([c.get(s, 0.0) for s in model.states])
        combo.append(float(np.sqrt(max(v @ P @ v, 0.0))))
    return WindowBound(sigma, tuple(combo))


def bound_over_time(layout: Layout, motion: str = "excite", duration: float = 60.0, rate: float = 100.0,
                    seed: int = 0, targets: dict | None = None) -> BoundOverTime:  # fmt: skip
    """The posterior Cramér–Rao bound of every state along ``motion``.

    >>> from observa.layout import layout_from_dict
    >>> lay = layout_from_dict({"sensors": [{"type": "gyroscope", "bias": True}, {"type": "magnetometer"}]})
    >>> b = bound_over_time(lay, duration=20.0, rate=50.0)
    >>> bool(b.sigma[-1, b.states.index("b_gyroscope1_z")] < 0.1 * b.prior[b.states.index("b_gyroscope1_z")])
    True
    """
    from observa.filter.stochastic import prior_sigma, process_model
    from observa.model.units import state_units

    if motion not in MOTIONS:
        raise InputError(f"motion {motion!r}: one of {', '.join(MOTIONS)}")
    if not (np.isfinite(duration) and np.isfinite(rate)) or duration <= 0 or rate <= 0 or duration * rate < 10:
        raise InputError("duration and rate: finite, and their product at least 10 samples", about="run")
    layout = layout.at_rate(rate) if rate != layout.rate else layout
    model = PhysicalModel.of(layout)
    from observa.filter.schedule import check_windows, samples, sensor_rate
    from observa.filter.simulate import check_noise, check_size

    check_windows(layout, duration)
    check_size(len(model.states), duration, rate, samples(layout, duration, rate))
    check_noise(layout)
    targets = dict(targets or {})
    for name, value in targets.items():
        if name not in model.states:
            raise InputError(f"target {name}: not a state of this layout ({' '.join(model.states)})")
        if not value > 0:
            raise InputError(f"target {name}={value}: a standard deviation above zero")
    rec = record(layout, Motion.named(motion, seed), duration, rate, seed)
    sigma0 = prior_sigma(model)
    # the ideal filter reads no numbers, only which readings exist: one not taken (NaN) stays missing
    absent = np.where(np.isnan(rec.readings), np.nan, 0.0)
    run = run_filter(model, rec.times, absent, rec.noise, rec.truth, rec.truth[0],
                     np.diag(sigma0**2), process_model(layout), ideal=True)  # fmt: skip
    sig = run.sigmas
    half = slice(len(sig) // 2, None)
    steady, drift = {}, {}
    distance, mean_speed = _travelled(rec.truth, duration)
    for j, s in enumerate(model.states):
        end, track = sig[-1, j], sig[half, j]
        ok = np.isfinite(end) and np.all(track > 0) and np.all(np.isfinite(track)) and len(track) > 2
        k, c = np.polyfit(np.log(rec.times[half]), np.log(track), 1) if ok else (np.inf, 0.0)
        steady[s] = float(end) if abs(k) < STEADY else None
        if ok and k >= STEADY:  # still growing: the readings do not hold it
            share = 100.0 * end / distance if s in ("p_x", "p_y") and mean_speed >= MEAN_SPEED else None
            drift[s] = Drift(float(np.exp(c)), float(k), None if share is None else float(share))
    reached = {}
    for name, value in targets.items():
        below = np.flatnonzero(sig[:, model.states.index(name)] <= value)
        reached[name] = float(rec.times[below[0]]) if below.size else None
    ended = (run.diverged_at, run.reason) if run.diverged_at is not None else None
    when = {sn.name: (sensor_rate(sn, layout), tuple(sn.option("available") or ())) for sn in layout.sensors}
    return BoundOverTime(layout.name or layout.source, motion, duration, rate, seed, model.states, rec.times,
                         sig, sigma0, steady, reached, targets, state_units(model.states, layout), drift,
                         ended, when, rec.truth[-1, : len(model.states)].copy(), run.covariance)  # fmt: skip


def _travelled(truth: np.ndarray, duration: float) -> tuple:
    """``(path length, mean speed)`` of the horizontal position along the
    true motion (m, m/s): the distance travelled, and the net displacement
    over the run's duration."""
    xy = truth[:, :2]
    length = float(np.sum(np.linalg.norm(np.diff(xy, axis=0), axis=1)))
    return length, float(np.linalg.norm(xy[-1] - xy[0])) / duration
