"""The motion envelope, ``[motion]``: what the vehicle's motion is held to,
entered as exact constraints.

Each constraint is a reading of zero, of σ :data:`ENVELOPE_SIGMA`, on one
feature state: the same rows in every view (a unit row on the feature in
the emission view; through the feature map, its Jacobian in the physical
views), in the bound and in the filter, and the simulator moves the body
within the envelope (:mod:`observa.filter.envelope`) and reads the same
quantities off its trajectory.  This is how robot_localization's
``two_d_mode`` holds its 3-D states, with a zero measurement of variance
1e-6 in every update (``forceTwoD``).

- ``planar``: the body stays level on the plane z = 0: the height ``p_z``,
  the body's vertical velocity and acceleration (``u_z``, ``a_z``: the
  world's, when level), the tilt (``R31 = -sin pitch``, ``R32 = cos pitch
  sin roll``), the rates and angular accelerations about x and y.
- ``nonholonomic``: it moves along its own x axis only (a wheeled robot
  that neither slips sideways nor leaves the ground): ``u_y = u_z = 0``.

The states the envelope holds are *fixed*, not learnt from a sensor: the
views report them apart (:func:`fixed_states`).
"""

from __future__ import annotations

#: σ of each constraint's zero reading, SI: robot_localization's two_d_mode variance, 1e-6.
ENVELOPE_SIGMA = 1e-3
PLANAR = ("p_z", "u_z", "a_z", "R31", "R32", "w_x", "w_y", "alpha_x", "alpha_y")
NONHOLONOMIC = ("u_y", "u_z")
#: The physical states ``planar`` holds at zero.
PLANAR_STATES = ("p_z", "v_z", "a_z", "roll", "pitch", "w_x", "w_y", "alpha_x", "alpha_y")
#: Emission groups the constraints are on.
GROUPS_OF = {"p_z": "p_z", "u_z": "u", "u_y": "u", "a_z": "a", "R31": "R", "R32": "R", "w_x": "w", "w_y": "w",
             "alpha_x": "alpha", "alpha_y": "alpha"}  # fmt: skip


def constraints(envelope) -> tuple:
    """The feature states held at zero, in a fixed order (each once)."""
    out = list(PLANAR) if envelope.planar else []
    if envelope.nonholonomic:
        out += [f for f in NONHOLONOMIC if f not in out]
    return tuple(out)


def measurement_name(feature: str) -> str:
    """The name of a constraint's reading (``motion.p_z``)."""
    return f"motion.{feature}"


def brings(envelope) -> set:
    """The emission groups the envelope's rows are on."""
    return {GROUPS_OF[f] for f in constraints(envelope)}


def fixed_states(envelope, states: tuple) -> tuple:
    """Those of ``states`` (a view's) the envelope holds at zero: fixed, not learnt.

    >>> from observa.layout.values import Envelope
    >>> fixed_states(Envelope(planar=True), ("p_x", "p_z", "roll", "yaw", "R31"))
    ('p_z', 'roll', 'R31')
    """
    if not envelope.planar:
        return ()
    held = set(PLANAR) | set(PLANAR_STATES)
    return tuple(s for s in states if s in held)
