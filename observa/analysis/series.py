"""Truncated power series in time, for the jets of the dynamic view.

A :class:`Series` holds the Taylor coefficients ``c_0 ... c_K`` of one
scalar function of time at ``t = 0`` (``f(t) = sum c_k t^k + O(t^(K+1))``),
each an array over *columns*: the same computation carried out at once for
several complex-step perturbations of its inputs (one column each), so that
one pass gives a value and every derivative of it.  Arithmetic is exact to
rounding: products are Cauchy products, quotients, square roots, sines and
cosines the usual recurrences.  No subtraction of nearby values, so complex
steps stay exact.

Object arrays of series go through numpy code written for numbers (a
sensor kind's ``reading``): ``+ - * / @``, ``np.sqrt``, ``np.sin``,
``np.cos`` and ``np.arctan2`` call the methods here.

>>> t = Series.variable(4)          # f(t) = t
>>> (1 / (1 - t)).real().tolist()   # 1 + t + t^2 + ...
[1.0, 1.0, 1.0, 1.0, 1.0]
>>> np.sin(t).real().round(12).tolist()
[0.0, 1.0, 0.0, -0.166666666667, 0.0]
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np


@lru_cache(maxsize=16)
def _cauchy(order: int) -> np.ndarray:
    """``C[k, i*(K+1)+j] = 1`` where ``i + j = k``: a Cauchy product as one matmul."""
    n = order + 1
    C = np.zeros((n, n * n))
    for i in range(n):
        for j in range(n - i):
            C[i + j, i * n + j] = 1.0
    return C


def product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The Cauchy product of coefficient arrays ``(K+1, ...)`` (broadcast over the rest)."""
    n = a.shape[0]
    outer = a[:, None] * b[None, :]
    shape = outer.shape[2:]
    return (_cauchy(n - 1) @ outer.reshape(n * n, -1)).reshape((n,) + shape)


def integral(c: np.ndarray, start=0.0) -> np.ndarray:
    """Coefficients of ``start + ∫_0^t f``, truncated at the same order."""
    out = np.zeros_like(c) if np.iscomplexobj(c) or not np.iscomplexobj(start) else np.zeros(c.shape, complex)
    out[0] = start
    k = np.arange(1, c.shape[0]).reshape((-1,) + (1,) * (c.ndim - 1))
    out[1:] = c[:-1] / k
    return out


def derivative(c: np.ndarray) -> np.ndarray:
    """Coefficients of ``f'`` (its top order unknown, so set to zero)."""
    out = np.zeros_like(c)
    k = np.arange(1, c.shape[0]).reshape((-1,) + (1,) * (c.ndim - 1))
    out[:-1] = c[1:] * k
    return out


class Series:
    """One scalar function's Taylor coefficients ``c`` of shape ``(K+1, columns)``."""

    __slots__ = ("c",)
    dtype = np.dtype(object)  # numpy's result_type sees an object scalar
    __array_priority__ = 1000

    def __init__(self, c: np.ndarray):
        self.c = c

    @classmethod
    def constant(cls, value, order: int, columns: int = 1) -> "Series":
        c = np.zeros((order + 1, columns), complex)
        c[0] = value
        return cls(c)

    @classmethod
    def variable(cls, order: int) -> "Series":
        """``f(t) = t`` (one column)."""
        c = np.zeros((order + 1, 1), complex)
        if order:
            c[1] = 1.0
        return cls(c)

    @property
    def order(self) -> int:
        return self.c.shape[0] - 1

    def real(self) -> np.ndarray:
        """The coefficients of the first column, real part."""
        return self.c[:, 0].real

    def _coefficients(self, other):
        if isinstance(other, Series):
            return other.c
        if isinstance(other, (int, float, complex, np.number)):
            c = np.zeros((self.c.shape[0], 1), complex)
            c[0] = other
            return c
        return NotImplemented

    def __add__(self, other):
        o = self._coefficients(other)
        return NotImplemented if o is NotImplemented else Series(self.c + o)

    __radd__ = __add__

    def __sub__(self, other):
        o = self._coefficients(other)
        return NotImplemented if o is NotImplemented else Series(self.c - o)

    def __rsub__(self, other):
        o = self._coefficients(other)
        return NotImplemented if o is NotImplemented else Series(o - self.c)

    def __neg__(self):
        return Series(-self.c)

    def __pos__(self):
        return self

    def __mul__(self, other):
        if isinstance(other, Series):
            return Series(product(self.c, other.c))
        if isinstance(other, (int, float, complex, np.number)):
            return Series(self.c * other)
        return NotImplemented

    __rmul__ = __mul__

    def __truediv__(self, other):
        if isinstance(other, Series):
            return Series(_quotient(self.c, other.c))
        if isinstance(other, (int, float, complex, np.number)):
            return Series(self.c / other)
        return NotImplemented

    def __rtruediv__(self, other):
        o = self._coefficients(other)
        return NotImplemented if o is NotImplemented else Series(_quotient(o, self.c))

    def __pow__(self, k):
        if not isinstance(k, (int, np.integer)) or k < 0:
            raise TypeError("a series to a whole power only (use np.sqrt for a root)")
        out = Series.constant(1.0, self.order)
        for _ in range(int(k)):
            out = out * self
        return out

    def sqrt(self):
        a = self.c
        s = np.zeros(np.broadcast_shapes(a.shape, (1, 1)), complex)
        s[0] = np.sqrt(a[0])
        for k in range(1, a.shape[0]):
            s[k] = (a[k] - np.sum(s[1:k] * s[k - 1 : 0 : -1], axis=0)) / (2 * s[0])
        return Series(s)

    def _sin_cos(self):
        a = self.c
        da = derivative(a)  # f' : sin' = cos f', cos' = -sin f'
        s, c = np.zeros(a.shape, complex), np.zeros(a.shape, complex)
        s[0], c[0] = np.sin(a[0]), np.cos(a[0])
        for k in range(1, a.shape[0]):
            s[k] = np.sum(c[:k] * da[k - 1 :: -1][:k], axis=0) / k
            c[k] = -np.sum(s[:k] * da[k - 1 :: -1][:k], axis=0) / k
        return s, c

    def sin(self):
        return Series(self._sin_cos()[0])

    def cos(self):
        return Series(self._sin_cos()[1])

    def arctan2(self, x):
        """``atan2(self, x)``, from ``θ' = (x y' − y x') / (x² + y²)``."""
        y = self
        x = x if isinstance(x, Series) else Series.constant(x, self.order)
        start = np.arctan2(y.c[0], x.c[0]) if not np.iscomplexobj(y.c) else _atan2_complex(y.c[0], x.c[0])
        rate = (x * Series(derivative(y.c)) - y * Series(derivative(x.c))) / (x * x + y * y)
        return Series(integral(rate.c, start))

    def __abs__(self):
        raise TypeError("a series has no absolute value (not analytic); write the reading with squares")


def _quotient(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    shape = np.broadcast_shapes(a.shape, b.shape)
    q = np.zeros(shape, complex)
    for k in range(shape[0]):
        q[k] = (a[k] - np.sum(b[1 : k + 1] * q[k - 1 :: -1][:k], axis=0)) / b[0]
    return q


def _atan2_complex(y, x):
    """atan2 continued to complex arguments near the real axis (complex steps):
    the real angle plus the derivative's imaginary part."""
    theta = np.arctan2(y.real, x.real)
    return theta + 1j * (x.real * y.imag - y.real * x.imag) / (x.real**2 + y.real**2)


def coefficients(values, order: int) -> np.ndarray:
    """``(len, K+1, columns)`` coefficients of an array of series (numbers
    taken as constants; columns broadcast to the widest)."""
    items = list(np.asarray(values, dtype=object).ravel())
    width = max((v.c.shape[1] for v in items if isinstance(v, Series)), default=1)
    out = np.zeros((len(items), order + 1, width), complex)
    for i, v in enumerate(items):
        if isinstance(v, Series):
            out[i] = v.c
        else:
            out[i, 0] = v
    return out
