"""The filter's stochastic model, read from the layout: the prior at the
start and the process noise of the motion model.  ``verify``, the bound
over time (``observa sigma``) and the benchmarks read the same numbers.
"""

from __future__ import annotations

import numpy as np

from observa.model.symbols import bias_owner
from observa.sensors import REGISTRY

#: Prior standard deviations by state family (SI; angles in radians).
PRIOR = {"p": 1.0, "v": 0.5, "a": 3.0, "angle": np.radians(20.0), "w": 0.5, "alpha": 1.0,
         "bias": 0.05}  # fmt: skip
#: Process noise below what a layout sets: biases hold still but for a
#: numerical floor on every state (keeps the covariance positive definite).
BIAS_FLOOR = 1e-8


def prior_sigma(model) -> np.ndarray:
    """The prior σ of every state of ``model`` (a bias: its sensor's
    ``bias_sigma``, or its kind's prior)."""
    out = []
    sensors = {s.name: s for s in model.layout.sensors}
    for s in model.states:
        if s.startswith("b_"):
            sensor = bias_owner(s, sensors)
            out.append(sensor.option("bias_sigma", REGISTRY[sensor.type].bias_prior) if sensor else PRIOR["bias"])
        elif s in ("roll", "pitch", "yaw"):
            out.append(PRIOR["angle"])
        else:
            out.append(PRIOR[s.split("_")[0]])
    return np.array(out)


def process_model(layout) -> dict:
    """The intensities of the motion model's random walks, from ``[model]``:
    ``a`` and ``alpha`` (the square of their random walks per √s)."""
    from observa.filter.ekf import PROCESS

    return {**PROCESS, "a": layout.a_random_walk**2, "alpha": layout.alpha_random_walk**2}
