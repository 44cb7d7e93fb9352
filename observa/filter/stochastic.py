"""The filter's stochastic model, read from the layout: the prior at the
start, the process noise of the motion model and of each bias, and the
sensors' correlated errors.  ``verify``, the bound over time (``observa
sigma``), ``check --duration``, ``suggest --duration`` and the benchmarks
read the same numbers.
"""

from __future__ import annotations

import numpy as np

from observa.model.symbols import bias_owner
from observa.sensors import REGISTRY, measurement_order

#: Prior standard deviations by state family (SI; angles in radians).
PRIOR = {"p": 1.0, "v": 0.5, "a": 3.0, "angle": np.radians(20.0), "w": 0.5, "alpha": 1.0,
         "bias": 0.05}  # fmt: skip
#: Random-walk intensities (per second) of the driven states (``a``, ``alpha``:
#: their white jerk), and a small model-error floor on the kinematic states
#: (SI² per second; it keeps the process noise positive definite).
PROCESS = {"a": 4.0, "alpha": 4.0, "floor": 1e-8}


def prior_sigma(model) -> np.ndarray:
    """The prior σ of every state of ``model`` (SI, angles in radians): the
    layout's ``[prior]`` where it gives one, else a bias's sensor's
    ``bias_sigma`` or its kind's prior, else :data:`PRIOR`."""
    out = []
    sensors = {s.name: s for s in model.layout.sensors}
    given = dict(model.layout.prior)
    for s in model.states:
        if s in given:
            out.append(np.radians(given[s]) if s in ("roll", "pitch", "yaw") else float(given[s]))
        elif s.startswith("b_"):
            sensor = bias_owner(s, sensors)
            out.append(sensor.option("bias_sigma", REGISTRY[sensor.type].bias_prior) if sensor else PRIOR["bias"])
        elif s in ("roll", "pitch", "yaw"):
            out.append(PRIOR["angle"])
        else:
            out.append(PRIOR[s.split("_")[0]])
    return np.array(out)


def process_model(layout) -> dict:
    """The intensities of the motion model's random walks, from ``[model]``:
    ``a`` and ``alpha`` (the square of their random walks per √s), and the floor."""
    return {**PROCESS, "a": layout.a_random_walk**2, "alpha": layout.alpha_random_walk**2}


def bias_intensities(model) -> np.ndarray:
    """Each bias state's random-walk intensity in its own unit² per second:
    its sensor's ``bias_random_walk`` squared, or its kind's ``bias_drift``
    squared (rad/s, m/s², T or m per √s: a magnetometer's hard iron in tesla
    drifts by nanotesla, not by the 140 µT/√s one SI figure for every bias
    gave it)."""
    sensors = {s.name: s for s in model.layout.sensors}
    out = []
    for b in model.biases:
        sensor = bias_owner(b, sensors)
        walk = sensor.option("bias_random_walk", REGISTRY[sensor.type].bias_drift) if sensor is not None else 0.0
        out.append(float(walk) ** 2)
    return np.array(out, dtype=float)


def correlated_errors(model) -> np.ndarray:
    """``(k, 3)``: ``[reading row, correlation time (s), variance]`` of each
    reading whose error is a first-order Gauss-Markov process (its sensor's
    ``correlation_time``), in the order of ``model.measurements``; the
    variance is the reading's σ².  Such a reading has no white noise of its
    own: the filters carry its error as a state."""
    from observa.model.envelope import constraints

    rows, noise, k = [], model.noise, 0
    order = measurement_order(model.layout)  # the order of model.measurements
    linear = sum(REGISTRY[s.type].linear for s in order)
    for index, s in enumerate(order):
        if index == linear:  # the [motion] envelope's rows follow the emission block's sensors
            k += len(constraints(model.layout.envelope))
        tau = s.option("correlation_time")
        for _ in s.axes:
            if tau is not None:
                rows.append((float(k), float(tau), float(noise[k]) ** 2))
            k += 1
    return np.array(rows, dtype=float).reshape(-1, 3) if rows else np.zeros((0, 3))

