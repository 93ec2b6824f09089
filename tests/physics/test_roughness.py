"""Patir-Cheng flow factors and Greenwood-Tripp contact functions."""
import numpy as np
import pytest

from ringfmu.physics import roughness as r


def test_flow_factors_tend_to_the_smooth_surface_values():
    H = np.array([10.0, 20.0, 50.0])
    np.testing.assert_allclose(r.phi_x(H), 1.0, atol=4e-3)
    np.testing.assert_allclose(r.phi_s(H), 0.0, atol=1e-1)
    assert r.phi_s(50.0) < 1e-5
    np.testing.assert_allclose(r.phi_fp(H), 1.0, atol=2e-3)
    np.testing.assert_allclose(r.phi_fs(H), 0.0, atol=1e-9)
    assert r.phi_f(50.0) == pytest.approx(1.0, abs=1e-3)
    # and the rough-surface corrections grow as the film thins
    assert r.phi_x(1.0) < r.phi_x(3.0) < r.phi_x(6.0) < 1.0
    assert r.phi_s(1.0) > r.phi_s(6.0) > 0.0


def test_shear_flow_factor_is_continuous_where_its_fits_meet():
    assert r.phi_s(5.0 - 1e-9) == pytest.approx(r.phi_s(5.0 + 1e-9), rel=0.05)


def test_greenwood_tripp_fits_agree_with_the_gaussian_integrals():
    for lam in np.linspace(0.0, 1.5, 16):
        assert r.F2(lam) == pytest.approx(r.gt_integral(2, lam), rel=0.03, abs=1e-4)
        assert r.F52(lam) == pytest.approx(r.gt_integral(2.5, lam), rel=0.03, abs=1e-4)
    for lam in np.linspace(1.5, 2.2, 8):  # near their cut-offs the fits stay within 2e-3
        assert abs(r.F2(lam) - r.gt_integral(2, lam)) < 2e-3
        assert abs(r.F52(lam) - r.gt_integral(2.5, lam)) < 3e-3
    # analytic values: F_n(0) = 2^(n/2) Gamma((n+1)/2) / (2 sqrt(pi))
    from math import gamma, pi, sqrt
    assert r.gt_integral(2, 0.0) == pytest.approx(0.5, rel=1e-10)
    assert r.gt_integral(2.5, 0.0) == pytest.approx(2**1.25 * gamma(1.75) / (2 * sqrt(pi)), rel=1e-10)


def test_asperity_pressure_with_the_seed_004_surfaces():
    E_c = r.composite_modulus(1.13e11, 0.26, 1.5e11, 0.25)
    sigma, eta, beta = 0.224e-6, 1.114e12, 0.2e-6
    p = r.asperity_pressure(np.array([0.5, 1.0, 2.0, 3.0]) * sigma, sigma, eta, beta, E_c)
    assert np.all(np.diff(p) < 0) and p[-1] == 0.0
    assert 1e5 < p[1] < 1e8  # MPa order at h = sigma: mixed lubrication near TDC
    assert r.contact_area_fraction(sigma, sigma, eta, beta) < 0.01
