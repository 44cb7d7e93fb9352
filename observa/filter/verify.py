"""``observa verify``: a real filter on simulated data checks the verdicts.

The independent simulator (:mod:`observa.filter.simulate`) moves the body and
records every sensor from its own trajectory; the EKF (:mod:`observa.filter.ekf`)
runs twice from perturbed initial states, once with the default prior and
once from the same start with a prior ten times wider.
The filter has *learnt* along a direction when both hold:

- the data taught the filter something: its final sigma along it is well
  below (``<= 0.3x``) both the prior's and that of a filter that reads
  nothing (prior and process noise alone, which for a random walk keeps
  growing); and
- that sigma does not follow the prior: widening the prior 10x moves it by
  less than ``sqrt(10)`` (the geometric midpoint between "not at all", for
  an observable direction, and "10x", for one whose only information is
  its prior).

The ``dynamic`` view at the state the filter is judged at (the end of the
run) says what is judged: a state it calls observable is judged itself; for
a state it calls confounded or unseen, the claim is a hidden direction
through the state (its projection onto the view's hidden subspace, in
prior-scaled units), judged along that direction (a state's own sigma can
look learnt merely because the hidden direction barely moves it).  The
prediction is the bound's, by the number: learnt or not along what is
judged; the evidence is a standard EKF learning the same and staying
consistent with it.

No threshold is tuned to a layout: both criteria compare the filter with
itself.  The judged runs are the *ideal* EKF (Jacobians at the true state,
with each step's process noise held in the body frame so that the
linearisation keeps the symmetries of the nonlinear system: see
:func:`observa.filter.ekf.ideal_transition`);
a standard EKF, linearised at its own estimates, runs too, and the states it
grows confident about without being observable are reported as its false
confidence (the classic EKF inconsistency), not counted as disagreement;
in a state the bound learns, a standard EKF more confident than the bound
allows has still learnt it when its estimate is within 3 of the bound's σ
of the truth (reported as overconfident), and has not when it is farther
(ten σ off, its own or the bound's, it lost lock).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from observa.filter.ekf import prior_only_covariance, ready, run_filter
from observa.errors import InputError
from observa.layout import Layout
from observa.filter.stochastic import prior_sigma, process_model
from observa.sensors import REGISTRY
from observa.vocabulary import MOTIONS
from observa.analysis.linalg import orthonormal
from observa.model.physical import PhysicalModel
from observa.filter.simulate import Motion, check_noise, check_size, record
from observa.analysis.views import VIEWS

WIDEN = 10.0
SHRINK = 0.3
#: The standard EKF may sit above the bound (it wastes information) but not
#: more than this far below it (it would be inconsistent).
BAND = 3.0
#: A bound within this factor of the learnt line is borderline: the filter
#: may fall on either side of the line without disagreeing.
NEAR = 1.5
#: A standard EKF whose final error in a state the bound learns is beyond this
#: many of its own σ has lost lock.
LOST = 10.0
#: ... and is run again from a start this many times nearer the truth.
RESTART = 10.0
#: A standard EKF whose final error in any state is this many times the σ of a filter
#: that reads nothing (prior and process noise alone, which bounds any sane error) has
#: run away: diverged, though its numbers stay finite.
RUNAWAY = 100.0
#: The runs whose stopping leaves nothing to check: the bound's (the prediction) and the
#: standard EKF's from the default prior (the evidence; its 10x wider prior may throw it off
#: its linear regime, and that run's judgement then reads no learning).
NEEDED_RUNS = ("bound", "bound, wide prior", "standard EKF")
#: A standard EKF more than 3x below the bound is credited with a state it ends on target in
#: only while its σ is within this factor of the bound's: far below, one run cannot tell an
#: overconfident filter from a bound that is too large.
CREDIT = 10.0


def stopped(diverged: dict, ran_away) -> dict:
    """``{run: time}`` of the runs the check needs (:data:`NEEDED_RUNS`) that
    stopped: ``diverged`` but for those that went on while their estimate ran
    away."""
    return {name: t for name, t in diverged.items() if name in NEEDED_RUNS and name not in ran_away}


def far_off(error: float, own_sigma: float, bound_sigma: float) -> bool:
    """An estimate more than ten σ off the truth, the larger of the filter's
    own and the bound's: no filter that learnt the state ends there."""
    return bool(abs(error) > LOST * max(own_sigma, bound_sigma))


def lost_lock(c) -> bool:
    """The standard EKF, in a state the bound learns, ends :func:`far_off`:
    sure of an estimate far from the truth, it left the start's basin (not an
    observability fact)."""
    return bool(c.expected and far_off(c.standard_error, c.standard_sigma, c.sigma))

@dataclass(frozen=True)
class Judged:
    """Sigmas along one direction: the filter's, with a 10x prior, the
    prior's own, and an uninformed filter's (prior and process noise only)."""

    sigma: float
    sigma_wide: float
    prior: float
    uninformed: float

    @property
    def learnt(self) -> bool:
        """Well below both the prior and the uninformed filter, and not
        following a wider prior."""
        # an exact reading (noise 0) gives sigma 0 in both runs: rounding, not a prior it follows
        floor = 1e-12 * self.prior
        return bool(self.sigma <= SHRINK * min(self.prior, self.uninformed)
                    and self.sigma_wide <= np.sqrt(WIDEN) * self.sigma + floor)  # fmt: skip


@dataclass(frozen=True)
class StateCheck:
    state: str
    predicted: str  # dynamic verdict
    emission: str | None  # the emission view's verdict, where the state is one of its states
    converged: bool
    agrees: bool
    initial_error: float
    final_error: float
    sigma: float
    sigma_wide: float
    prior: float
    sigma_uninformed: float  # a filter that reads nothing
    standard_converged: bool  # the standard EKF (linearised at its estimates) learnt along the same direction
    judged: "Judged"  # what the judgement read: the state's own sigmas, or those along `hidden`
    hidden: dict | None = None  # for a state not observable: the hidden direction judged, {state: coefficient}
    tier: str = ""  # the dynamic view's tier: any_motion, smooth_motion or never
    standard: "Judged | None" = None  # the standard EKF's sigmas along the same direction
    standard_error: float = float("nan")  # the standard EKF's own final error in this state
    standard_sigma: float = float("nan")  # and its own final σ of it

    @property
    def expected(self) -> bool:
        """The bound says it is learnt within the run: the Cramér–Rao σ (the
        filter linearised about the truth) falls well below its prior and
        does not follow a wider one."""
        return self.judged.learnt

    @property
    def consistent(self) -> bool:
        """The standard EKF's σ is not far below the bound: a filter more
        confident than the bound allows is fooling itself."""
        return self.standard is None or self.standard.sigma >= self.judged.sigma / BAND

    @property
    def attains(self) -> bool:
        """The standard EKF's σ sits within a factor 3 of the bound, either way."""
        return self.standard is not None and self.judged.sigma / BAND <= self.standard.sigma <= self.judged.sigma * BAND

    @property
    def falsely_confident(self) -> bool:
        """The standard EKF settles on it although the bound says no estimator
        learns it in this run (never a state ``[motion]`` holds)."""
        return self.standard_converged and not self.expected and self.predicted != "fixed"

    @property
    def slow(self) -> bool:
        """Observable whatever the motion, but not learnt within this run."""
        return self.tier == "any_motion" and not self.expected

    @property
    def within_3_sigma(self) -> bool:
        return abs(self.final_error) <= 3 * self.sigma

    @property
    def overconfident_learnt(self) -> bool:
        """The bound learns it and the standard EKF claims more than the bound
        allows (σ 3-10× below it) while its estimate is where the bound says one
        can be: learnt, with a σ that is too small."""
        return self.expected and self.converged and not self.consistent


@dataclass(frozen=True)
class VerifyReport:
    layout: str
    motion: str
    duration: float
    rate: float
    seed: int
    checks: tuple
    times: np.ndarray
    errors: np.ndarray  # (T, n), the default-prior run
    sigmas: np.ndarray
    view: str = "dynamic"
    #: ``{run: time (s)}`` of every filter run that could not go on (a
    #: numerical reason: ``reasons``) or whose estimate ran away (``ran_away``);
    #: when one of :data:`NEEDED_RUNS` stopped, nothing was checked
    #: (:attr:`checked`) and no state agrees.
    diverged: dict = field(default_factory=dict)
    reasons: dict = field(default_factory=dict)  # {run: why it ended, in words}
    #: The standard EKF's runs (of ``diverged``) that went on to the end, finite, while their
    #: estimate ran away: judged on like any, a state the bound learns then far off.
    ran_away: tuple = ()
    #: The states in which the standard EKF lost lock from the drawn start
    #: (:func:`lost_lock`); when any did, its runs are those from a start ten
    #: times nearer the truth (``restarted``), and ``lost_lock_again`` names
    #: those in which it lost lock from there too.
    lost_lock: tuple = ()
    lost_lock_again: tuple = ()
    #: The false confidence of the runs from the drawn start, kept when they were
    #: run again: a nearer start must not hide what the first one showed.
    drawn_false_confidence: tuple = ()

    @property
    def restarted(self) -> bool:
        return bool(self.lost_lock)

    @property
    def checked(self) -> bool:
        """The bound's runs and the standard EKF's from the default prior went
        to the end, so each state was judged (an estimate that ran away, its
        numbers finite, is judged on: far off what the bound learns)."""
        return not stopped(self.diverged, self.ran_away)

    @property
    def stopped_at(self) -> float | None:
        """When the first of the runs the check needs stopped (None: none did)."""
        return min(stopped(self.diverged, self.ran_away).values(), default=None)

    @property
    def agreement(self) -> float:
        return sum(c.agrees for c in self.checks) / len(self.checks)

    @property
    def passed(self) -> bool:
        return all(c.agrees for c in self.checks)

    @property
    def overconfident_learnt(self) -> tuple:
        """States the bound learns, which the standard EKF learnt too, but with a
        σ 3-10× below the bound (:attr:`StateCheck.overconfident_learnt`)."""
        return tuple(c.state for c in self.checks if c.overconfident_learnt)

    @property
    def false_confidence(self) -> tuple:
        """States the standard EKF settles on although the bound says no
        estimator learns them in this run (a state the bound learns is
        never one, whatever the view's verdict; nor one the ``[motion]``
        envelope holds)."""
        mine = {c.state for c in self.checks if c.falsely_confident}
        return tuple(c.state for c in self.checks if c.state in mine or c.state in self.drawn_false_confidence)


def verify(layout: Layout, motion: str = "excite", duration: float = 60.0, rate: float = 100.0,
           seed: int = 0) -> VerifyReport:  # fmt: skip
    """Simulate, filter twice, and compare with the dynamic verdicts."""
    if motion not in MOTIONS:
        raise InputError(f"motion {motion!r}: one of {', '.join(MOTIONS)}")
    resting = [s.type for s in layout.sensors if REGISTRY[s.type].needs_rest]
    if motion != "still" and resting:
        raise InputError(f"a {resting[0]} sensor asserts w = 0: verify it with the still motion")
    if duration <= 0 or rate <= 0 or duration * rate < 10:
        raise InputError("duration times rate must give at least 10 samples")
    from observa.filter.schedule import check_windows, samples

    layout = layout.at_rate(rate) if rate != layout.rate else layout
    model = PhysicalModel.of(layout)
    check_windows(layout, duration)
    check_size(len(model.states), duration, rate, samples(layout, duration, rate))
    check_noise(layout)
    ready(model, "measure")  # one notice on a cold cache: the filter's and the dynamic view's kernels
    rec = record(layout, Motion.named(motion, seed), duration, rate, seed)
    # the verdicts, and the hidden directions, at the state the filter is judged at
    predicted, hidden = VIEWS["dynamic"].analyze(layout, x=rec.truth[-1], compare=True)
    sigma0 = prior_sigma(model)
    rng = np.random.default_rng(seed + 7)
    unit = rng.normal(0.0, 1.0, len(sigma0))
    x0 = rec.truth[0] + unit * sigma0  # one start; only the stated prior widens
    P0 = np.diag(sigma0**2)

    process = process_model(layout)

    def run(scale: float, ideal: bool):
        return run_filter(model, rec.times, rec.readings, rec.noise, rec.truth, x0, P0 * scale**2, process,
                          ideal=ideal)

    narrow, wide = run(1.0, True), run(WIDEN, True)
    free = prior_only_covariance(model, rec.times, rec.truth, P0, process)
    basis = orthonormal((hidden.directions / sigma0).T) if len(hidden.directions) else np.zeros((len(sigma0), 0))

    def along(d, runs=(narrow, wide)) -> Judged:
        """Sigmas along ``d`` (infinite after a run diverged)."""
        with np.errstate(invalid="ignore"):
            values = (float(np.sqrt(d @ C @ d)) for C in (runs[0].covariance, runs[1].covariance, P0, free))
            return Judged(*(v if np.isfinite(v) else np.inf for v in values))

    def judge(standard, standard_wide):
        """The checks, with the standard EKF's pair of runs as the evidence."""
        runs = {"bound": narrow, "bound, wide prior": wide, "standard EKF": standard,
                "standard EKF, wide prior": standard_wide}  # fmt: skip
        diverged = {name: r.diverged_at for name, r in runs.items() if r.diverged_at is not None}
        reasons = {name: r.reason for name, r in runs.items() if r.diverged_at is not None}
        ran_away = []
        for name in ("standard EKF", "standard EKF, wide prior"):  # finite, but nowhere near the truth
            off = np.abs(runs[name].errors[-1]) / np.sqrt(np.diag(free))
            if name not in diverged and off.max(initial=0.0) > RUNAWAY:
                ran_away.append(name)
                diverged[name] = float(runs[name].times[-1])
                reasons[name] = (f"its estimate ran away: {model.states[int(off.argmax())]} {off.max():.2g}x the σ "
                                 "of a filter that reads nothing")  # fmt: skip
        # The bound's runs are the prediction, the standard EKF's the evidence: one that stopped
        # leaves nothing to check (but the wide prior's, which may throw the EKF off its linear
        # regime: its judgement reads no learning).  A run that ran away went on to the end,
        # finite: judged on, its estimate far off what the bound learns.
        fatal = bool(stopped(diverged, ran_away))
        checks = []
        for j, s in enumerate(model.states):
            verdict = predicted.verdict(s)
            e = np.eye(len(sigma0))[j]
            direction = None
            d = e
            if verdict in ("observable", "fixed"):  # a state [motion] holds is known: judge it itself
                judged = along(e)
            else:  # the view's claim is a hidden direction through this state: test that direction
                d = sigma0 * (basis @ (basis.T @ (e / sigma0)))
                if abs(d[j]) <= 1e-9 * np.abs(d).max(initial=0.0):
                    d = e  # the verdict's tolerance and the basis disagree: judge the state itself
                d = d / d[j]
                direction = {model.states[i]: float(c) for i, c in enumerate(d) if abs(c) > 1e-9}
                judged = along(d)
            em = predicted.emission.get(s)
            std = along(d, (standard, standard_wide))  # the same judgement of the standard EKF
            tier = predicted.tier.get(s, "")
            # The prediction is the bound's, by the number (whatever the tier); the evidence is
            # the standard EKF, linearised at its own estimates, learning it and staying consistent
            # with the bound.  A never state the bound learns is learnt from the motion model (the
            # random walks' intensities make the other motion's inputs unlikely), not from the readings.
            # Ending far off a state the bound learns, it has not learnt it, whatever its σ (a lock
            # lost, from the nearer start too, or an estimate that ran away).  More confident than
            # the bound allows (but within CREDIT of it), it has still learnt the state when its
            # estimate is where the bound says one can be (within 3 of the bound's σ of the truth):
            # its σ is then wrong (reported: `overconfident_learnt`), not the verdict.
            error, bound_sigma = float(standard.errors[-1, j]), float(narrow.sigmas[-1, j])
            far = judged.learnt and far_off(error, float(standard.sigmas[-1, j]), bound_sigma)
            on_target = (judged.learnt and abs(error) <= 3 * bound_sigma
                         and std.sigma >= judged.sigma / CREDIT)  # fmt: skip
            converged = std.learnt and (std.sigma >= judged.sigma / BAND or on_target) and not far
            line = SHRINK * min(judged.prior, judged.uninformed)
            borderline = line / NEAR <= judged.sigma <= line * NEAR  # the bound sits at the line: either is fair
            attains = judged.sigma / BAND <= std.sigma <= judged.sigma * BAND and not far  # in the bound's band
            agrees = (converged == judged.learnt or borderline or attains) and not fatal
            checks.append(StateCheck(s, verdict, em, converged, agrees,
                                     float(narrow.errors[0, j]), float(narrow.errors[-1, j]),
                                     float(narrow.sigmas[-1, j]), float(wide.sigmas[-1, j]), float(sigma0[j]),
                                     float(np.sqrt(free[j, j])), std.learnt, judged, direction, tier, std,
                                     float(standard.errors[-1, j]), float(standard.sigmas[-1, j])))  # fmt: skip
        return checks, diverged, reasons, tuple(ran_away)

    checks, diverged, reasons, ran_away = judge(run(1.0, False), run(WIDEN, False))
    lost = tuple(c.state for c in checks if lost_lock(c))
    again, drawn = (), ()
    if lost:
        # An EKF linearised at its estimates can leave the basin it started in (a nonlinear
        # reading, a 20° attitude error) and end far off, sure of itself.  verify treats that
        # as the start's doing and runs it again from a start drawn ten times nearer the truth,
        # same prior: a harness's restart (it knows the truth), not what a deployed filter can
        # do.  The first runs' false confidence is kept, and a lock lost again is a disagreement.
        drawn = tuple(c.state for c in checks if c.falsely_confident)
        near = rec.truth[0] + unit * sigma0 / RESTART

        def run_near(scale: float):
            return run_filter(model, rec.times, rec.readings, rec.noise, rec.truth, near, P0 * scale**2, process,
                              ideal=False)  # fmt: skip

        checks, diverged, reasons, ran_away = judge(run_near(1.0), run_near(WIDEN))
        again = tuple(c.state for c in checks if lost_lock(c))
    return VerifyReport(layout.name or layout.source, motion, duration, rate, seed, tuple(checks),
                        narrow.times, narrow.errors, narrow.sigmas, diverged=diverged, reasons=reasons,
                        ran_away=ran_away,
                        lost_lock=lost, lost_lock_again=again, drawn_false_confidence=drawn)  # fmt: skip
