"""The emission view: a layout's linear measurement matrix in the feature states.

Each sensor contributes the rows of its kind's derived block
(:mod:`observa.sensors`), evaluated at its parameters.  Three evaluations of
the same blocks serve three purposes:

- :meth:`EmissionModel.numeric`: floats at the layout's numbers (position
  symbols take seeded values), for the rank at these numbers and the
  verdicts;
- :meth:`EmissionModel.modular`: integers modulo a prime at random
  parameters, for the exact generic rank;
- :meth:`EmissionModel.symbolic`: a sympy Matrix, for display.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from functools import partial
from fractions import Fraction

import numpy as np

from observa.model.kinematics import quaternion_rotation_unnormalized, rotation_zyx
from observa.layout import Layout, Sensor
from observa.seeds import SEED
from observa.sensors import REGISTRY, Template, template
from observa.model.symbols import AXES, GROUP_ORDER, LOCAL_BIAS, bias_state, group_states

@dataclass(frozen=True)
class Block:
    """One sensor's rows: which template rows it keeps and where its columns go."""

    sensor: Sensor
    template: Template
    rows: tuple  # template row indices kept (the sensor's axes)
    columns: tuple  # global column of each template state, -1 when dropped


@dataclass(frozen=True)
class EmissionModel:
    """A layout's emission matrix, ready to evaluate.

    Attributes
    ----------
    layout : Layout
    centripetal : str
        ``full`` or ``diagonal``.
    states : tuple of str
        Column names in canonical order (SPEC section 3).
    measurements : tuple of str
        Row names, ``<sensor>.<axis>`` (``<sensor>`` for scalar sensors).
    blocks : tuple of Block
    left_out : tuple of str
        Sensors whose kind is not linear in the feature states
        (:attr:`observa.sensors.kind.SensorKind.linear`): this view has no
        row for them; the physical views do.
    """

    layout: Layout
    centripetal: str
    states: tuple
    measurements: tuple
    blocks: tuple
    left_out: tuple = ()
    #: Feature states the layout's ``[motion]`` envelope holds at zero: one
    #: zero reading each, after the sensors' rows (:mod:`observa.model.envelope`).
    envelope: tuple = ()

    @property
    def shape(self) -> tuple:
        return len(self.measurements), len(self.states)

    @property
    def noise(self) -> np.ndarray:
        """Standard deviation of each row's reading (the layout's, or the kind's default)."""
        from observa.model.envelope import ENVELOPE_SIGMA

        sensors = [sd for b in self.blocks for sd in REGISTRY[b.sensor.type].noise_of(b.sensor)]
        return np.array(sensors + [ENVELOPE_SIGMA] * len(self.envelope), dtype=float)

    @property
    def symbols(self) -> tuple:
        """Position symbols of the layout, sorted by name."""
        return tuple(sorted({n for b in self.blocks for n in b.sensor.symbols}))

    # -- evaluation ------------------------------------------------------------

    def _assemble(self, values_of, dtype) -> np.ndarray:
        """Evaluate every block with ``values_of(block) -> list`` and place it."""
        H = np.zeros(self.shape, dtype=dtype)
        groups: dict = {}
        row = 0
        for block in self.blocks:
            groups.setdefault(id(block.template), []).append((row, block))
            row += len(block.rows)
        for members in groups.values():
            tpl = members[0][1].template
            values = np.array([values_of(b) for _, b in members], dtype=dtype)
            values = values.reshape(len(members), len(tpl.params))
            blocks = tpl.evaluate(values)
            for (start, b), vals in zip(members, blocks):
                cols = np.array(b.columns)
                keep = cols >= 0
                rows = np.arange(start, start + len(b.rows))
                H[np.ix_(rows, cols[keep])] = vals[np.ix_(b.rows, np.flatnonzero(keep))]
        for k, feature in enumerate(self.envelope):  # a zero reading of the held feature
            H[row + k, self.states.index(feature)] = 1
        return H

    def numeric(self, symbol_values: dict | None = None) -> np.ndarray:
        """The matrix at the layout's numbers, as floats.

        Position symbols take ``symbol_values[name]`` or else
        :func:`observa.layout.symbol_value` (seeded, uniform in [-1, 1] m).
        """
        symbol_values = symbol_values or {}
        g = self.layout.gravity_sign * self.layout.gravity
        providers = {
            "position": lambda s: s.numeric_position(symbol_values),
            "rotation": lambda s: list(rotation_zyx(*s.rotation).ravel()),
            "gravity": lambda s: [0.0 if s.option("gravity_removed") else g],
            "field": lambda s: list(s.field),
        }
        values_of = partial(_parameter_values, providers=providers)
        return self._assemble(values_of, float)

    def modular(self, prime: int, rng: random.Random, position_of=None, rotation_of=None) -> np.ndarray:
        """The matrix modulo ``prime`` with every placement parameter random.

        Positions, mounting rotations and field directions are drawn
        uniformly (rotations as integer quaternions: a rotation times a
        nonzero scale, which leaves ranks alone).  Magnetometers that share a
        field in the layout (one Earth) share its draw.  Gravity keeps the
        layout's value, read as the exact rational its float is.  ``position_of`` and
        ``rotation_of`` (``sensor -> residues``) override the draws, to place
        sensors on a chosen set (a plane, a line, one point, one mounting).
        """
        g = _mod(Fraction(self.layout.gravity_sign * self.layout.gravity), prime)

        def draw(n: int) -> list:
            return [rng.randrange(1, prime) for _ in range(n)]

        def rotation(_) -> list:
            return [v % prime for row in quaternion_rotation_unnormalized(draw(4)) for v in row]

        fields: dict = {}

        def field(s) -> list:
            if s.field not in fields:
                fields[s.field] = draw(3)
            return fields[s.field]

        providers = {
            "position": position_of or (lambda s: draw(3)),
            "rotation": rotation_of or rotation,
            "gravity": lambda s: [0 if s.option("gravity_removed") else g],
            "field": field,
        }
        values_of = partial(_parameter_values, providers=providers)
        return (self._assemble(values_of, object) % prime).astype(np.int64)

    def random_numeric(self, seed: int = SEED) -> np.ndarray:
        """Floats with every placement parameter random (seeded): the verdicts
        the same sensor mix has in general position."""
        rng = np.random.default_rng(seed)
        g = self.layout.gravity_sign * self.layout.gravity

        def rotation(_) -> list:
            q = rng.normal(size=4)
            return list((np.array(quaternion_rotation_unnormalized(q)) / (q @ q)).ravel())

        fields: dict = {}

        def field(s) -> list:
            if s.field not in fields:
                v = rng.normal(size=3)
                fields[s.field] = list(v / np.linalg.norm(v) * np.linalg.norm(s.field))
            return fields[s.field]

        providers = {
            "position": lambda s: list(rng.uniform(-1, 1, 3)),
            "rotation": rotation,
            "gravity": lambda s: [0.0 if s.option("gravity_removed") else g],
            "field": field,
        }
        return self._assemble(partial(_parameter_values, providers=providers), float)

    def modular_at(self, prime: int, symbol_values: dict) -> np.ndarray:
        """The matrix modulo ``prime`` at the layout's numbers (each float read
        as the exact rational it is), with position symbols at the given
        residues."""
        def exact(v) -> int:
            return _mod(Fraction(float(v)), prime)

        g = self.layout.gravity_sign * self.layout.gravity
        providers = {
            "position": lambda s: [symbol_values[c] if isinstance(c, str) else exact(c) for c in s.position],
            "rotation": lambda s: [exact(v) for v in rotation_zyx(*s.rotation).ravel()],
            "gravity": lambda s: [0 if s.option("gravity_removed") else exact(g)],
            "field": lambda s: [exact(v) for v in s.field],
        }
        values_of = partial(_parameter_values, providers=providers)
        return (self._assemble(values_of, object) % prime).astype(np.int64)

    def symbolic(self, exact: bool = False):
        """The matrix as a sympy Matrix, symbols as symbols; layout numbers as
        short decimals, or with ``exact`` as the rationals their floats are."""
        import sympy as sp

        number = exact_rational if exact else _decimal
        g = self.layout.gravity_sign * self.layout.gravity
        providers = {
            "position": lambda s: [
                sp.Symbol(c, real=True) if isinstance(c, str) else number(c) for c in s.position
            ],
            "rotation": lambda s: [number(v) for v in rotation_zyx(*s.rotation).ravel()],
            "gravity": lambda s: [number(0.0 if s.option("gravity_removed") else g)],
            "field": lambda s: [number(v) for v in s.field],
        }
        rows = []
        for block in self.blocks:
            values = _parameter_values(block, providers)
            subs = {sp.Symbol(n): v for n, v in zip(block.template.params, values)}
            expr = block.template.expressions().xreplace(subs)
            for r in block.rows:
                row = [sp.Integer(0)] * len(self.states)
                for j, col in enumerate(block.columns):
                    if col >= 0:
                        row[col] = sp.expand(expr[r, j])
                rows.append(row)
        for feature in self.envelope:
            rows.append([sp.Integer(1 if name == feature else 0) for name in self.states])
        return sp.Matrix(rows)


def _parameter_values(block: Block, providers: dict) -> list:
    """A block's parameter values in template order; ``providers`` maps each
    parameter group to ``sensor -> list of values``."""
    return [v for group in block.template.param_groups for v in providers[group](block.sensor)]


def _mod(q: Fraction, prime: int) -> int:
    return q.numerator * pow(q.denominator, -1, prime) % prime


def exact_rational(value: float):
    """The sympy Rational a float is exactly (a dyadic fraction)."""
    import sympy as sp

    q = Fraction(float(value))
    return sp.Rational(q.numerator, q.denominator)


def _decimal(value: float):
    import sympy as sp

    if float(value).is_integer():
        return sp.Integer(int(value))
    return sp.Float(repr(float(value)), 15)


def build_emission(layout: Layout, centripetal: str | None = None) -> EmissionModel:
    """Place every sensor's derived block into the layout's emission matrix.

    >>> from observa.layout import layout_from_dict
    >>> lay = layout_from_dict({"sensors": [{"type": "depth", "position": [1, 0, 0]}]})
    >>> model = build_emission(lay)
    >>> model.states
    ('R11', 'R12', 'R13', 'R21', 'R22', 'R23', 'R31', 'R32', 'R33', 'p_z')
    >>> model.numeric().tolist()
    [[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]]
    """
    from observa.model.envelope import brings, constraints, measurement_name

    centripetal = centripetal or layout.centripetal
    linear = [s for s in layout.sensors if REGISTRY[s.type].linear]
    brought = {g for s in linear for g in REGISTRY[s.type].brings} | brings(layout.envelope)
    states = [n for g in GROUP_ORDER if g in brought for n in group_states(g, centripetal)]
    for s in linear:
        if s.bias:
            states += [bias_state(s.name, a) for a in s.axes]
    index = {n: i for i, n in enumerate(states)}
    blocks, measurements = [], []
    for s in linear:
        tpl = template(s.type, centripetal, s.bias)
        rows = tuple(REGISTRY[s.type].columns(s)) if s.axes != ("",) else (0,)
        columns = []
        for name in tpl.states:
            if name in LOCAL_BIAS:
                axis = name[-1] if s.axes != ("",) else ""  # a scalar's one bias is b_<sensor>
                columns.append(index[bias_state(s.name, axis)] if axis in s.axes else -1)
            else:
                columns.append(index[name])
        blocks.append(Block(s, tpl, rows, tuple(columns)))
        measurements += [f"{s.name}.{a}" if a else s.name for a in s.axes]
    left_out = tuple(s.name for s in layout.sensors if not REGISTRY[s.type].linear)
    held = constraints(layout.envelope)
    measurements += [measurement_name(f) for f in held]
    return EmissionModel(layout, centripetal, tuple(states), tuple(measurements), tuple(blocks), left_out, held)
