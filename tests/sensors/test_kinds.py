"""The emission blocks' physics that the conformance suite (test_conformance.py)
does not state: the page's diagonal centripetal model, a zero-rate assertion
read while turning, and the simulator's closed form.

The simulator (observa.filter.simulate) moves a rigid body along a smooth random
trajectory and differentiates positions numerically; it never calls a model.
The model's emission row times the feature vector at the same instant must
match the simulated reading to 1e-6 relative.
"""

from __future__ import annotations

import numpy as np
import pytest

from observa.model.emission import build_emission
from observa.filter.simulate import Motion, gravity_world

from helpers import layout

TIMES = (0.37, 1.9, 4.2)
G = 9.80665


def features(model, motion, t, biases=None):
    """Feature-state vector at time t, every entry from the simulator."""
    R = motion.attitude(t)
    w = motion.body_rate(t)
    values = {
        **dict(zip(("a_x", "a_y", "a_z"), motion.body_acceleration(t))),
        **dict(zip(("alpha_x", "alpha_y", "alpha_z"), motion.body_angular_acceleration(t))),
        **dict(zip(("w_x", "w_y", "w_z"), w)),
        **{f"R{i + 1}{j + 1}": R[i, j] for i in range(3) for j in range(3)},
        "p_z": motion.position(t)[2],
    }
    names = {"xx": (0, 0), "yy": (1, 1), "zz": (2, 2), "xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}
    values.update({f"w_{k}": w[i] * w[j] for k, (i, j) in names.items()})
    values.update(biases or {})
    return np.array([values[s] for s in model.states])


def check(sensor, simulated, frame="FLU", biases=None, centripetal="full", seed=1):
    lay = layout(sensor, frame=frame, model={"centripetal": centripetal})
    model = build_emission(lay)
    H = model.numeric()
    motion = Motion.random(seed)
    for t in TIMES:
        predicted = H @ features(model, motion, t, biases)
        actual = simulated(motion, t)
        scale = max(np.abs(actual).max(), 1e-12)
        assert np.abs(predicted - actual).max() <= 1e-6 * scale, (t, predicted, actual)


def test_diagonal_model_differs_by_exactly_the_cross_products():
    """The page's model is the physics minus the w_i*w_j (i != j) terms."""
    p = np.array([0.4, -0.3, 0.2])

    def simulated(motion, t):
        w = motion.body_rate(t)
        physics = motion.attitude(t).T @ (motion.point_acceleration(p, t) - gravity_world("FLU", G))
        # w x (w x p) = w (w.p) - p |w|^2; its i != j part is w_i * sum_{j != i} w_j p_j
        cross_part = np.array([w[i] * sum(w[j] * p[j] for j in range(3) if j != i) for i in range(3)])
        return physics - cross_part

    check({"type": "accelerometer", "position": list(p)}, simulated, centripetal="diagonal")


def test_diagonal_model_is_wrong_for_the_full_physics():
    """Guard against a simulator that cannot tell the two models apart."""
    p = np.array([0.4, -0.3, 0.2])

    def simulated(motion, t):
        return motion.attitude(t).T @ (motion.point_acceleration(p, t) - gravity_world("FLU", G))

    with pytest.raises(AssertionError):
        check({"type": "accelerometer", "position": list(p)}, simulated, centripetal="diagonal")


def test_zero_rate_reads_the_rates():
    check({"type": "zero_rate"}, lambda motion, t: motion.body_rate(t))


def test_simulator_closed_form_pure_rotation():
    """Constant yaw rate about z: the simulator's rate and centripetal term by hand."""
    rate = 0.5
    motion = Motion(
        amplitudes=np.zeros((6, 1)), frequencies=np.zeros((6, 1)), phases=np.zeros((6, 1)),
        offsets=np.zeros(6),
    )  # fmt: skip

    class Spin(Motion):
        def coordinates(self, t):
            return np.array([0, 0, 0, 0, 0, rate * t])

    spin = Spin(motion.amplitudes, motion.frequencies, motion.phases, motion.offsets)
    assert np.allclose(spin.body_rate(1.3), [0, 0, rate], atol=1e-10)
    # The seed page's example: a point at [sqrt 2, 0, 0] feels -w^2 r inward.
    acc_body = spin.attitude(1.3).T @ spin.point_acceleration([np.sqrt(2), 0, 0], 1.3)
    assert np.allclose(acc_body, [-(rate**2) * np.sqrt(2), 0, 0], atol=1e-9)
