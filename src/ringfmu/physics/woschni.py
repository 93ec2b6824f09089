"""Woschni in-cylinder heat transfer (seed 000 Eq. 18 with Woschni's gas velocity).

Woschni, G. (1967), SAE 670931: ``h = 3.26 B^-0.2 p^0.8 T^-0.55 w^0.8`` with p in kPa,
and the characteristic gas velocity ``w = C1 c_m + C2 (V_d T_r / (p_r V_r)) (p - p_mot)``.
Constants from the same paper (no swirl): C1 = 6.18 during gas exchange, 2.28 otherwise;
C2 = 3.24e-3 m/(s K) for direct-injection combustion and expansion, 0 otherwise.
"""
from __future__ import annotations

import numpy as np

C1_GAS_EXCHANGE = 6.18
C1_CLOSED = 2.28
C2_DI = 3.24e-3


def heat_transfer_coefficient(bore, p, T, w):
    """Convective heat transfer coefficient, seed 000 Eq. 18 (Woschni).

    Parameters
    ----------
    bore : float
        Cylinder bore [m].
    p : float or ndarray
        Cylinder pressure [Pa].
    T : float or ndarray
        Gas temperature [K].
    w : float or ndarray
        Characteristic gas velocity [m/s].

    Returns
    -------
    h : float or ndarray
        Heat transfer coefficient [W/(m^2 K)].
    """
    return 3.26 * bore**-0.2 * (p * 1e-3) ** 0.8 * T**-0.55 * w**0.8


def gas_velocity(c_m, closed, burning, swept_volume, T_r, p_r, V_r, p, p_mot):
    """Woschni's characteristic gas velocity.

    Parameters
    ----------
    c_m : float
        Mean piston speed, 2 * stroke * revolutions per second [m/s].
    closed : bool or ndarray
        True while both valves are closed (compression, combustion, expansion).
    burning : bool or ndarray
        True from the start of combustion to exhaust valve opening.
    swept_volume : float
        Swept volume [m^3].
    T_r, p_r, V_r : float
        Reference state at inlet valve closing [K], [Pa], [m^3].
    p, p_mot : float or ndarray
        Firing and motored cylinder pressure [Pa].

    Returns
    -------
    w : float or ndarray
        Gas velocity [m/s].
    """
    c1 = np.where(closed, C1_CLOSED, C1_GAS_EXCHANGE)
    c2 = np.where(burning, C2_DI, 0.0)
    return c1 * c_m + c2 * swept_volume * T_r / (p_r * V_r) * np.maximum(p - p_mot, 0.0)
