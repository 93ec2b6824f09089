"""Lubricant density and viscosity against temperature and pressure.

Density: Dowson & Higginson (seed 003 Eq. 4).  Viscosity: Houpert (seed 003 Eq. 5-7),

    mu = mu0 exp(ln(mu0/mu_inf) [(1 + (p - p0)/c_p)^Z ((T - 138)/(T0 - 138))^(-S0) - 1]),
    Z = alpha0 c_p / ln(mu0/mu_inf),  S0 = beta0 (T0 - 138) / ln(mu0/mu_inf),

with c_p = 1.98e8 Pa and mu_inf = 6.31e-5 Pa s (seed 003).  The default oil is the SAE
10W40 of seed 003 Table 2 (nu = 91.057e-6 m^2/s and rho = 866 kg/m^3 at 40 degC,
alpha0 = 1e-8 1/Pa); the paper does not give beta0, so it is fitted here to a
kinematic viscosity of 14.0e-6 m^2/s at 100 degC, the middle of the SAE J300 range of
a 40 grade (12.5-16.3 mm^2/s).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

C_P = 1.98e8  # [Pa]
MU_INF = 6.31e-5  # [Pa s]
P_ATM = 1.01325e5


@dataclass(frozen=True)
class Oil:
    """Lubricant data.

    Parameters
    ----------
    mu0 : float
        Dynamic viscosity at T0 and p0 [Pa s].
    T0 : float
        Reference temperature [K].
    rho0 : float
        Density at T0 [kg/m^3].
    alpha0 : float
        Pressure-viscosity coefficient at p0 [1/Pa].
    beta0 : float
        Temperature-viscosity coefficient at T0 [1/K].
    c_th : float
        Thermal expansion coefficient of the density [1/K].
    p0 : float
        Reference pressure [Pa].
    """

    mu0: float
    T0: float
    rho0: float
    alpha0: float
    beta0: float
    c_th: float = 6.5e-4
    p0: float = P_ATM

    @property
    def Z(self) -> float:
        """Houpert's piezo-viscosity index, seed 003 Eq. 6 [-]."""
        return self.alpha0 * C_P / math.log(self.mu0 / MU_INF)

    @property
    def S0(self) -> float:
        """Houpert's thermo-viscosity index, seed 003 Eq. 7 [-]."""
        return self.beta0 * (self.T0 - 138.0) / math.log(self.mu0 / MU_INF)


def viscosity(oil: Oil, T, p=P_ATM):
    """Dynamic viscosity, seed 003 Eq. 5 [Pa s].

    Parameters
    ----------
    oil : Oil
        Lubricant.
    T : float or ndarray
        Temperature [K], above 138 K.
    p : float or ndarray
        Pressure [Pa].
    """
    L = math.log(oil.mu0 / MU_INF)
    return oil.mu0 * np.exp(L * ((1.0 + (p - oil.p0) / C_P) ** oil.Z
                                 * ((T - 138.0) / (oil.T0 - 138.0)) ** (-oil.S0) - 1.0))


def density(oil: Oil, T, p=P_ATM):
    """Density, seed 003 Eq. 4 [kg/m^3]."""
    dp = p - oil.p0
    return oil.rho0 * (1.0 - oil.c_th * (T - oil.T0)) * (1.0 + 6e-10 * dp / (1.0 + 1.7e-9 * dp))


def beta0_for(mu0, T0, mu1, T1) -> float:
    """The beta0 with which Houpert's law passes through (T1, mu1) at ambient pressure [1/K]."""
    L = math.log(mu0 / MU_INF)
    # ln(mu1/mu0) = L ((T1-138)/(T0-138))^(-S0) - L  ->  S0, then beta0
    S0 = -math.log(1.0 + math.log(mu1 / mu0) / L) / math.log((T1 - 138.0) / (T0 - 138.0))
    return S0 * L / (T0 - 138.0)


def sae_10w40() -> Oil:
    """The SAE 10W40 of seed 003 Table 2, beta0 fitted to 14.0 mm^2/s at 100 degC."""
    T0, rho0, nu0 = 313.15, 866.0, 91.057e-6
    mu0 = nu0 * rho0
    oil = Oil(mu0=mu0, T0=T0, rho0=rho0, alpha0=1e-8, beta0=0.0)
    T1 = 373.15
    mu1 = 14.0e-6 * density(oil, T1)
    return Oil(mu0=mu0, T0=T0, rho0=rho0, alpha0=1e-8, beta0=beta0_for(mu0, T0, mu1, T1))


def from_viscosity_grades(nu40: float, nu100: float, rho40: float, alpha0: float) -> Oil:
    """Oil through its kinematic viscosities at 40 and 100 degC (as data sheets give them).

    Parameters
    ----------
    nu40, nu100 : float
        Kinematic viscosities at 40 and 100 degC [m^2/s].
    rho40 : float
        Density at 40 degC [kg/m^3].
    alpha0 : float
        Pressure-viscosity coefficient [1/Pa].
    """
    T0, T1 = 313.15, 373.15
    base = Oil(mu0=nu40 * rho40, T0=T0, rho0=rho40, alpha0=alpha0, beta0=0.0)
    mu1 = nu100 * float(density(base, T1))
    return Oil(mu0=base.mu0, T0=T0, rho0=rho40, alpha0=alpha0,
               beta0=beta0_for(base.mu0, T0, mu1, T1))
