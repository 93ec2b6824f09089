"""Compressible isentropic flow through an orifice, both directions, subsonic and choked.

Seed 001 Eq. 1 (Saint-Venant / Wantzel): for an upstream state (p_u, T_u) and a
downstream pressure p_d with r = p_d / p_u,

    mdot = Cd A p_u sqrt(2 / (R T_u)) sqrt(k/(k-1) (r^(2/k) - r^((k+1)/k))),

and for r below the critical ratio r* = (2/(k+1))^(k/(k-1)) the flow is choked at its
value at r* (seed 003 Eq. 16-17 give the choked branch in the same form; the text of
Eq. 17 states its two conditions the wrong way round, and its subsonic branch is a
fit, so the exact form above is used).

Near r = 1 the isentropic law has an infinite slope d(mdot)/d(p_d); the flow in ring
crevices is viscous there anyway, so for 1 - r < ``R_LINEAR`` the flow is continued
linearly in (p_u - p_d), matching value at the joint.  This touches only pressure
differences below 0.1 % and keeps the implicit integration's Newton steps regular.
"""
from __future__ import annotations

import math

from numba import vectorize

R_GAS = 287.05
R_LINEAR = 1e-3


# compiled ufuncs: the same code serves numpy callers and the gas network's kernel
_UFUNC = dict(nopython=True, cache=True)


@vectorize(["float64(float64, float64)"], **_UFUNC)
def flow_function(r, kappa):
    """Dimensionless flow function psi(r) of seed 001 Eq. 1, choked below r*.

    Parameters
    ----------
    r : ndarray
        Pressure ratio p_down / p_up in (0, 1] [-].
    kappa : float
        Ratio of specific heats [-].

    Returns
    -------
    psi : ndarray
        sqrt(2 k/(k-1) (r^(2/k) - r^((k+1)/k))), with the linear continuation near 1 [-].
    """
    r_crit = (2.0 / (kappa + 1.0)) ** (kappa / (kappa - 1.0))
    r_lin = 1.0 - R_LINEAR
    rr = min(max(r, r_crit), r_lin)
    psi = math.sqrt(2.0 * kappa / (kappa - 1.0) * (rr ** (2.0 / kappa) - rr ** ((kappa + 1.0) / kappa)))
    return psi * (1.0 - r) / R_LINEAR if r > r_lin else psi


@vectorize(["float64(float64, float64, float64, float64, float64, float64)"], **_UFUNC)
def signed_flow(cd_area, p_a, T_a, p_b, T_b, kappa):
    """:func:`mass_flow` with all arguments given (a ufunc)."""
    if p_a >= p_b:
        return cd_area * p_a / math.sqrt(R_GAS * T_a) * flow_function(p_b / p_a, kappa)
    return -cd_area * p_b / math.sqrt(R_GAS * T_b) * flow_function(p_a / p_b, kappa)


def mass_flow(cd_area, p_a, T_a, p_b, T_b, kappa=1.35):
    """Signed mass flow from side a to side b (negative when b is upstream).

    Parameters
    ----------
    cd_area : float or ndarray
        Discharge coefficient times geometric area [m^2].
    p_a, p_b : float or ndarray
        Pressures on both sides [Pa].
    T_a, T_b : float or ndarray
        Gas temperatures on both sides; the upstream one is used [K].
    kappa : float
        Ratio of specific heats [-].

    Returns
    -------
    mdot : float or ndarray
        Mass flow a -> b [kg/s].
    """
    return signed_flow(cd_area, p_a, T_a, p_b, T_b, kappa)
