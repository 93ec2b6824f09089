"""Isentropic orifice flow (seed 001 Eq. 1) against the analytic formula, both regimes."""
import numpy as np
import pytest

from ringfmu.physics.orifice import R_GAS, R_LINEAR, mass_flow

K = 1.35
R_CRIT = (2 / (K + 1)) ** (K / (K - 1))


def analytic(cda, p_u, T_u, p_d):
    r = max(p_d / p_u, R_CRIT)
    return cda * p_u * np.sqrt(2 / (R_GAS * T_u)) * np.sqrt(K / (K - 1) * (r ** (2 / K) - r ** ((K + 1) / K)))


@pytest.mark.parametrize("ratio", [0.05, 0.3, R_CRIT, 0.6, 0.8, 0.95, 0.99])
def test_steady_flow_matches_the_isentropic_formula(ratio):
    got = mass_flow(1e-7, 50e5, 600.0, ratio * 50e5, 400.0, K)
    assert got == pytest.approx(analytic(1e-7, 50e5, 600.0, ratio * 50e5), rel=1e-12)


def test_flow_is_choked_below_the_critical_ratio():
    ratios = np.linspace(0.01, R_CRIT, 50)
    flows = mass_flow(1e-7, 10e5, 500.0, ratios * 10e5, 500.0, K)
    np.testing.assert_allclose(flows, flows[-1], rtol=1e-12)
    # the subsonic branch peaks exactly at r*: slope zero there, flow falls above it
    above = mass_flow(1e-7, 10e5, 500.0, (R_CRIT + np.array([1e-4, 1e-2, 0.1])) * 10e5, 500.0, K)
    assert np.all(np.diff(np.append(flows[-1], above)) < 0)
    assert (flows[-1] - above[0]) / flows[-1] < 1e-6
    # choked flow: Cd A p sqrt(k / (R T)) (2 / (k + 1))^((k + 1) / (2 (k - 1)))
    choked = 1e-7 * 10e5 * np.sqrt(K / (R_GAS * 500.0)) * (2 / (K + 1)) ** ((K + 1) / (2 * (K - 1)))
    assert flows[0] == pytest.approx(choked, rel=1e-12)


def test_reversing_the_pressure_difference_reverses_the_flow():
    a = mass_flow(2e-7, 8e5, 450.0, 3e5, 450.0, K)
    b = mass_flow(2e-7, 3e5, 450.0, 8e5, 450.0, K)
    assert a > 0 and b == pytest.approx(-a, rel=1e-14)
    # the upstream temperature is the one that counts
    assert mass_flow(2e-7, 3e5, 300.0, 8e5, 600.0, K) == pytest.approx(-a * np.sqrt(450 / 600), rel=1e-12)


def test_linear_continuation_near_equal_pressures_is_continuous():
    p_u = 2e5
    r_joint = 1 - R_LINEAR
    left = mass_flow(1e-7, p_u, 400.0, p_u * (r_joint - 1e-12), 400.0, K)
    right = mass_flow(1e-7, p_u, 400.0, p_u * (r_joint + 1e-12), 400.0, K)
    assert right == pytest.approx(left, rel=1e-8)
    assert mass_flow(1e-7, p_u, 400.0, p_u, 400.0, K) == 0.0
    half = mass_flow(1e-7, p_u, 400.0, p_u * (1 - R_LINEAR / 2), 400.0, K)
    assert half == pytest.approx(left / 2, rel=1e-6)
