"""A kind's emission block as numbers: what evaluation needs, and no sympy.

A :class:`Template` is the block of one sensor kind under one set of
structural options, held as a monomial table: the block's entries are
integer polynomials in the kind's parameters, so ``exponents`` (one row of
parameter powers per monomial) and ``coefficients`` (the integer that
monomial carries in each entry) evaluate it at floats and at Python
integers alike.  The bundled kinds' tables are generated ahead of time
(:mod:`observa.model._templates`, by ``tools/generate.py``); the ring
elements they come from (:class:`observa.sensors.base.Derivation`) are
derived with sympy only when something shows them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Callable

import numpy as np

from observa.model.symbols import PARAMS


@dataclass(frozen=True)
class Template:
    """A kind's measurement block for one set of structural options, as numbers.

    Attributes
    ----------
    states : tuple of str
        Local state names of the columns; ``b_<axis>`` is a bias, renamed
        ``b_<sensor>_<axis>`` when placed in a layout.
    axes : tuple of str
        Row labels (``x y z`` for triaxial kinds, ``""`` for a scalar).
    param_groups : tuple of str
        Keys of :data:`observa.model.symbols.PARAMS`, in parameter order.
    exponents : tuple of tuple of int
        One row per monomial: the power of each of :attr:`params`.
    coefficients : tuple of tuple of (int, int)
        One row per monomial: ``(entry, integer)`` pairs, ``entry`` counting
        the block row by row (``row * len(states) + column``).
    derivation : callable, optional
        ``() -> Derivation``: how to get the ring elements (readings, block)
        this table was read from, for display and the exact degeneracy
        condition.  Not part of the value: two templates with the same
        tables are equal however they were made.

    Examples
    --------
    >>> t = Template(("p_z",), ("",), ("position",), ((0, 0, 1),), (((0, 2),),))
    >>> t.evaluate(np.array([[0.0, 0.0, 1.5]])).tolist()
    [[[3.0]]]
    """

    states: tuple
    axes: tuple
    param_groups: tuple
    exponents: tuple
    coefficients: tuple
    derivation: Callable | None = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        n_params, n_entries = len(self.params), len(self.axes) * len(self.states)
        if len(self.exponents) != len(self.coefficients):
            raise ValueError("template has a different number of exponent and coefficient rows")
        if any(len(e) != n_params for e in self.exponents):
            raise ValueError("template exponent row does not match its parameters")
        if any(not 0 <= k < n_entries for row in self.coefficients for k, _ in row):
            raise ValueError("template coefficient outside its axes and states")

    @property
    def params(self) -> tuple:
        """Parameter names, in the order :meth:`evaluate` takes their values."""
        return tuple(n for g in self.param_groups for n in PARAMS[g])

    @cached_property
    def monomials(self) -> tuple[np.ndarray, np.ndarray]:
        """Exponents ``(n_mono, n_params)`` and dense integer coefficients
        ``(n_mono, rows * states)``, as arrays."""
        exponents = np.array(self.exponents, dtype=np.int64).reshape(len(self.exponents), len(self.params))
        coeffs = np.zeros((len(self.coefficients), len(self.axes) * len(self.states)), dtype=np.int64)
        for m, row in enumerate(self.coefficients):
            for k, c in row:
                coeffs[m, k] = c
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
        exponents, coeffs = self.monomials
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

    @cached_property
    def derived(self):
        """The ring elements behind the table (:class:`observa.sensors.base.Derivation`),
        derived with sympy on first use."""
        if self.derivation is None:
            raise ValueError("this template was built from numbers alone: no derivation to show")
        return self.derivation()

    def expressions(self):
        """The block as a sympy Matrix in the parameter symbols (for display)."""
        return self.derived.expressions()
