"""When each sensor reads: its own ``rate`` (else the layout's ``[model]
rate``) inside its ``available`` windows, on one time grid for a run.

The grid holds every step of the run's rate (the filter's prediction
steps; ``--rate``, default the ``[model]`` rate) and every reading time
of every sensor, so that a reading is taken when it happens: a 1 Hz GNSS
beside a 100 Hz IMU reads at every hundredth step, a 30 Hz camera between
steps.  ``mask[k, i]`` says whether reading ``i`` is taken at ``times[k]``;
the simulator leaves the others NaN, and every filter run skips a NaN
reading (:mod:`observa.filter.loop`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from observa.errors import InputError
from observa.sensors import measurement_order

#: Times closer than this (s) are one sample: sensors' clocks meet on the grid.
TICK = 1e-9


def sensor_rate(sensor, layout) -> float:
    """How often ``sensor`` reads (Hz): its ``rate``, else the layout's."""
    return float(sensor.option("rate") or layout.rate)


@dataclass(frozen=True)
class Schedule:
    """``times`` ``(T,)`` of a run and ``mask`` ``(T, m)``: which reading (in
    the order of the physical model's measurements) is taken when."""

    times: np.ndarray
    mask: np.ndarray

    @property
    def every_step(self) -> bool:
        """Every reading at every step (the simple case: nothing to mask)."""
        return bool(self.mask.all())


def check_windows(layout, duration: float) -> None:
    """Each ``available`` window within ``[0, duration]``, or an
    :class:`~observa.errors.InputError` naming the sensor and the key
    (every such problem at once)."""
    problems = []
    for s in layout.sensors:
        for i, (t0, t1) in enumerate(s.option("available") or ()):
            if t1 > duration * (1 + 1e-12):
                problems.append(f"{layout.source}: sensor {s.name}: available[{i}] = [{t0:g}, {t1:g}] ends after "
                                f"the run's {duration:g} s (give a longer duration, or end the window by then)")
    if problems:
        raise InputError("\n".join(problems))


def schedule(layout, duration: float, rate: float) -> Schedule:
    """The grid of a run of ``duration`` seconds at ``rate`` (Hz) and which
    readings each sample takes.  The steps are those the simulator always
    took (``arange(0, duration, 1/rate)``), each sensor's readings at
    ``k / its rate`` inside its windows."""
    from observa.model.envelope import constraints
    from observa.sensors import REGISTRY

    check_windows(layout, duration)
    base = np.arange(0.0, duration + 0.5 / rate, 1.0 / rate)
    order = measurement_order(layout)
    held = len(constraints(layout.envelope))  # the [motion] envelope's rows: at every step
    linear = sum(REGISTRY[s.type].linear for s in order)
    own = [_reading_times(s, layout, duration) for s in order]
    if all(t is None for t in own):  # every sensor at every step
        rows = sum(len(s.axes) for s in order) + held
        return Schedule(base, np.ones((len(base), rows), dtype=bool))
    keys = [np.round(base / TICK).astype(np.int64)]
    keys += [np.round(t / TICK).astype(np.int64) for t in own if t is not None]
    grid = np.unique(np.concatenate(keys))
    times = grid * TICK
    at = np.searchsorted(grid, keys[0])
    times[at] = base  # the steps keep their own values (the simulator's grid as it was)
    columns, j = [], 1
    every = np.isin(grid, keys[0])
    for index, (s, t) in enumerate(zip(order, own)):
        if index == linear:  # the envelope's rows follow the emission block's sensors, as in the model
            columns += [every] * held
        if t is None:
            taken = every
        else:
            taken = np.isin(grid, keys[j])
            j += 1
        columns += [taken] * len(s.axes)
    if linear == len(order):
        columns += [every] * held
    return Schedule(times, np.stack(columns, axis=1))


def _reading_times(sensor, layout, duration: float):
    """``sensor``'s reading times, or ``None`` when it reads at every step
    (no rate of its own, no windows)."""
    rate, windows = sensor.option("rate"), sensor.option("available")
    if rate is None and not windows:
        return None
    r = float(rate or layout.rate)
    t = np.arange(int(np.floor(duration * r * (1 + 1e-12))) + 1) / r
    if windows:
        inside = np.zeros(len(t), dtype=bool)
        for t0, t1 in windows:
            inside |= (t >= t0 - TICK) & (t <= t1 + TICK)
        t = t[inside]
    return t


def samples(layout, duration: float, rate: float) -> float:
    """How many samples a run's grid holds (:func:`schedule`), counted
    without building it where every sensor reads at every step."""
    n = duration * rate
    faster = [sensor_rate(s, layout) for s in layout.sensors if s.option("rate") and sensor_rate(s, layout) > rate]
    return n + sum(duration * r for r in faster)  # at most this many: coinciding times count once
