"""What a sensor kind declares: everything the rest of observa reads from it.

The layout reader checks a sensor table against :attr:`SensorKind.keys`;
the emission builder places the block its ``derive`` gives; the physical
model adds the rows of a kind whose reading is not linear in the feature
states through its ``reading``; the simulator calls its ``simulate``; the
filter takes its bias prior; degeneracy asks its ``geometry``.  No other
module compares a sensor's type with a name.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from observa.sensors.keys import AXES, POSITION, ROTATION, Key

#: A bias's drift per √s, in its reading's unit, unless its kind says: the
#: intensity every bias had when one SI figure served all (2·10⁻⁸ unit²/s,
#: 10⁻⁸ of drift and as much of numerical floor), kept for the kinds whose
#: units it suits (rad/s, m/s², m).
BIAS_DRIFT = 2e-8**0.5
#: What of the motion a reading may depend on (:attr:`SensorKind.motion`).
MOTIONS = ("point", "pose", "velocity", "acceleration", "rate", "attitude")
#: Layout keys every kind accepts.
COMMON_KEYS = ("type", "name", "noise", "noise_density", "rate", "available", "correlation_time")


@dataclass(frozen=True)
class RosInput:
    """How robot_localization takes a kind's readings (``observa ros``).

    ``family``: the input its driver publishes (``imu``, ``odom``, ``pose``,
    ``twist``); ``variables``: ``((reading row, variable), ...)``, the
    robot_localization variable each row is, in the message's frame;
    ``role``: what of a node's inputs the kind stands for when a parameter
    file is read (``pose``, ``position``, ``attitude``, ``rates``,
    ``twist``, ``acceleration``; one kind per role, "" for none);
    ``options``: the layout keys it is then read with; ``relative``: its
    ``bias`` is robot_localization's ``_relative`` (an unknown offset)."""

    family: str
    variables: tuple
    role: str = ""
    options: tuple = ()
    relative: bool = False

    def row_of(self) -> dict:
        """``{variable: reading row}``."""
        return {v: row for row, v in self.variables}


@dataclass(frozen=True)
class SensorKind:
    """One sensor type.

    Attributes
    ----------
    name : str
        The layout's ``type``.
    measures : str
        One line for ``observa sensors``.
    keys : tuple of Key
        Layout keys beyond ``type``, ``name`` and ``noise``
        (:mod:`observa.sensors.keys`); with :data:`~observa.sensors.keys.POSITION`
        the sensor's point enters its model, with
        :data:`~observa.sensors.keys.AXES` a layout may keep a subset of rows.
    brings : tuple of str
        Emission state groups it brings (:data:`observa.model.symbols.GROUPS`).
    derive : Callable[[str, bool], Derivation] or None
        The emission block, derived ``(centripetal, bias) -> Derivation`` in
        the polynomial ring (:mod:`observa.sensors.base`).  ``None`` for a
        kind whose reading is not linear in the feature states: the emission
        view names such a sensor and leaves it out.
    reading : Callable[[Sensor, Layout, ndarray], ndarray] or None
        For a kind without ``derive``: ``h`` ``(rows,)`` at the 18 kinematic
        states of :data:`observa.model.physical.KINEMATIC`, written once
        with numpy so that it also takes complex numbers: its Jacobian is
        then exact to rounding by complex steps
        (:func:`observa.model.physical.reading_and_jacobian`).
    jacobian : Callable[[Sensor, Layout, ndarray], ndarray] or None
        ``dh/dx`` ``(rows, 18)``, when the kind gives it in closed form.
    unit : str
        The unit of its reading (and of its biases), SI.
    rows : tuple of str
        Axis labels of its readings (``("",)`` for a scalar).
    rows_for : Callable[[dict], tuple] or None
        For a kind whose number of readings depends on its keys (a camera's
        two per landmark): a sensor's row labels from its options; ``rows``
        is then their pattern.  ``reading`` and ``simulate`` give them all.
    simulate : Callable[[Sensor, Trajectory], ndarray]
        Its full reading ``(T, rows)`` computed from a simulated trajectory
        (:class:`observa.filter.simulate.Trajectory`: finite differences of
        point positions and attitudes), never from the model: the
        independent side of every cross-check.
    noise : float
        Default standard deviation when the layout gives none.
    row_noise : Callable[[Sensor], list] or None
        For a kind whose readings differ in noise (a GNSS fix: horizontal
        and vertical): the σ of each of a sensor's kept rows.  Read through
        :meth:`noise_of`.
    bias_spread : float
        Standard deviation of the constant biases the simulator draws.
    bias_prior : float
        The filter's prior standard deviation of those biases.
    bias_drift : float
        How fast such a bias drifts when the layout gives no
        ``bias_random_walk``: the σ of its random walk per √s, in the
        reading's unit (:data:`BIAS_DRIFT` unless the kind says).
    geometry : Callable[[list of Sensor], list of str] or None
        Named placements of this kind that lose information (beyond the
        shared point, line, plane and parallel-axes checks), as sentences.
    needs_rest : bool
        Its reading is only true at rest (a calibration pseudo-sensor).
    estimate : bool
        Its reading is another estimator's output (an AHRS's attitude, a
        SLAM pose), not a part's: placement never proposes it.
    kalibr : str
        The prefix of a Kalibr ``imu.yaml``'s keys for this kind
        (``accelerometer``: ``accelerometer_noise_density``, ...): a
        layout's ``noise_from`` fills its sensors' noise from them.
    ros : RosInput or None
        The robot_localization input its driver publishes; ``ros_absent``,
        when it has none, says why (robot_localization fuses states, not a
        range to a beacon).
    expand : Callable[[Sensor], tuple of Sensor] or None
        A sensor of this kind that stands for several (a Janus DVL's beams,
        each a single-axis reading): the layout reader puts these in its place.
    count_note : Callable[[int], str | None] or None
        What ``count`` sensors of this kind leave that a rank does not count
        (a global ambiguity), said where a minimum count is shown.
    motion : str
        What of the motion its reading depends on, for the symmetries that
        hide what no motion reveals (:mod:`observa.analysis.symmetries`):
        ``"point"`` where its point is, ``"pose"`` where its point is and
        which way it looks, ``"velocity"`` its point's velocity in its
        frame, ``"acceleration"`` its point's specific force, ``"rate"``
        the body rate, ``"attitude"`` the attitude through a world
        direction (a field).
    anchors : Callable[[Sensor], list] or None
        The world points its reading is tied to, ``[(words, (x, y, z))]``
        (a range's beacon, a camera's landmarks): the pivots of the turns
        that keep its readings.
    valid : Callable[[Sensor, Layout, ndarray], ndarray] or None
        Which of its readings exist at the kinematic states, one boolean
        per row of ``reading`` (a rangefinder's ray meets the floor within
        its reach, a landmark is inside the camera's view), for a kind
        whose ``h`` is defined beyond them: the ambiguity search keeps only
        states where every reading exists, and a standard EKF takes no
        reading its own estimate says does not exist (its ``h`` there is a
        formula's, not the sensor's).
    angles : tuple of str
        The row labels whose readings are angles in radians (a pose's roll,
        pitch, yaw): a reading and its prediction on either side of the
        half turn differ by a small angle, not by 2 pi, so every filter
        takes their difference wrapped into [-pi, pi).
    noun : tuple of str
        How a sentence names one and several (``("DVL", "DVLs")``); by
        default the name and the name with an ``s``.
    example : dict
        A small layout (the table a layout file holds) with sensors of this
        kind in the placements and options that matter (mounting rotations,
        kept axes, biases): the conformance suite
        (``tests/sensors/test_conformance.py``) runs every kind's example
        through the simulator, finite differences, the emission view, the
        JSON schema and an 80-column terminal.  Given without a ``frame``
        it is run in both body frames.
    """

    name: str
    measures: str
    unit: str = "1"
    keys: tuple = ()
    brings: tuple = ()
    derive: Callable | None = None
    reading: Callable | None = None
    jacobian: Callable | None = None
    rows: tuple = ("x", "y", "z")
    rows_for: Callable | None = None
    simulate: Callable | None = None
    noise: float = 0.01
    row_noise: Callable | None = None
    bias_spread: float = 0.01
    bias_prior: float = 0.05
    bias_drift: float = BIAS_DRIFT
    geometry: Callable | None = None
    needs_rest: bool = False
    estimate: bool = False
    ros: RosInput | None = None
    ros_absent: str = ""
    kalibr: str = ""
    count_note: Callable | None = None
    expand: Callable | None = None
    valid: Callable | None = None
    angles: tuple = ()
    noun: tuple = ()
    example: dict | None = field(default=None, compare=False, hash=False)
    motion: str = "point"
    anchors: Callable | None = None

    def __post_init__(self):
        if (self.derive is None) == (self.reading is None):
            raise ValueError(f"sensor kind {self.name!r}: give exactly one of derive (linear) and reading")
        if self.reading is not None and any(k.name == "bias" for k in self.keys):
            raise ValueError(f"sensor kind {self.name!r}: biases enter through an emission block (derive); a kind "
                             "with h(x) takes an offset per reading as a key stored as the bias")
        if self.derive is not None and (self.angles or self.valid is not None):
            raise ValueError(f"sensor kind {self.name!r}: angles and valid are for a kind that gives h(x) itself "
                             "(a polynomial reading is an angle nowhere and exists everywhere)")
        if self.motion not in MOTIONS:
            raise ValueError(f"sensor kind {self.name!r}: motion is one of {', '.join(MOTIONS)}")
        if not all(isinstance(k, Key) for k in self.keys):
            raise ValueError(f"sensor kind {self.name!r}: keys must be Key objects")

    def called(self, n: int) -> str:
        """What a sentence calls ``n`` sensors of this kind (without the number)."""
        one, many = self.noun or (self.name, self.name + "s")
        return one if n == 1 else many

    @property
    def linear(self) -> bool:
        """Linear in the emission view's feature states (it has an emission block)."""
        return self.derive is not None

    @property
    def position_required(self) -> bool:
        return POSITION in self.keys

    @property
    def selectable_axes(self) -> bool:
        """A layout may keep a subset of its rows (``axes``: x, y, z, or the kind's own labels)."""
        return any(k.name == AXES.name and k.form == AXES.form for k in self.keys)

    @property
    def mounted(self) -> bool:
        """Its axes turn with a mounting ``rotation`` (a GNSS's are the world's)."""
        return ROTATION in self.keys

    def row_labels(self, options: dict) -> tuple:
        """The row labels of one sensor of this kind with these options."""
        return self.rows if self.rows_for is None else tuple(self.rows_for(options))

    def columns(self, sensor) -> list:
        """Where ``sensor``'s readings sit among the kind's full reading
        (``reading`` and ``simulate`` give every row; ``axes`` may keep some)."""
        if self.selectable_axes:
            return [self.rows.index(a) for a in sensor.axes]
        return list(range(len(sensor.axes)))

    def noise_of(self, sensor) -> list:
        """The standard deviation of each of ``sensor``'s readings (its axes' order)."""
        if self.row_noise is not None:
            return [float(v) for v in self.row_noise(sensor)]
        return [sensor.noise_sd] * len(sensor.axes)

    @property
    def key_names(self) -> tuple:
        return tuple(k.name for k in self.keys)

    @property
    def allowed_keys(self) -> tuple:
        return COMMON_KEYS + self.key_names
