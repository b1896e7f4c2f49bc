"""The few distribution quantiles the calibration's tests need, in plain
Python (no scipy in a QGIS plugin's core).

``wald_bound(dof, nu)`` is the 95 % bound of a Wald statistic with ``dof``
degrees of freedom whose scale was estimated with ``nu`` degrees of freedom:
``dof · F(dof, nu)``, which tends to χ²(dof) as ``nu`` grows.
"""

import math

LEVEL = 0.95
# χ² quantiles at LEVEL by degrees of freedom: the bound with a known scale.
CHI2_95 = {1: 3.841459, 2: 5.991465, 3: 7.814728}


def regularized_beta(a: float, b: float, x: float) -> float:
    """I_x(a, b), the regularised incomplete beta function, by its continued
    fraction (modified Lentz), on the side of x where it converges fast."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    if x > (a + 1.0) / (a + b + 2.0):
        return 1.0 - regularized_beta(b, a, 1.0 - x)
    log_front = (math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b)
                 + a * math.log(x) + b * math.log1p(-x))
    return math.exp(log_front) * _beta_fraction(a, b, x) / a


def _beta_fraction(a, b, x, tiny=1e-300, eps=1e-14, max_terms=500):
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, max_terms + 1):
        for numerator in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                          -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1.0 + numerator * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + numerator / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < eps:
            break
    return h


def f_quantile(p: float, d1: float, d2: float) -> float:
    """The ``p`` quantile of Fisher's F(d1, d2), by bisection on
    t = d1·F / (d1·F + d2), which is Beta(d1/2, d2/2) distributed."""
    lo, hi = 0.0, 1.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if regularized_beta(0.5 * d1, 0.5 * d2, mid) < p:
            lo = mid
        else:
            hi = mid
    t = 0.5 * (lo + hi)
    return d2 * t / (d1 * (1.0 - t))


def wald_bound(dof: int, nu: float) -> float:
    """The LEVEL bound of a Wald statistic of ``dof`` degrees of freedom
    whose variance scale has ``nu`` degrees of freedom (``math.inf``: known);
    infinite when ``nu`` < 1 (nothing is left to estimate the scale from)."""
    if math.isinf(nu):
        return CHI2_95[dof]
    if nu < 1:
        return math.inf
    return dof * f_quantile(LEVEL, dof, nu)
