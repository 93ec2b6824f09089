"""Compiled donor-cell sub-steps of the land's oil film (:func:`ringfmu.physics.land_oil.step`).

One step of the second land takes a few to a few hundred CFL sub-steps on some 7000
cells; as numpy expressions each sub-step cost some 0.5 ms, mostly in temporaries and
calls.  This kernel does the same arithmetic (the fluxes of seed 000 Eq. 10-17 as
documented in ``land_oil``) in one pass per face set, in the same order.
"""
from __future__ import annotations

import numpy as np
from numba import njit, vectorize

OK, FLOODED = 0, 1


@vectorize(["float64(float64, float64, float64)"], nopython=True, cache=True)
def shear_factor(h, H, mu_ratio):
    """Oil flow per gas flow, seed 000 Eq. 15: (mu_g/mu_o) beta^2 (3 + beta) / (1 - beta)^3
    with beta = h / H (a compiled ufunc: numpy callers and the kernel share it)."""
    b = h / H
    return mu_ratio * b * b * (3.0 + b) / (1.0 - b) ** 3


@njit(cache=True, nogil=True)
def advance(h, qx, qy, H_c, H_f, mu_ratio, nu_oil, a_p, supply, i_supply, i_in, i_out,
            groove_open, dx, dy, dt, n_sub, beta_max):
    """``n_sub`` sub-steps of dt on the film h (ny, nx), in place.

    Returns (status, row, column, supplied, loc, gap, groove): status FLOODED with the
    first cell (row-major) whose film reaches beta_max of the channel depth after a
    sub-step (h then holds that sub-step's film), else OK; the volumes [m^3] through the
    boundaries over the sub-steps done."""
    ny, nx = h.shape
    area = dx * dy
    Fx = np.empty((ny, nx))
    Fy = np.empty((ny + 1, nx))
    scale = np.empty((ny, nx))
    inertia = -a_p / (3.0 * nu_oil)  # q = inertia * h^3, + downward
    acc_s = acc_loc = acc_gap = acc_groove = 0.0
    for _ in range(n_sub):
        h[0, i_supply] += supply * dt / area
        # x faces: face i between cells i-1 and i (periodic); the donor is upstream
        for j in range(ny):
            for i in range(nx):
                q = qx[j, i]
                donor = h[j, i - 1] if q > 0 else h[j, i]
                Fx[j, i] = shear_factor(donor, H_c[j], mu_ratio) * q * dy
        # y faces: gas shear and inertia inside; the flanks as in land_oil's docstring
        for i in range(nx):
            Fy[0, i] = 0.0
            for j in range(1, ny):
                q = qy[j, i]
                donor = h[j - 1, i] if q > 0 else h[j, i]
                gas = shear_factor(donor, H_f[j], mu_ratio) * q * dx
                lifted = h[j - 1, i] if inertia > 0 else h[j, i]
                Fy[j, i] = gas + inertia * lifted**3 * dx
            hb = h[ny - 1, i]
            q = qy[ny, i]
            gas = shear_factor(hb, H_f[ny], mu_ratio) * q * dx if q > 0 else 0.0
            thrown = 0.0
            if inertia > 0:
                share = 1.0 if i == i_out else groove_open
                thrown = share * inertia * hb**3 * dx
            Fy[ny, i] = gas + thrown
        if qy[0, i_in] < 0:  # upper flank: only reverse gas flow through the gap
            Fy[0, i_in] = shear_factor(h[0, i_in], H_f[0], mu_ratio) * qy[0, i_in] * dx
        # cap each cell's outflow at its content (h >= 0, mass conserved exactly)
        for j in range(ny):
            for i in range(nx):
                out = (max(-Fx[j, i], 0.0) + max(Fx[j, (i + 1) % nx], 0.0)
                       + max(-Fy[j, i], 0.0) + max(Fy[j + 1, i], 0.0))
                content = h[j, i] * area
                scale[j, i] = content / max(out * dt, 1e-300) if out * dt > content else 1.0
        for j in range(ny):
            for i in range(nx):
                Fx[j, i] *= scale[j, i - 1] if Fx[j, i] > 0 else scale[j, i]
        for i in range(nx):
            Fy[0, i] *= scale[0, i]
            for j in range(1, ny):
                Fy[j, i] *= scale[j - 1, i] if Fy[j, i] > 0 else scale[j, i]
            Fy[ny, i] *= scale[ny - 1, i]
        top = bottom = 0.0
        for i in range(nx):
            top += Fy[0, i]
            bottom += Fy[ny, i]
        for j in range(ny):
            for i in range(nx):
                div = (Fx[j, (i + 1) % nx] - Fx[j, i]) + (Fy[j + 1, i] - Fy[j, i])
                h[j, i] = max(h[j, i] - dt * div / area, 0.0)  # round-off below zero only
        gap = Fy[ny, i_out] * dt
        acc_s += supply * dt
        acc_loc += -top * dt
        acc_gap += gap
        acc_groove += bottom * dt - gap
        for j in range(ny):
            limit = beta_max * H_c[j]
            for i in range(nx):
                if h[j, i] >= limit:
                    return FLOODED, j, i, acc_s, acc_loc, acc_gap, acc_groove
    return OK, -1, -1, acc_s, acc_loc, acc_gap, acc_groove
