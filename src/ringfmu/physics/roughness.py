"""Rough-surface lubrication: Patir-Cheng flow factors and Greenwood-Tripp asperity contact.

Flow factors of the average Reynolds equation (seed 001 Eq. 4, seed 002 Eq. 1, seed
004 Eq. 4), for isotropic roughness (gamma = 1), from Patir & Cheng, J. Lubr. Technol.
100 (1978) 12-17 and 101 (1979) 220-229: pressure flow factor phi_x, shear flow factor
phi_s, and the shear stress factors phi_f, phi_fp, phi_fs for friction.  H = h / sigma.

Asperity contact: Greenwood & Tripp (1970) with Gaussian summits (seed 002 Eq. 2-3,
seed 003 Eq. 12-15): F_n(lambda) = 1/sqrt(2 pi) int_lambda^inf (s - lambda)^n
exp(-s^2 / 2) ds; the fifth-order polynomial fits of F_2 and F_5/2 are seed 003 Eq. 13
and 15, the exact integral is kept for checking them and for lambda beyond their range.
"""
from __future__ import annotations

import math

import numpy as np
from numba import vectorize
from scipy import integrate

H_MIN = 0.5  # lower validity bound of the Patir-Cheng fits


# The flow factors and the asperity fit are compiled ufuncs: the same function serves numpy
# callers and the compiled film kernel (ringfmu.physics.film_kernel).
_UFUNC = dict(nopython=True, cache=True)


@vectorize(["float64(float64)"], **_UFUNC)
def phi_x(H):
    """Pressure flow factor, 1 - 0.90 exp(-0.56 H) (gamma = 1) [-]."""
    return 1.0 - 0.90 * math.exp(-0.56 * H)


@vectorize(["float64(float64)"], **_UFUNC)
def phi_s(H):
    """Shear flow factor (gamma = 1) [-]."""
    if H <= 5.0:
        return 1.899 * math.exp(0.98 * math.log(H) - 0.92 * H + 0.05 * H * H)  # H^0.98 e^(...)
    return 1.126 * math.exp(-0.25 * H)


def phi_f(H):
    """Shear stress factor of the Couette term, Patir & Cheng 1979 Eq. 38 (Gaussian heights).

    Below H = 3 the asperities touch: the published closed form uses eps* = 1/300
    for the inner limit [-].
    """
    H = np.atleast_1d(np.asarray(H, dtype=float))
    z = H / 3.0
    out = np.empty_like(z)
    hi = z > 1.0
    zh = z[hi]
    out[hi] = 35.0 / 32.0 * zh * ((1 - zh**2) ** 3 * np.log((zh + 1.0) / (zh - 1.0))
                                  + zh / 15.0 * (66.0 + zh**2 * (30.0 * zh**2 - 80.0)))
    zl = z[~hi]
    eps = 1.0 / 300.0
    out[~hi] = 35.0 / 32.0 * zl * ((1 - zl**2) ** 3 * np.log((zl + 1.0) / eps)
                                   + (-55.0 + zl * (132.0 + zl * (345.0 + zl * (-160.0 + zl * (
                                       -405.0 + zl * (60.0 + 147.0 * zl)))))) / 60.0)
    return out if out.size > 1 else float(out[0])


def phi_fp(H):
    """Shear stress factor of the Poiseuille term, 1 - 1.40 exp(-0.66 H) (gamma = 1) [-]."""
    return 1.0 - 1.40 * np.exp(-0.66 * np.asarray(H, dtype=float))


def phi_fs(H):
    """Shear stress factor of the roughness term, 11.1 H^2.31 exp(-2.38 H + 0.11 H^2) [-]."""
    H = np.asarray(H, dtype=float)
    Hl = np.minimum(H, 7.0)
    return np.where(H < 7.0, 11.1 * Hl**2.31 * np.exp(-2.38 * Hl + 0.11 * Hl * Hl), 0.0)


def gt_integral(n, lam):
    """Greenwood-Tripp F_n(lambda) by quadrature of the Gaussian summit model [-]."""
    lam = float(lam)
    val, _ = integrate.quad(lambda s: (s - lam) ** n * math.exp(-0.5 * s * s), lam, np.inf,
                            epsabs=1e-14, epsrel=1e-11)
    return val / math.sqrt(2.0 * math.pi)


def F2(lam):
    """F_2(lambda), seed 003 Eq. 13 (0 above lambda = 2.295) [-]."""
    lam = np.asarray(lam, dtype=float)
    poly = (((((-0.0018 * lam + 0.0281) * lam - 0.1728) * lam + 0.5258) * lam - 0.8043) * lam
            + 0.5003)
    return np.where(lam <= 2.295, poly, 0.0)


@vectorize(["float64(float64)"], **_UFUNC)
def F52(lam):
    """F_5/2(lambda), seed 003 Eq. 15 (0 above lambda = 2.224) [-]."""
    if lam > 2.224:
        return 0.0
    return ((((-0.0046 * lam + 0.0574) * lam - 0.2958) * lam + 0.7844) * lam - 1.0776) * lam + 0.6167


def composite_modulus(E1, nu1, E2, nu2) -> float:
    """E' with 1/E' = (1 - nu1^2)/E1 + (1 - nu2^2)/E2, the contact modulus of Greenwood-Tripp
    (seed 003 Eq. 14 writes E for it) [Pa]."""
    return 1.0 / ((1.0 - nu1**2) / E1 + (1.0 - nu2**2) / E2)


def asperity_pressure(h, sigma, eta, beta, E_c):
    """Nominal asperity contact pressure, seed 003 Eq. 14 per unit area [Pa].

    ``p = 16 sqrt(2)/15 pi (eta beta sigma)^2 sqrt(sigma/beta) E' F_5/2(h / sigma)``.

    Parameters
    ----------
    h : float or ndarray
        Nominal gap [m].
    sigma : float
        Composite rms roughness [m].
    eta : float
        Asperity summit density [1/m^2].
    beta : float
        Asperity summit radius [m].
    E_c : float
        Composite elastic modulus E' [Pa].
    """
    return asperity_prefactor(sigma, eta, beta, E_c) * F52(np.asarray(h, dtype=float) / sigma)


def asperity_prefactor(sigma, eta, beta, E_c) -> float:
    """The factor of F_5/2(h / sigma) in :func:`asperity_pressure` [Pa]."""
    return 16.0 * math.sqrt(2.0) / 15.0 * math.pi * (eta * beta * sigma) ** 2 * math.sqrt(sigma / beta) * E_c


def contact_area_fraction(h, sigma, eta, beta):
    """Real over nominal contact area, seed 003 Eq. 12: pi^2 (eta beta sigma)^2 F_2 [-]."""
    return math.pi**2 * (eta * beta * sigma) ** 2 * F2(np.asarray(h, dtype=float) / sigma)


