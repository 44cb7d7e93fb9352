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

from observa.model.symbols import LOCAL_BIAS, PARAMS, Sym
from observa.sensors.tables import Template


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
class Derivation:
    """A kind's derived measurement block for one set of structural options,
    as ring elements: what :func:`make_template` returns and a kind's
    ``derive`` hands back.

    Attributes
    ----------
    readings : list
        The reading per axis as derived, ring elements.
    block : list of list
        ``d reading_i / d state_j``, ring elements in the parameters only.
    states, axes, param_groups : tuple
        As in :class:`~observa.sensors.tables.Template`.
    """

    readings: list
    block: list
    states: tuple
    axes: tuple
    param_groups: tuple

    def __post_init__(self):
        if len(self.block) != len(self.axes) or any(len(row) != len(self.states) for row in self.block):
            raise ValueError("template shape does not match its axes and states")

    @property
    def params(self) -> tuple:
        return tuple(n for g in self.param_groups for n in PARAMS[g])

    def template(self) -> Template:
        """The block as a monomial table (what evaluation uses), with this
        derivation attached.  Monomials are numbered in the order the
        entries first use them, so the generated tables and a run-time
        derivation evaluate in the same order, to the last bit."""
        names = Sym.get()["names"]
        index = [names.index(p) for p in self.params]
        monos: dict = {}
        for k, poly in enumerate(c for row in self.block for c in row):
            for monom, coeff in poly.terms():
                row = monos.setdefault(tuple(monom[i] for i in index), {})
                row[k] = row.get(k, 0) + int(coeff)
        coefficients = tuple(tuple((k, c) for k, c in row.items() if c) for row in monos.values())
        return Template(self.states, self.axes, self.param_groups, tuple(monos), coefficients,
                        derivation=lambda: self)  # fmt: skip

    def expressions(self):
        """The block as a sympy Matrix in the parameter symbols (for display)."""
        import sympy as sp

        return sp.Matrix([[c.as_expr() for c in row] for row in self.block])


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


def make_template(readings, states: tuple, param_groups: tuple, axes: tuple) -> Derivation:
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
    return Derivation(list(readings), coefficients, tuple(states), tuple(axes), tuple(param_groups))


def bias_states(bias: bool) -> tuple:
    return LOCAL_BIAS if bias else ()

