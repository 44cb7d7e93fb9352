"""χ² quantiles without scipy (not a core dependency): the regularised
incomplete gamma function, inverted by Newton's method from the
Wilson–Hilferty approximation.  A test holds them to scipy's to 1e-8.

>>> round(chi2_quantile(0.975, 1), 6), round(chi2_quantile(0.025, 40), 4)
(5.023886, 24.433)
"""

from __future__ import annotations

import math


def gamma_p(a: float, x: float) -> float:
    """``P(a, x)``, the regularised lower incomplete gamma function: the
    series below ``a + 1``, else one minus Lentz's continued fraction."""
    if x <= 0.0:
        return 0.0
    log_front = a * math.log(x) - x - math.lgamma(a)
    if x < a + 1.0:
        term = total = 1.0 / a
        k = a
        for _ in range(10_000):
            k += 1.0
            term *= x / k
            total += term
            if abs(term) < abs(total) * 1e-17:
                break
        return min(1.0, total * math.exp(log_front))
    tiny = 1e-300
    b = x + 1.0 - a
    c, d = 1.0 / tiny, 1.0 / b
    h = d
    for i in range(1, 10_000):
        an = -i * (i - a)
        b += 2.0
        d = an * d + b
        d = tiny if abs(d) < tiny else d
        c = b + an / c
        c = tiny if abs(c) < tiny else c
        d = 1.0 / d
        step = d * c
        h *= step
        if abs(step - 1.0) < 1e-17:
            break
    return max(0.0, 1.0 - math.exp(log_front) * h)


def chi2_cdf(x: float, k: float) -> float:
    """The χ² distribution function with ``k`` degrees of freedom."""
    return gamma_p(k / 2.0, x / 2.0)


def chi2_quantile(p: float, k: float) -> float:
    """The ``p`` quantile of χ² with ``k`` degrees of freedom (``0 < p < 1``)."""
    if not 0.0 < p < 1.0 or not k > 0:
        raise ValueError("a probability strictly between 0 and 1, and k > 0 degrees of freedom")
    # Wilson-Hilferty: (X/k)^(1/3) is nearly normal with mean 1 - 2/(9k) and variance 2/(9k)
    z = _normal_quantile(p)
    v = 2.0 / (9.0 * k)
    x = k * max(1.0 - v + z * math.sqrt(v), 1e-3) ** 3
    lo, hi = 0.0, math.inf
    log_norm = (k / 2.0) * math.log(2.0) + math.lgamma(k / 2.0)
    for _ in range(200):
        f = chi2_cdf(x, k) - p
        if f > 0:
            hi = x
        else:
            lo = x
        density = math.exp((k / 2.0 - 1.0) * math.log(x) - x / 2.0 - log_norm) if x > 0 else 0.0
        step = f / density if density > 0 else math.inf
        new = x - step
        if not lo < new < hi:  # Newton left the bracket: bisect instead
            new = (lo + hi) / 2.0 if math.isfinite(hi) else 2.0 * x + 1.0
        if abs(new - x) <= 1e-14 * max(x, 1e-300):
            return new
        x = new
    return x


def _normal_quantile(p: float) -> float:
    """The standard normal quantile (Acklam's rational approximation, 1e-9):
    a start for Newton's method."""
    a = (-3.969683028665376e01, 2.209460984245205e02, -2.759285104469687e02, 1.383577518672690e02,
         -3.066479806614716e01, 2.506628277459239e00)  # fmt: skip
    b = (-5.447609879822406e01, 1.615858368580409e02, -1.556989798598866e02, 6.680131188771972e01,
         -1.328068155288572e01)  # fmt: skip
    c = (-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e00, -2.549732539343734e00,
         4.374664141464968e00, 2.938163982698783e00)  # fmt: skip
    d = (7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e00, 3.754408661907416e00)
    if p < 0.02425:
        q = math.sqrt(-2 * math.log(p))
        return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) / \
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1)  # fmt: skip
    if p > 1 - 0.02425:
        return -_normal_quantile(1 - p)
    q = p - 0.5
    r = q * q
    return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q / \
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1)  # fmt: skip
