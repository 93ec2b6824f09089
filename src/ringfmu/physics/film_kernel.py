"""Compiled kernels of the ring-face film (:mod:`ringfmu.physics.ring_film`) and the
asperity load (:mod:`ringfmu.physics.ring_liner`).

The film is solved up to a hundred times per ring and step (load balance of six
contacts), on a 401-node face grid; in numpy each solve is dominated by the calls, not
by the arithmetic.  These numba kernels do the same arithmetic in one pass per grid:

* :func:`direct_film`: the direct solution of ``ring_film.solve`` (flooded flux and
  meniscus from the pressure integrals, seed 000 Eq. 2-5), the pressure from the inlet
  with the Reynolds exit, load, friction and oil left.  Status FALLBACK where the
  direct solution does not apply (several valleys of the shear flux, or an exit missed
  by more than 2 % of the pressure range): the caller then searches, in numpy.
* :func:`closed_form_film`: the smooth closed form of seed 000 Eq. 3-5.
* :func:`asperity_load`: Greenwood-Tripp load over the face (seed 003 Eq. 14-15).

The equations and their derivations are documented with the numpy functions of
``ring_film``; the kernels follow them line by line.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .roughness import F52, H_MIN, phi_s, phi_x

FILM, UNTOUCHED, FALLBACK = 0, 1, 2
_JIT = dict(cache=True, nogil=True)


@njit(**_JIT)
def gap(xi, h0, width, curvature, offset, taper, rev):
    """Face gap at xi from the leading edge (``FaceProfile.gap``) [m]."""
    x = xi - 0.5 * width
    d = x - (-offset if rev else offset)
    h = h0 + curvature * d * d
    if taper != 0.0:
        above = d if rev else -d
        if above > 0.0:
            h += taper * above
    return h


@njit(**_JIT)
def _factors(h, sigma):
    """phi_x and sigma phi_s at gap h (1, 0 for smooth surfaces)."""
    if sigma > 0.0:
        H = max(h / sigma, H_MIN)
        return phi_x(H), sigma * phi_s(H)
    return 1.0, 0.0


@njit(**_JIT)
def _reduced_drop(p1, p2, alpha):
    return -math.expm1(-alpha * (p2 - p1)) / alpha if alpha != 0.0 else p2 - p1


@njit(**_JIT)
def _interp(x, xs, ys):
    """Linear interpolation on the uniform grid xs (np.interp)."""
    n = xs.shape[0]
    if x <= xs[0]:
        return ys[0]
    if x >= xs[n - 1]:
        return ys[n - 1]
    j = np.searchsorted(xs, x, side="right") - 1
    t = (x - xs[j]) / (xs[j + 1] - xs[j])
    return ys[j] + t * (ys[j + 1] - ys[j])


@njit(**_JIT)
def gas_outside(width, xi1, xi2, p_lead, p_trail):
    slope = (p_trail - p_lead) / width
    return -0.5 * slope * xi1**2 + (p_trail - p_lead) * (width - xi2) - 0.5 * slope * (width**2 - xi2**2)


@njit(**_JIT)
def _single_valley(s):
    n = s.shape[0]
    m = 0
    for j in range(1, n):
        if s[j] < s[m]:
            m = j
    for j in range(m):
        if s[j + 1] - s[j] > 0.0:
            return -1
    for j in range(m, n - 1):
        if s[j + 1] - s[j] < 0.0:
            return -1
    return m


@njit(**_JIT)
def _flooded_flux(xi, s, B, C, m, drop):
    """``ring_film._flooded_flux`` on the integrals B, C of w and w s."""
    n = xi.shape[0]
    edge = (C[n - 1] - drop) / B[n - 1]
    if C[n - 1] - s[m] * B[n - 1] - drop < 0.0:
        return edge
    g_prev = C[m] - s[m] * B[m] - drop
    if g_prev <= 0.0:
        return s[m]
    for j in range(m + 1, n):
        g = C[j] - s[j] * B[j] - drop
        if g <= 0.0:
            t = g_prev / (g_prev - g)
            return s[j - 1] + t * (s[j] - s[j - 1])
        g_prev = g
    return edge


@njit(**_JIT)
def _meniscus(xi, r, R, B, m, q1, hdot, drop, x_min):
    """``ring_film._meniscus``: the first balancing meniscus from the leading edge; NaN
    when none balances."""
    n = xi.shape[0]
    n_nodes = 0
    while n_nodes < n and xi[n_nodes] < x_min:
        n_nodes += 1
    M_prev, x_prev = 0.0, 0.0
    for j in range(n_nodes + 1):
        node = xi[j] if j < n_nodes else x_min
        level = q1 + hdot * node
        k = n - 1
        if r[m] < level:
            k = m + np.searchsorted(r[m:], level)
            if k >= n:
                k = n - 1
        k = max(k, np.searchsorted(xi, node))
        M = (R[k] - _interp(node, xi, R)) - level * (B[k] - _interp(node, xi, B)) - drop
        if j > 0 and (np.sign(M_prev) != np.sign(M) or M_prev == 0.0):
            if M_prev == 0.0:
                return x_prev
            return x_prev + M_prev / (M_prev - M) * (node - x_prev)
        M_prev, x_prev = M, node
    return math.nan


@njit(**_JIT)
def direct_film(width, curvature, offset, taper, h0, U, hdot, mu, sigma, p_lead, p_trail, h_in,
                rev, alpha, n):
    """Film of ``ring_film.solve`` by the direct inlet.  Returns (status, q1, xi1, xi2, W,
    F, h_left, scraped, p_max); status FILM, UNTOUCHED or FALLBACK."""
    nothing = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    dx = width / (n - 1)
    xi = np.empty(n)
    w = np.empty(n)
    a = np.empty(n)
    s = np.empty(n)
    for j in range(n):
        xi[j] = j * dx
    xi[n - 1] = width
    for j in range(n):
        h = gap(xi[j], h0, width, curvature, offset, taper, rev)
        px, hs = _factors(h, sigma)
        w[j] = 12.0 * mu / (px * h**3)
        a[j] = 0.5 * U * (h + hs)
        s[j] = a[j] + hdot * xi[j]
    m = _single_valley(s)
    if m < 0:
        return (FALLBACK,) + nothing
    B = np.zeros(n)
    C = np.zeros(n)
    for j in range(1, n):
        step = xi[j] - xi[j - 1]
        B[j] = B[j - 1] + 0.5 * (w[j] + w[j - 1]) * step
        C[j] = C[j - 1] + 0.5 * (w[j] * s[j] + w[j - 1] * s[j - 1]) * step
    drop = _reduced_drop(p_lead, p_trail, alpha)
    h_edge = gap(0.0, h0, width, curvature, offset, taper, rev)
    back = max(p_trail - p_lead, 0.0) * h_edge**3 / (12.0 * mu * 0.5 * width)
    q_lo = -abs(hdot) * width - back
    q_hi = 0.75 * U * h_edge + abs(hdot) * width
    q_flooded = _flooded_flux(xi, s, B, C, m, drop)
    if not q_lo <= q_flooded <= q_hi:
        q_flooded = q_hi
    supply = U * h_in
    x_min = min(max(0.5 * width + (-offset if rev else offset), 0.0), width)
    if q_flooded <= supply:
        xi1, q1 = 0.0, q_flooded
    else:
        if 2.0 * h_in <= gap(x_min, h0, width, curvature, offset, taper, rev) or x_min == 0.0:
            return (UNTOUCHED,) + nothing
        xi1 = _meniscus(xi, s, C, B, m, supply, hdot, drop, x_min)
        if math.isnan(xi1):
            return (UNTOUCHED,) + nothing
        q1 = supply
    # pressure from the inlet on its own grid (the face grid when flooded)
    p = np.empty(n)
    dp = np.empty(n)
    h_at = np.empty(n)
    x = np.empty(n)
    dx1 = (width - xi1) / (n - 1)
    for j in range(n):
        if xi1 == 0.0:
            x[j] = xi[j]
            h_at[j] = gap(x[j], h0, width, curvature, offset, taper, rev)
            w_j, a_j = w[j], a[j]
        else:
            x[j] = xi1 + j * dx1 if j < n - 1 else width
            h_at[j] = gap(x[j], h0, width, curvature, offset, taper, rev)
            px, hs = _factors(h_at[j], sigma)
            w_j, a_j = 12.0 * mu / (px * h_at[j] ** 3), 0.5 * U * (h_at[j] + hs)
        dp[j] = w_j * (a_j - (q1 - hdot * (x[j] - xi1)))
    p[0] = p_lead
    for j in range(1, n):
        p[j] = p[j - 1] + 0.5 * (dp[j] + dp[j - 1]) * (x[j] - x[j - 1])
    if alpha != 0.0:  # Barus: the reduced pressure above is the isoviscous problem's
        for j in range(n):
            arg = 1.0 - alpha * (p[j] - p_lead)
            if arg > 0.0:
                p[j] = p_lead - math.log(arg) / alpha
                dp[j] = dp[j] / arg
            else:
                p[j] = 1e30
                dp[j] = 1e30
    # Reynolds exit: the first node after the first falling one where dp turns non-negative
    k = n - 1
    first_neg = -1
    for j in range(n):
        if dp[j] < 0.0:
            first_neg = j
            break
    if first_neg >= 0:
        for j in range(first_neg, n):
            if not dp[j] < 0.0:
                k = j
                break
    p_hi, p_lo = p[0], p[0]
    for j in range(1, k + 1):
        p_hi = max(p_hi, p[j])
        p_lo = min(p_lo, p[j])
    if abs(p[k] - p_trail) > 2e-2 * (p_hi - min(p_lo, p_trail)) + 1e-9 * p_trail:
        return (FALLBACK,) + nothing
    W, F, load_prev, tau_prev = 0.0, 0.0, 0.0, 0.0
    slope = (p_trail - p_lead) / width
    for j in range(k + 1):
        load = p[j] - (p_lead + slope * x[j])
        mu_p = mu * math.exp(min(alpha * (p[j] - p_lead), 50.0)) if alpha != 0.0 else mu
        tau = mu_p * U / h_at[j] + 0.5 * h_at[j] * dp[j]
        if j > 0:
            step = x[j] - x[j - 1]
            W += 0.5 * (load + load_prev) * step
            F += 0.5 * (tau + tau_prev) * step
        load_prev, tau_prev = load, tau
    W += gas_outside(width, xi1, x[k], p_lead, p_trail)
    q_exit = q1 - hdot * (x[k] - xi1)
    h_left = q_exit / U if U > 0.0 else h_in
    return FILM, q1, xi1, x[k], W, F, h_left, supply - q1, p_hi


@njit(**_JIT)
def asperity_load(width, curvature, offset, taper, h0, sigma, prefactor, n):
    """Trapezoidal integral of the asperity pressure over the face [N/m]."""
    if h0 > 2.224 * sigma:  # F_5/2 vanishes beyond lambda = 2.224 (seed 003 Eq. 15)
        return 0.0
    dx = width / (n - 1)
    total, prev = 0.0, 0.0
    for j in range(n):
        xi = j * dx if j < n - 1 else width
        f = prefactor * F52(gap(xi, h0, width, curvature, offset, taper, False) / sigma)
        if j > 0:
            total += 0.5 * (f + prev) * (xi - (j - 1) * dx)
        prev = f
    return total


@njit(**_JIT)
def _I2(t):
    return 0.5 * t + 0.25 * math.sin(2 * t)


@njit(**_JIT)
def _I4(t):
    return 3.0 * t / 8.0 + 0.25 * math.sin(2 * t) + math.sin(4 * t) / 32.0


@njit(**_JIT)
def _exit_residual(t2, t1, hs, dp, k):
    """Pressure at t2 minus p2 (seed 000 Eq. 3-5 in theta), inlet at t1, h* = hs h0."""
    return dp + k * ((_I2(t2) - _I2(t1)) - hs * (_I4(t2) - _I4(t1)))


@njit(**_JIT)
def _residual(starved, x, c, hs, dp, k):
    """Flooded: the exit t2 = x with h* from the exit condition, inlet c; starved: the
    meniscus t1 = x, exit c."""
    if starved:
        return _exit_residual(c, x, hs, dp, k)
    return _exit_residual(x, c, 1.0 / math.cos(x) ** 2, dp, k)


@njit(**_JIT)
def _brent(starved, xa, xb, c, hs, dp, k, xtol, rtol):
    """Root of :func:`_residual` in [xa, xb], a sign change given: Brent's method as in
    scipy.optimize.brentq (its C source), which compiled code cannot call."""
    xpre, xcur = xa, xb
    fpre, fcur = _residual(starved, xpre, c, hs, dp, k), _residual(starved, xcur, c, hs, dp, k)
    xblk = fblk = spre = scur = 0.0
    if fpre == 0.0:
        return xpre
    if fcur == 0.0:
        return xcur
    for _ in range(100):
        if fpre != 0.0 and fcur != 0.0 and (fpre < 0.0) != (fcur < 0.0):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = 0.5 * (xtol + rtol * abs(xcur))
        sbis = 0.5 * (xblk - xcur)
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # secant
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # inverse quadratic
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
                spre, scur = scur, stry
            else:
                spre = scur = sbis
        else:
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0.0 else -delta)
        fcur = _residual(starved, xcur, c, hs, dp, k)
    return xcur


@njit(**_JIT)
def closed_form_film(width, curvature, offset, h0, U, mu, p_lead, p_trail, h_in, rev, alpha,
                     gl_x, gl_w):
    """``ring_film.solve_closed_form`` (seed 000 Eq. 3-5), load and shear by
    Gauss-Legendre (nodes gl_x, weights gl_w on [-1, 1]).  Returns as :func:`direct_film`."""
    b = width
    sq = math.sqrt(h0 / curvature)
    x_min = 0.5 * b + (-offset if rev else offset)
    ta, tb = math.atan((0.0 - x_min) / sq), math.atan((b - x_min) / sq)
    k = 6.0 * mu * U * sq / h0**2
    dp = -(1.0 - math.exp(-alpha * (p_trail - p_lead))) / alpha if alpha != 0.0 else p_lead - p_trail
    t1 = ta
    if tb > 1e-12 and _residual(False, 1e-12, ta, 0.0, dp, k) * _residual(False, tb, ta, 0.0, dp, k) < 0.0:
        t2 = _brent(False, 1e-12, tb, ta, 0.0, dp, k, 1e-15, 1e-13)
        hs = 1.0 / math.cos(t2) ** 2
    else:  # no rupture on the face: the film reaches the trailing edge at p2
        t2 = tb
        hs = (dp / k + _I2(tb) - _I2(ta)) / (_I4(tb) - _I4(ta))
    q = 0.5 * U * h0 * hs
    supply = U * h_in
    if q > supply:  # starved: the meniscus moves in
        hs = 2.0 * h_in / h0
        if hs <= 1.0 or (t2 >= tb and _exit_residual(tb, 0.0, hs, dp, k) > 0.0):
            return UNTOUCHED, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        t2 = min(math.atan(math.sqrt(hs - 1.0)), tb)
        t1 = 0.0
        if _residual(True, ta, t2, hs, dp, k) * _residual(True, 0.0, t2, hs, dp, k) < 0.0:
            t1 = _brent(True, ta, 0.0, t2, hs, dp, k, 1e-15, 1e-13)
        q = supply
    W, F, p_max = 0.0, 0.0, max(p_lead, p_trail)
    half, mid = 0.5 * (t2 - t1), 0.5 * (t2 + t1)
    for j in range(gl_x.shape[0]):
        th = half * gl_x[j] + mid
        wq = half * gl_w[j]
        c2 = math.cos(th) ** 2
        dx = sq / c2
        xi = sq * math.tan(th) + x_min
        h = h0 / c2
        p = p_lead + k * ((_I2(th) - _I2(t1)) - hs * (_I4(th) - _I4(t1)))
        mu_p = mu
        if alpha != 0.0:
            arg = 1.0 - alpha * (p - p_lead)
            p = p_lead - math.log(arg) / alpha if arg > 0.0 else 1e30
            mu_p = mu * math.exp(min(alpha * (p - p_lead), 50.0))
        p_max = max(p_max, p)
        W += (p - (p_lead + (p_trail - p_lead) * xi / b)) * dx * wq
        F += (mu_p * U / h + 3.0 * mu_p * U * (h - hs * h0) / h**2) * dx * wq
    xi1, xi2 = sq * math.tan(t1) + x_min, sq * math.tan(t2) + x_min
    W += gas_outside(b, xi1, xi2, p_lead, p_trail)
    return FILM, q, xi1, xi2, W, F, q / U, supply - q, p_max
