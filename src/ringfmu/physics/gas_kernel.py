"""Compiled kernel of the gas network's orifice flows (:meth:`ringfmu.physics.
gas_network.GasNetwork.flows`): vessel pressures, flank residual areas (seed 001 Eq. 3)
and the signed orifice flows (seed 001 Eq. 1, :mod:`.orifice`), and the isothermal
vessels' mass balance integrated over a step by the compiled SDIRK2 of
:mod:`.stiff_kernel`.  The implicit integrator evaluates the flows some hundred times
per step; as numpy calls on eleven orifices each evaluation cost some 40 us, almost all
of it call overhead.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .orifice import R_GAS, signed_flow
from .stiff_kernel import sdirk_for


@njit(cache=True, nogil=True, error_model="numpy")
def flows(m, T, V, p_cyl, p_cc, T_cyl, fixed, residual0, eps_over_ref, kappa, frm, to, above,
          below, upper, lower):
    """Orifice flows [kg/s], + toward the crankcase.

    m, T, V : vessel masses, temperatures and volumes; p_cyl, p_cc, T_cyl : boundaries;
    fixed : Cd A of every orifice without the residual areas; residual0 : residual Cd A
    per ring; eps_over_ref : f_eps / (50 bar); kappa; frm, to : vessel indices of each
    orifice (cylinder n, crankcase n + 1); above, below : vessels around each ring;
    upper, lower : its flank orifices.
    """
    n = m.shape[0]
    p = np.empty(n + 2)
    T_all = np.empty(n + 2)
    for k in range(n):
        p[k] = m[k] * R_GAS * T[k] / V[k]
        T_all[k] = T[k]
    p[n], p[n + 1] = p_cyl, p_cc
    T_all[n], T_all[n + 1] = T_cyl, T[n - 1]
    area = fixed.copy()
    for r in range(above.shape[0]):
        net = p[above[r]] - p[below[r]]  # gas load pressing the ring onto its lower flank
        area[lower[r]] += residual0[r] * math.exp(-max(net, 0.0) * eps_over_ref)
        area[upper[r]] += residual0[r] * math.exp(-max(-net, 0.0) * eps_over_ref)
    mdot = np.empty(fixed.shape[0])
    for j in range(fixed.shape[0]):
        a, b = frm[j], to[j]
        mdot[j] = signed_flow(area[j], p[a], T_all[a], p[b], T_all[b], kappa)
    return mdot


@njit(cache=True, nogil=True, error_model="numpy")
def mass_rhs(m, s, args):
    """d m / dt of isothermal vessels at the fraction s of the step, and the quadratures
    (mass from the cylinder, into the crankcase); args: (T, V, p_cyl at the step's start
    and end, then :func:`flows`' arguments from p_cc on, the incidence matrix, the
    orifices into the crankcase)."""
    (T, V, p_cyl0, p_cyl1, p_cc, T_cyl, fixed, residual0, eps_over_ref, kappa, frm, to, above,
     below, upper, lower, inc, into_cc) = args
    # Newton trial states may leave the physical range; the integrator rejects them
    mdot = flows(np.maximum(m, 1e-30), T, V, p_cyl0 + (p_cyl1 - p_cyl0) * s, p_cc, T_cyl, fixed,
                 residual0, eps_over_ref, kappa, frm, to, above, below, upper, lower)
    dm = np.zeros(m.shape[0])
    into = 0.0
    for j in range(mdot.shape[0]):
        for k in range(m.shape[0]):
            dm[k] += inc[k, j] * mdot[j]
        into += mdot[j] * into_cc[j]
    return dm, np.array([mdot[0], into])


_integrate = sdirk_for(mass_rhs)


@njit(cache=True, nogil=True, error_model="numpy")
def integrate_masses(m0, H, h0, atol, rtol, max_substeps, args):
    """One step of the isothermal vessels (``stiff_kernel.sdirk_for`` of :func:`mass_rhs`).

    Called from Python through this module-level function: numba's disk cache keys a
    closure on its pickled cells, which differ from process to process, so the factory's
    function is cached only as part of a caller without closure."""
    return _integrate(m0, H, h0, atol, rtol, max_substeps, args)
