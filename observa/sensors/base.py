"""What every sensor kind provides, and the derivation machinery they share.

A kind derives its model once per structural option (centripetal model, bias
or not) in the polynomial ring of :class:`observa.model.symbols.Sym`: the *reading*
is a vector of polynomials in the kinematic quantities and the sensor's
parameters.  Its emission block is the Jacobian with respect to the feature
states, in which the reading must be linear.  The block's entries are
integer polynomials in the parameters (position, mounting rotation entries,
signed gravity, field), so the same monomial table evaluates them at floats
(rank at the layout's numbers) and at Python integers (exact rank modulo a
prime).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Callable

import numpy as np

from observa.model.symbols import LOCAL_BIAS, PARAMS, Sym

#: Layout keys every kind accepts.
COMMON_KEYS = ("type", "name", "noise")


# Small vector algebra that works on ring elements (and on numbers).
def cross(u, v):
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]


def add(*vectors):
    return [sum(parts) for parts in zip(*vectors)]


def scale(c, v):
    return [c * x for x in v]


def matvec(A, v):
    return [sum(A[i][k] * v[k] for k in range(len(v))) for i in range(len(A))]


def transpose(A):
    return [list(col) for col in zip(*A)]


@dataclass(frozen=True)
class Template:
    """A kind's derived measurement block for one set of structural options.

    Attributes
    ----------
    readings : list
        The reading per axis as derived, ring elements.
    coefficients : list of list
        ``d reading_i / d state_j``, ring elements in the parameters only.
    states : tuple of str
        Local state names of the columns; ``b_<axis>`` is a bias, renamed
        ``b_<sensor>_<axis>`` when placed in a layout.
    axes : tuple of str
        Row labels (``x y z`` for triaxial kinds, ``""`` for a scalar).
    param_groups : tuple of str
        Keys of :data:`observa.model.symbols.PARAMS`, in parameter order.
    """

    readings: list
    coefficients: list
    states: tuple
    axes: tuple
    param_groups: tuple

    def __post_init__(self):
        if len(self.coefficients) != len(self.axes) or any(
            len(row) != len(self.states) for row in self.coefficients
        ):
            raise ValueError("template shape does not match its axes and states")

    @property
    def params(self) -> tuple:
        """Parameter names, in the order :meth:`evaluate` takes their values."""
        return tuple(n for g in self.param_groups for n in PARAMS[g])

    @cached_property
    def _monomials(self):
        """Exponents ``(n_mono, n_params)`` and integer coefficients ``(n_mono, entries)``."""
        names = Sym.get()["names"]
        index = [names.index(p) for p in self.params]
        entries = [c for row in self.coefficients for c in row]
        monos: dict = {}
        terms = []
        for k, poly in enumerate(entries):
            for monom, coeff in poly.terms():
                key = tuple(monom[i] for i in index)
                terms.append((monos.setdefault(key, len(monos)), k, int(coeff)))
        exponents = np.array(list(monos) or [()], dtype=np.int64).reshape(len(monos), len(index))
        coeffs = np.zeros((len(monos), len(entries)), dtype=np.int64)
        for m, k, c in terms:
            coeffs[m, k] += c
        return exponents, coeffs

    def evaluate(self, values: np.ndarray) -> np.ndarray:
        """The block for many sensors at once.

        Parameters
        ----------
        values : array ``(n_sensors, n_params)``
            Floats, or an object array of Python integers for exact work.

        Returns
        -------
        array ``(n_sensors, rows, states)`` of the same kind.
        """
        exponents, coeffs = self._monomials
        n = values.shape[0]
        if values.dtype == object:
            mono = np.ones((n, len(exponents)), dtype=object)
            for m, exps in enumerate(exponents):
                for j, e in enumerate(exps):
                    if e:
                        mono[:, m] = mono[:, m] * values[:, j] ** int(e)
            out = mono.dot(coeffs.astype(object))
        else:
            mono = np.prod(values[:, None, :] ** exponents[None, :, :], axis=2)
            out = mono @ coeffs
        return out.reshape(n, len(self.axes), len(self.states))

    def expressions(self):
        """The block as a sympy Matrix in the parameter symbols (for display)."""
        import sympy as sp

        return sp.Matrix([[c.as_expr() for c in row] for row in self.coefficients])


def rate_products_to_features(readings, centripetal: str):
    """Replace the quadratic rate terms ``w_i*w_j`` by the feature states.

    ``full`` maps every product to its own state ``w_ij``.  ``diagonal`` (the
    seed page's model) keeps only the squares and drops the cross products
    from the physics, which is what the page's matrices do.
    """
    s = Sym.get()
    names = s["names"]
    rate = [names.index(n) for n in ("w_x", "w_y", "w_z")]
    product = {(0, 0): "w_xx", (1, 1): "w_yy", (2, 2): "w_zz",
               (0, 1): "w_xy", (0, 2): "w_xz", (1, 2): "w_yz"}  # fmt: skip
    out = []
    for poly in readings:
        terms = {}
        for monom, coeff in poly.terms():
            powers = [monom[i] for i in rate]
            if sum(powers) == 0:
                new = monom
            elif sum(powers) == 2:
                i, j = [k for k, e in enumerate(powers) for _ in range(e)]
                if centripetal == "diagonal" and i != j:
                    continue
                new = list(monom)
                for r in rate:
                    new[r] = 0
                new[names.index(product[(i, j)])] += 1
                new = tuple(new)
            else:
                raise ValueError("reading is not quadratic in the rates")
            terms[new] = terms.get(new, 0) + coeff
        out.append(s["ring"].from_dict(terms))
    return out


def make_template(readings, states: tuple, param_groups: tuple, axes: tuple) -> Template:
    """The Jacobian of derived readings with respect to ``states``.

    One pass over the terms: every term must hold exactly one state to the
    first power (the reading is linear in its feature states, with no
    state-free part) and otherwise only the kind's parameters.
    """
    s = Sym.get()
    names, ring = s["names"], s["ring"]
    column = {names.index(name): j for j, name in enumerate(states)}
    allowed = {names.index(p) for g in param_groups for p in PARAMS[g]}
    coefficients = []
    for r in readings:
        row = [{} for _ in states]
        for monom, coeff in r.terms():
            used = [i for i, e in enumerate(monom) if e]
            held = [i for i in used if i in column]
            if len(held) != 1 or monom[held[0]] != 1:
                raise ValueError("derived reading is not linear in its feature states")
            if not set(used) - {held[0]} <= allowed:
                raise ValueError("emission coefficient depends on something other than parameters")
            rest = list(monom)
            rest[held[0]] = 0
            row[column[held[0]]][tuple(rest)] = coeff
        coefficients.append([ring.from_dict(terms) if terms else ring.zero for terms in row])
    return Template(list(readings), coefficients, tuple(states), tuple(axes), tuple(param_groups))


def bias_states(bias: bool) -> tuple:
    return LOCAL_BIAS if bias else ()


@dataclass(frozen=True)
class SensorKind:
    """One sensor type: its layout keys, its states and its derived model.

    Attributes
    ----------
    name : str
        The layout's ``type``.
    measures : str
        One line for ``observa sensors``.
    keys : tuple of str
        Optional layout keys beyond ``type``, ``name``, ``noise`` and
        (when ``position_required``) ``position``.
    position_required : bool
        Whether the sensor's point on the body enters its model.
    brings : tuple of str
        Emission state groups it brings (:data:`observa.model.symbols.GROUPS`).
    derive : Callable[[str, bool], Template]
        Derivation ``(centripetal, bias) -> Template``.
    rows : tuple of str
        Axis labels of its readings (``("",)`` for a scalar); a kind with
        the ``axes`` key lets a layout keep a subset.
    simulate : Callable[[Sensor, Trajectory], ndarray]
        Its full reading ``(T, rows)`` computed from a simulated trajectory
        (:class:`observa.filter.simulate.Trajectory`: finite differences of point
        positions and attitudes), never from the derived model: the
        independent side of every cross-check.
    noise : float
        Default standard deviation when the layout gives none.
    bias_spread : float
        Standard deviation of the constant biases the simulator draws.
    """

    name: str
    measures: str
    keys: tuple
    position_required: bool
    brings: tuple
    derive: Callable
    rows: tuple = ("x", "y", "z")
    simulate: Callable | None = None
    noise: float = 0.01
    bias_spread: float = 0.01

    @property
    def selectable_axes(self) -> bool:
        return "axes" in self.keys

    @property
    def allowed_keys(self) -> tuple:
        return COMMON_KEYS + (("position",) if self.position_required else ()) + self.keys
