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
    d = 1.0 - b
    return mu_ratio * b * b * (3.0 + b) / (d * d * d)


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
        for j in range(ny):
            # x faces: face i between cells i-1 and i (periodic); the donor is upstream
            Hc = H_c[j]
            for i in range(nx):
                q = qx[j, i]
                donor = (h[j, i - 1] if i > 0 else h[j, nx - 1]) if q > 0 else h[j, i]
                Fx[j, i] = shear_factor(donor, Hc, mu_ratio) * q * dy
            # y face above row j: the upper flank (j = 0) takes oil only through the gap
            # with reverse gas flow; inside, gas shear and inertia from the upstream row
            if j == 0:
                for i in range(nx):
                    Fy[0, i] = 0.0
                if qy[0, i_in] < 0:
                    Fy[0, i_in] = shear_factor(h[0, i_in], H_f[0], mu_ratio) * qy[0, i_in] * dx
            else:
                Hf = H_f[j]
                for i in range(nx):
                    q = qy[j, i]
                    donor = h[j - 1, i] if q > 0 else h[j, i]
                    lifted = h[j - 1, i] if inertia > 0 else h[j, i]
                    Fy[j, i] = (shear_factor(donor, Hf, mu_ratio) * q * dx
                                + inertia * lifted * lifted * lifted * dx)
        # lower flank: gas into the groove / the gap, inertia at the gap and the open flank
        Hf = H_f[ny]
        for i in range(nx):
            hb = h[ny - 1, i]
            q = qy[ny, i]
            gas = shear_factor(hb, Hf, mu_ratio) * q * dx if q > 0 else 0.0
            thrown = 0.0
            if inertia > 0:
                thrown = (1.0 if i == i_out else groove_open) * inertia * hb * hb * hb * dx
            Fy[ny, i] = gas + thrown
        # cap each cell's outflow at its content (h >= 0, mass conserved exactly)
        for j in range(ny):
            for i in range(nx):
                right = Fx[j, i + 1] if i < nx - 1 else Fx[j, 0]
                out = (max(-Fx[j, i], 0.0) + max(right, 0.0)
                       + max(-Fy[j, i], 0.0) + max(Fy[j + 1, i], 0.0))
                content = h[j, i] * area
                scale[j, i] = content / max(out * dt, 1e-300) if out * dt > content else 1.0
        for j in range(ny):
            for i in range(nx):
                if Fx[j, i] > 0:
                    Fx[j, i] *= scale[j, i - 1] if i > 0 else scale[j, nx - 1]
                else:
                    Fx[j, i] *= scale[j, i]
        top = bottom = 0.0
        for i in range(nx):
            Fy[0, i] *= scale[0, i]
            top += Fy[0, i]
            for j in range(1, ny):
                Fy[j, i] *= scale[j - 1, i] if Fy[j, i] > 0 else scale[j, i]
            Fy[ny, i] *= scale[ny - 1, i]
            bottom += Fy[ny, i]
        flooded = -1
        for j in range(ny):
            limit = beta_max * H_c[j]
            for i in range(nx):
                right = Fx[j, i + 1] if i < nx - 1 else Fx[j, 0]
                div = (right - Fx[j, i]) + (Fy[j + 1, i] - Fy[j, i])
                v = max(h[j, i] - dt * div / area, 0.0)  # round-off below zero only
                h[j, i] = v
                if v >= limit and flooded < 0:
                    flooded = j * nx + i
        gap = Fy[ny, i_out] * dt
        acc_s += supply * dt
        acc_loc += -top * dt
        acc_gap += gap
        acc_groove += bottom * dt - gap
        if flooded >= 0:
            return FLOODED, flooded // nx, flooded % nx, acc_s, acc_loc, acc_gap, acc_groove
    return OK, -1, -1, acc_s, acc_loc, acc_gap, acc_groove
