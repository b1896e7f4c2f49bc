"""The distribution quantiles of core/statistics.py against closed forms and
published F tables."""

import math

import pytest

from directgeo.core.rigorous import statistics


@pytest.mark.parametrize("x", [0.001, 0.1, 0.37, 0.5, 0.8, 0.999])
def test_regularized_beta_matches_its_closed_forms(x):
    assert statistics.regularized_beta(1.0, 1.0, x) == pytest.approx(x, rel=1e-12)
    assert statistics.regularized_beta(3.0, 1.0, x) == pytest.approx(x ** 3, rel=1e-12)
    assert statistics.regularized_beta(1.0, 2.5, x) == pytest.approx(1 - (1 - x) ** 2.5,
                                                                      rel=1e-12)
    arcsine = 2.0 / math.pi * math.asin(math.sqrt(x))
    assert statistics.regularized_beta(0.5, 0.5, x) == pytest.approx(arcsine, rel=1e-10)
    # The symmetry the function uses to pick its fast side.
    assert statistics.regularized_beta(2.5, 4.0, x) == pytest.approx(
        1.0 - statistics.regularized_beta(4.0, 2.5, 1.0 - x), abs=1e-13)


def test_regularized_beta_at_its_ends():
    assert statistics.regularized_beta(2.0, 3.0, 0.0) == 0.0
    assert statistics.regularized_beta(2.0, 3.0, 1.0) == 1.0


# Upper 5 % points of F(d1, d2), as printed in the usual tables.
@pytest.mark.parametrize("d1, d2, value", [
    (1, 1, 161.45), (1, 10, 4.965), (2, 1, 199.5), (2, 5, 5.786), (3, 3, 9.277),
    (3, 4, 6.591), (3, 13, 3.411), (3, 120, 2.680), (1, 30, 4.171)])
def test_f_quantiles_match_the_tables(d1, d2, value):
    assert statistics.f_quantile(0.95, d1, d2) == pytest.approx(value, rel=1e-3)


def test_the_wald_bound_falls_to_chi_squared_as_the_scale_becomes_known():
    for dof in (1, 2, 3):
        bounds = [statistics.wald_bound(dof, nu) for nu in (1, 2, 4, 10, 100, 10000)]
        assert all(a > b for a, b in zip(bounds, bounds[1:]))
        assert bounds[-1] == pytest.approx(statistics.CHI2_95[dof], rel=1e-3)
        assert statistics.wald_bound(dof, math.inf) == statistics.CHI2_95[dof]
        # Nothing left to estimate the scale from: nothing can be significant.
        assert statistics.wald_bound(dof, 0.5) == math.inf
