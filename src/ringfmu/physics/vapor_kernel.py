"""Compiled step of the liner film's evaporation (:func:`ringfmu.physics.liner_vapor.
vapor_step`): the rings lay fresh oil where they pass, the open film evaporates (seed 000
Eq. 19-24 through the nodes' transfer coefficients).  Some thirty numpy calls on a few
hundred values each cost more in calls than in arithmetic.
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def evaporate_node(mass, coefficients, M, h_over_p_dt, out):
    """One step's evaporation of a node's film ``mass`` (n_species,), at most all of it,
    in place (seed 000 Eq. 22: mdot_i = (h / p) chi_i C_i, C from
    ``liner_vapor.transfer_coefficients``); the removed masses per area are added to
    ``out``."""
    total = 0.0
    for i in range(mass.shape[0]):
        total += mass[i] / M[i]
    if not total > 0.0:
        return
    for i in range(mass.shape[0]):
        removed = min(h_over_p_dt * (mass[i] / M[i] / total) * coefficients[i], mass[i])
        mass[i] -= removed
        out[i] += removed


@njit(cache=True, nogil=True)
def advance(below, dry, laid, taken, evap_below, evap_dry, z, n_dry, n_open, fresh, h_below, h_dry,
            lo, hi, z_ocr, in_vortex, coefficients, M, h_over_p_dt, area_z):
    """One step on the film arrays and the accounts, in place (see ``vapor_step``).

    below (n_z, n_s), dry (n_phi, n_dry, n_s) [kg/m^2]; laid, taken, evap_* (n_s,) [kg];
    z node centres [m] (the first n_dry the dry region, the first n_open above the top
    ring: open to the gas); lo, hi the top ring's travel [m]; in_vortex (n_phi,) the
    sectors of its gap vortex; coefficients (n_z, n_s) and M (n_s,) as
    ``transfer_coefficients`` and the molar masses; area_z the band area of a node [m^2].
    """
    n_z, n_s = below.shape
    n_phi = dry.shape[0]
    # the oil control ring passes [lo + z_ocr, hi + z_ocr]: fresh film below the dry region
    for k in range(n_dry, n_z):
        if lo + z_ocr <= z[k] < hi + z_ocr:
            for i in range(n_s):
                new = h_below[k] * fresh[i]
                taken[i] += below[k, i] * area_z
                laid[i] += new * area_z
                below[k, i] = new
    # the top ring passes [lo, hi]: in the dry region it leaves oil only in its gap vortex
    sector_area = area_z / n_phi
    if h_dry > 0.0:
        for k in range(n_dry):
            if lo <= z[k] < hi:
                for j in range(n_phi):
                    if in_vortex[j]:
                        for i in range(n_s):
                            taken[i] += dry[j, k, i] * sector_area
                            dry[j, k, i] = h_dry * fresh[i]
                            laid[i] += h_dry * fresh[i] * sector_area
    # the open film evaporates
    out = np.zeros(n_s)
    for k in range(n_dry, n_open):
        evaporate_node(below[k], coefficients[k], M, h_over_p_dt, out)
    for i in range(n_s):
        evap_below[i] += out[i] * area_z
        out[i] = 0.0
    for j in range(n_phi):
        for k in range(min(n_open, n_dry)):
            evaporate_node(dry[j, k], coefficients[k], M, h_over_p_dt, out)
    for i in range(n_s):
        evap_dry[i] += out[i] * area_z / n_phi


@njit(cache=True, nogil=True)
def film_mass(below, dry, area_z):
    """Oil on the liner per species [kg] (see ``liner_vapor.film_mass``)."""
    n_s = below.shape[1]
    out = np.zeros(n_s)
    for k in range(below.shape[0]):
        for i in range(n_s):
            out[i] += below[k, i]
    sectors = np.zeros(n_s)
    for j in range(dry.shape[0]):
        for k in range(dry.shape[1]):
            for i in range(n_s):
                sectors[i] += dry[j, k, i]
    for i in range(n_s):
        out[i] = out[i] * area_z + sectors[i] * area_z / dry.shape[0]
    return out
