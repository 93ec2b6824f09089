"""The stiff integrator on an isothermal blowdown with an analytic solution."""
import numpy as np
import pytest

from ringfmu.physics import stiff
from ringfmu.physics.orifice import R_GAS, mass_flow

K, T, V, CDA = 1.35, 450.0, 2e-7, 5e-7


def blowdown(p_out):
    def rhs(m, s):
        p = m[0] * R_GAS * T / V
        mdot = mass_flow(CDA, p, T, p_out, T, K)
        return np.array([-mdot]), np.array([mdot])
    return rhs


def test_choked_isothermal_blowdown_decays_exponentially():
    p0, p_out = 50e5, 1e5
    psi = np.sqrt(2 * K / (K - 1)) * np.sqrt(((2 / (K + 1)) ** (K / (K - 1))) ** (2 / K)
                                              - ((2 / (K + 1)) ** (K / (K - 1))) ** ((K + 1) / K))
    tau = V / (CDA * psi * np.sqrt(R_GAS * T))  # p' = -p / tau while choked
    m = np.array([p0 * V / (R_GAS * T)])
    rhs, h, t, out = blowdown(p_out), 0.0, 0.0, 0.0
    H = tau / 20
    atol = np.array([1e-12])
    while True:
        p = m[0] * R_GAS * T / V
        if p * ((2 / (K + 1)) ** (K / (K - 1))) < 1.2 * p_out:
            break
        m_new, q, h = stiff.integrate(rhs, m, H, h, atol, rtol=1e-8)
        out += q[0]
        assert m[0] - m_new[0] == pytest.approx(q[0], rel=1e-12)  # mass leaves only through the orifice
        m, t = m_new, t + H
        assert m[0] * R_GAS * T / V == pytest.approx(p0 * np.exp(-t / tau), rel=1e-6)
    assert t > 2 * tau


def test_large_steps_on_a_stiff_problem_stay_stable_and_positive():
    rhs = blowdown(1e5)
    m = np.array([20e5 * V / (R_GAS * T)])
    m, q, h = stiff.integrate(rhs, m, 1e-2, 0.0, np.array([1e-12]))  # ~1000 time constants
    assert m[0] * R_GAS * T / V == pytest.approx(1e5, rel=1e-4)
