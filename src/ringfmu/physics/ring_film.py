"""Oil film between a ring face and the liner: average Reynolds equation, one dimension.

Patir-Cheng average Reynolds equation with the squeeze term (seed 001 Eq. 4, seed 002
Eq. 1, seed 004 Eq. 4) in the ring frame, the liner sliding at U along the face
coordinate xi (from the leading edge, where the liner's oil arrives):

    q(xi) = -phi_x h^3 / (12 mu) dp/dxi + U (h + sigma phi_s) / 2,   dq/dxi = -dh0/dt,

so q is linear in xi and dp/dxi follows pointwise; the pressure is its integral.  The
wetted region [xi1, xi2] ends with the Reynolds exit condition, p = p2 and dp/dxi = 0
at xi2.  Its inlet is the leading edge when the oil in front suffices (flooded; the
excess is scraped and accumulates in front of the ring), or the meniscus where the
arriving flux U h_in is exactly what the gap takes (partially flooded, seed 000 Eq. 2-5
and Fig. 7-8, seed 002 §3.5).  Mass balance: oil arriving = oil passing (left on the
liner, h_left = q / U) + oil scraped.

For a smooth parabolic face, flooded, without squeeze, the closed form of seed 000
Eq. 3 (substitution x = sqrt(h0/a) tan theta) is :func:`parabolic_exit`; the numerical
solve must agree with it (tests).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from . import roughness

N_GRID = 401


@dataclass(frozen=True)
class FaceProfile:
    """Barrel (parabolic) ring face with offset.

    Parameters
    ----------
    width : float
        Axial width b of the running face [m].
    curvature : float
        Parabolic coefficient a of h = h0 + a (x - x_min)^2 [1/m].
    offset : float
        Position of the profile minimum from the face centre toward the crankcase [m].
    taper : float
        Slope by which the face recedes above its minimum (taper-faced rings) [-].
    """

    width: float
    curvature: float
    offset: float = 0.0
    taper: float = 0.0

    def gap(self, xi, h0, reverse=False):
        """Gap at face coordinate xi from the leading edge [m]; ``reverse`` when the
        leading edge is the lower (crankcase-side) edge."""
        x = xi - 0.5 * self.width  # from the centre, toward the trailing edge
        x_min = -self.offset if reverse else self.offset
        h = h0 + self.curvature * (x - x_min) ** 2
        if self.taper:
            above = (x - x_min) if reverse else (x_min - x)  # distance above the minimum
            h = h + self.taper * np.maximum(above, 0.0)
        return h


@dataclass
class FilmSolution:
    """Per unit circumference: flux q [m^2/s] (ring frame), wetted region xi1..xi2 [m],
    hydrodynamic load above the linear gas pressure W [N/m], viscous friction on the
    ring in the liner's direction F [N/m], oil left on the liner h_left [m], scraped
    flux [m^2/s], peak film pressure [Pa]."""

    q: float
    xi1: float
    xi2: float
    W: float
    F: float
    h_left: float
    scraped: float
    p_max: float


def _gap_and_factors(profile, xi, h0, sigma, reverse):
    """Gap h, pressure flow factor phi_x and sigma phi_s at the face nodes xi."""
    h = profile.gap(xi, h0, reverse)
    if sigma > 0.0:
        H = np.maximum(h / sigma, roughness.H_MIN)
        return h, roughness.phi_x(H), sigma * roughness.phi_s(H)
    return h, 1.0, 0.0


def _pressure(profile, h0, U, hdot, mu, sigma, p1, xi1, q1, reverse, alpha=0.0, n=N_GRID):
    xi = np.linspace(xi1, profile.width, n)
    h, px, hs = _gap_and_factors(profile, xi, h0, sigma, reverse)
    q = q1 - hdot * (xi - xi1)
    dp = 12.0 * mu * (0.5 * U * (h + hs) - q) / (px * h**3)
    p = p1 + np.concatenate([[0.0], np.cumsum(0.5 * (dp[1:] + dp[:-1]) * np.diff(xi))])
    if alpha:  # Barus viscosity: p above is the reduced pressure of the isoviscous problem
        p, dp = _barus(p, dp, p1, alpha)
    return xi, h, dp, p


def _barus(p_iso, dp_iso, p1, alpha):
    """Real pressure and gradient from the reduced (isoviscous) ones for mu = mu1 e^(alpha (p - p1))."""
    arg = 1.0 - alpha * (p_iso - p1)
    # beyond 1/alpha the viscosity locks: a trial flux of the root search gets a huge pressure
    ok = arg > 0.0
    safe = np.where(ok, arg, 1.0)
    return np.where(ok, p1 - np.log(safe) / alpha, 1e30), np.where(ok, dp_iso / safe, 1e30)


def _exit(xi, dp, p):
    """Reynolds exit: first point after the pressure peak where dp/dxi turns positive
    again (the film ruptures), else the trailing edge."""
    neg = dp < 0.0
    if not neg.any():
        return len(xi) - 1
    first_neg = int(np.argmax(neg))
    after = np.flatnonzero(~neg[first_neg:])
    return first_neg + int(after[0]) if after.size else len(xi) - 1


def _mismatch(profile, h0, U, hdot, mu, sigma, p1, p2, xi1, q1, reverse, alpha=0.0):
    xi, h, dp, p = _pressure(profile, h0, U, hdot, mu, sigma, p1, xi1, q1, reverse, alpha)
    k = _exit(xi, dp, p)
    return p[k] - p2, (xi, h, dp, p, k)


def _face_grid(profile, h0, U, mu, sigma, reverse, n=N_GRID):
    """Over the whole face: nodes xi, the pressure-flow resistance w = 12 mu / (phi_x h^3)
    and the shear flux a = U (h + sigma phi_s) / 2, so that dp/dxi = w (a - q)."""
    xi = np.linspace(0.0, profile.width, n)
    h, px, hs = _gap_and_factors(profile, xi, h0, sigma, reverse)
    return xi, 12.0 * mu / (px * h**3), 0.5 * U * (h + hs)


def _reduced_drop(p1, p2, alpha):
    """p2 - p1 in the reduced pressure of Barus' law (the isoviscous problem's)."""
    return -math.expm1(-alpha * (p2 - p1)) / alpha if alpha else p2 - p1


def _cumtrapz(f, xi):
    return np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(xi))])


def _single_valley(s):
    """Index of the minimum of s when s falls to it and rises after it, else None."""
    m = int(np.argmin(s))
    return m if (np.diff(s[:m + 1]) <= 0.0).all() and (np.diff(s[m:]) >= 0.0).all() else None


def _flooded_flux(xi, w, a, hdot, drop):
    """Flux of the flooded film (inlet at the leading edge) without a root search.

    With q(xi) = q1 - hdot xi, dp/dxi = w (s - q1), s = a + hdot xi: the pressure is
    C(xi) - q1 B(xi) (C, B the integrals of w s and w), linear in q1.  Where s has a
    single valley the Reynolds exit lies on its rising side, at the node where s = q1,
    so the exit condition p = p2 there reads G_j = C_j - s_j B_j - drop = 0, G falling
    along the rising side; between nodes it is interpolated.  A film without rupture
    reaches the trailing edge: q1 = (C_L - drop) / B_L.  None where s has several
    valleys (the caller then searches)."""
    s = a + hdot * xi
    m = _single_valley(s)
    if m is None:
        return None
    B, C = _cumtrapz(w, xi), _cumtrapz(w * s, xi)
    edge = (C[-1] - drop) / B[-1]
    if C[-1] - s[m] * B[-1] - drop < 0.0:  # not even the valley flux builds up p2
        return edge
    G = C[m:] - s[m:] * B[m:] - drop
    if G[0] <= 0.0:
        return float(s[m])
    j = int(np.argmax(G <= 0.0))
    if G[j] > 0.0:  # the exit lies beyond the trailing edge
        return edge
    t = G[j - 1] / (G[j - 1] - G[j])
    return float(s[m + j - 1] + t * (s[m + j] - s[m + j - 1]))


def _meniscus(xi, w, a, hdot, q1, drop, x_min):
    """Meniscus xi1 of the partially flooded film taking the flux q1 at its inlet.

    With q(xi) = q1 - hdot (xi - xi1), dp/dxi = w (r - L), r = a + hdot xi and the level
    L = q1 + hdot xi1; the exit is the first node after the valley of r where r >= L
    (else the trailing edge), so p(exit) - p2 = R_k - R(xi1) - L (B_k - B(xi1)) - drop
    with R, B the integrals of w r and w.  Evaluated for every node up to the profile
    minimum; the first sign change from the leading edge, interpolated between nodes.
    NaN when no position balances; None where r has several valleys (the caller then
    searches)."""
    r = a + hdot * xi
    m = _single_valley(r)
    if m is None:
        return None
    R, B = _cumtrapz(w * r, xi), _cumtrapz(w, xi)
    nodes = np.append(xi[xi < x_min], x_min)
    level = q1 + hdot * nodes
    k = m + np.searchsorted(r[m:], level)  # first rising node with r >= L
    k = np.where((r[m] < level) & (k < len(xi)), k, len(xi) - 1)
    k = np.maximum(k, np.searchsorted(xi, nodes))  # the exit lies behind the meniscus
    M = (R[k] - np.interp(nodes, xi, R)) - level * (B[k] - np.interp(nodes, xi, B)) - drop
    change = np.flatnonzero((np.sign(M[:-1]) != np.sign(M[1:])) | (M[:-1] == 0.0))
    if not change.size:
        return math.nan
    j = int(change[0])
    if M[j] == 0.0:
        return float(nodes[j])
    return float(nodes[j] + M[j] / (M[j] - M[j + 1]) * (nodes[j + 1] - nodes[j]))

UNTOUCHED = "untouched"  # the liner's oil passes the face without a film


def _inlet(args, h_in, rev, alpha, direct):
    """Inlet position xi1 and flux q1 of the film, or UNTOUCHED.  ``direct``: from the
    pressure integrals on the face grid (:func:`_flooded_flux`, :func:`_meniscus`);
    otherwise, or where those do not apply, by root search on the exit mismatch."""
    profile, h0, U, hdot, mu, sigma, p_lead, p_trail = args
    # flooded inlet: the flux the gap takes with its inlet at the leading edge
    h_edge = profile.gap(0.0, h0, rev)
    # squeeze, or a higher gas pressure behind the face, can push oil out backwards at the
    # inlet: the flux may be negative there (bounded by Poiseuille flow through the edge gap)
    back = max(p_trail - p_lead, 0.0) * h_edge**3 / (12.0 * mu * 0.5 * profile.width)
    q_lo = -abs(hdot) * profile.width - back
    q_hi = 0.75 * U * h_edge + abs(hdot) * profile.width
    face = _face_grid(profile, h0, U, mu, sigma, rev) if direct else None
    drop = _reduced_drop(p_lead, p_trail, alpha)
    q_flooded = _flooded_flux(*face, hdot, drop) if direct else None
    if q_flooded is None:
        if direct:
            return None
        f = lambda q1: _mismatch(*args, 0.0, q1, rev, alpha)[0]
        f_lo, f_hi = f(q_lo), f(q_hi)
        q_flooded = (brentq(f, q_lo, q_hi, xtol=1e-20, rtol=1e-10)
                     if np.sign(f_lo) != np.sign(f_hi) else q_hi)
    elif not q_lo <= q_flooded <= q_hi:
        q_flooded = q_hi
    supply = U * h_in
    x_min = min(max(0.5 * profile.width + (-profile.offset if rev else profile.offset), 0.0),
                profile.width)
    if q_flooded <= supply:
        return 0.0, q_flooded
    if 2.0 * h_in <= profile.gap(x_min, h0, rev) or x_min == 0.0:
        return UNTOUCHED  # the liner's oil is thinner than half the gap
    # partially flooded: the meniscus moves in until the gap takes just the supply
    if direct:
        xi1 = _meniscus(*face, hdot, supply, drop, x_min)
        return None if xi1 is None else UNTOUCHED if math.isnan(xi1) else (xi1, supply)
    g = lambda x1: _mismatch(*args, x1, supply, rev, alpha)[0]
    xs = np.linspace(0.0, x_min, 17)
    gs = [g(x) for x in xs]
    change = [j for j in range(16) if np.sign(gs[j]) != np.sign(gs[j + 1]) or gs[j] == 0.0]
    if not change:  # no meniscus position balances
        return UNTOUCHED
    j = change[0]
    return brentq(g, xs[j], xs[j + 1], xtol=1e-15, rtol=1e-12), supply


def solve(profile: FaceProfile, h0: float, U: float, mu: float, p_lead: float, p_trail: float,
          h_in: float, hdot: float = 0.0, sigma: float = 0.0, reverse: bool = False,
          alpha: float = 0.0) -> FilmSolution:
    """Steady (plus squeeze) film of a ring face.

    Parameters
    ----------
    profile : FaceProfile
        Ring face.
    h0 : float
        Minimum gap [m], > 0.
    U : float
        Speed of the liner relative to the ring along the face, from the leading edge
        (> 0) [m/s].  The caller mirrors the face for the other direction.
    mu : float
        Viscosity [Pa s].
    p_lead, p_trail : float
        Gas pressures at the leading and trailing edge [Pa].
    h_in : float
        Oil on the liner arriving at the leading edge (film thickness) [m].
    hdot : float
        d h0 / dt, negative when the ring approaches the liner [m/s].
    sigma : float
        Composite roughness; 0 for smooth surfaces (no flow factors) [m].
    reverse : bool
        The leading edge is the lower (crankcase-side) edge of the face.
    alpha : float
        Pressure-viscosity coefficient of Barus' law, mu the viscosity at p_lead [1/Pa].

    Returns
    -------
    FilmSolution
    """
    if not (h0 > 0.0 and U >= 0.0 and mu > 0.0):
        raise ValueError(f"film needs h0 > 0, U >= 0, mu > 0; got h0 = {h0:g}, U = {U:g}, mu = {mu:g}")
    rev = reverse
    args = (profile, h0, U, hdot, mu, sigma, p_lead, p_trail)
    supply = U * h_in
    inlet = _inlet(args, h_in, rev, alpha, direct=True)
    if inlet is not None and inlet is not UNTOUCHED:
        mismatch, arrays = _mismatch(*args, *inlet, rev, alpha)
        p = arrays[3][:arrays[4] + 1]
        # the direct solution is exact to the grid; far off, the film is one it does not cover
        if abs(mismatch) > 2e-2 * (p.max() - min(p.min(), p_trail)) + 1e-9 * p_trail:
            inlet = None
    if inlet is None:
        inlet = _inlet(args, h_in, rev, alpha, direct=False)
        if inlet is not UNTOUCHED:
            arrays = _mismatch(*args, *inlet, rev, alpha)[1]
    if inlet is UNTOUCHED:  # the liner's oil passes the face without forming a film
        return FilmSolution(q=supply, xi1=profile.width, xi2=profile.width, W=0.0, F=0.0,
                            h_left=h_in, scraped=0.0, p_max=max(p_lead, p_trail))
    xi1, q1 = inlet
    xi, h, dp, p, k = arrays
    xi, h, dp, p = xi[:k + 1], h[:k + 1], dp[:k + 1], p[:k + 1]
    # load above the gas pressure, varying linearly over the face from p_lead to p_trail
    lin = p_lead + (p_trail - p_lead) * xi / profile.width
    W = float(np.trapezoid(p - lin, xi)) + _gas_outside(profile, xi1, xi[-1], p_lead, p_trail)
    mu_p = mu * np.exp(np.minimum(alpha * (p - p_lead), 50.0)) if alpha else mu  # lock: capped
    tau = mu_p * U / h + 0.5 * h * dp  # shear on the ring surface in the liner direction
    F = float(np.trapezoid(tau, xi))
    q_exit = q1 - hdot * (xi[-1] - xi1)
    return FilmSolution(q=q1, xi1=xi1, xi2=float(xi[-1]), W=W, F=F,
                        h_left=q_exit / U if U > 0.0 else h_in,
                        scraped=supply - q1, p_max=float(p.max()))


#: above this h0 / sigma the flow factors differ from 1 by < 3 %: the smooth closed form serves
SMOOTH_H = 6.0


def solve_sliding(profile: FaceProfile, h0: float, U_down: float, mu: float, p_top: float,
                  p_bottom: float, h_in: float, hdot: float = 0.0, sigma: float = 0.0,
                  alpha: float = 0.0):
    """Film for a liner sliding at U_down relative to the ring, + toward the crankcase
    (the piston moving up): the oil then arrives at the upper edge.  Returns the
    FilmSolution with F signed as the friction on the ring, + toward the crankcase.

    The closed form of seed 000 Eq. 3-5 (:func:`solve_closed_form`) serves where it
    applies: no squeeze and h0 > SMOOTH_H sigma; elsewhere the numerical solve.
    """
    down = U_down >= 0.0
    args = (profile, h0, abs(U_down), mu, p_top if down else p_bottom,
            p_bottom if down else p_top, h_in)
    if hdot == 0.0 and U_down != 0.0 and h0 > SMOOTH_H * sigma and not profile.taper:
        sol = solve_closed_form(*args, reverse=not down, alpha=alpha)
    else:
        sol = solve(*args, hdot, sigma, reverse=not down, alpha=alpha)
    sol.F = sol.F if down else -sol.F
    return sol


_GL_X, _GL_W = np.polynomial.legendre.leggauss(24)


def _I2(t):
    return 0.5 * t + 0.25 * np.sin(2 * t)


def _I4(t):
    return 3.0 * t / 8.0 + 0.25 * np.sin(2 * t) + np.sin(4 * t) / 32.0


def solve_closed_form(profile: FaceProfile, h0: float, U: float, mu: float, p_lead: float,
                      p_trail: float, h_in: float, reverse: bool = False,
                      alpha: float = 0.0) -> FilmSolution:
    """Smooth parabolic film in closed form (seed 000 Eq. 3-5), flooded or starved.

    With x = s tan(theta), s = sqrt(h0/a), h = h0 sec^2(theta):
    p(theta) = p1 + 6 mu U s [(I2(t) - I2(t1)) / h0^2 - h* (I4(t) - I4(t1)) / h0^3],
    I2 = t/2 + sin(2t)/4, I4 = 3t/8 + sin(2t)/4 + sin(4t)/32, h* = 2 q / U.  Flooded:
    t1 at the leading edge, the Reynolds exit t2 where sec^2(t2) = h*/h0 and p = p2
    (seed 000 Eq. 3 with the pressure difference as its P-bar); when no exit lies on the
    face the film runs to the trailing edge.  Starved: h* = 2 h_in fixes t2 and the
    meniscus t1 follows from p(t2) = p2 (seed 000 Eq. 4-5).  Same arguments and result
    as :func:`solve`, smooth surfaces, no squeeze.
    """
    a, b = profile.curvature, profile.width
    sq = math.sqrt(h0 / a)
    x_min = 0.5 * b + (-profile.offset if reverse else profile.offset)
    ta, tb = math.atan((0.0 - x_min) / sq), math.atan((b - x_min) / sq)
    k = 6.0 * mu * U * sq / h0**2
    # with Barus' law the closed form holds for the reduced pressure (1 - e^(-alpha dp)) / alpha
    dp = -(1.0 - math.exp(-alpha * (p_trail - p_lead))) / alpha if alpha else p_lead - p_trail

    def exit_residual(t2, t1, hs_over_h0):
        return dp + k * ((_I2(t2) - _I2(t1)) - hs_over_h0 * (_I4(t2) - _I4(t1)))

    def flooded():
        f = lambda t2: exit_residual(t2, ta, 1.0 / math.cos(t2) ** 2)
        if tb > 1e-12 and f(1e-12) * f(tb) < 0.0:
            t2 = brentq(f, 1e-12, tb, xtol=1e-15, rtol=1e-13)
            return ta, t2, 1.0 / math.cos(t2) ** 2
        # no rupture on the face: the film reaches the trailing edge at p2
        hs = (dp / k + _I2(tb) - _I2(ta)) / (_I4(tb) - _I4(ta))
        return ta, tb, hs

    t1, t2, hs = flooded()
    q = 0.5 * U * h0 * hs
    supply = U * h_in
    if q > supply:  # starved: the meniscus moves in
        hs = 2.0 * h_in / h0
        if hs <= 1.0 or t2 >= tb and exit_residual(tb, 0.0, hs) > 0.0:
            return FilmSolution(q=supply, xi1=b, xi2=b, W=0.0, F=0.0, h_left=h_in, scraped=0.0,
                                p_max=max(p_lead, p_trail))
        t2 = min(math.atan(math.sqrt(hs - 1.0)), tb)
        g = lambda t1_: exit_residual(t2, t1_, hs)
        t1 = brentq(g, ta, 0.0, xtol=1e-15, rtol=1e-13) if g(ta) * g(0.0) < 0.0 else 0.0
        q = supply
    # load above the linear gas pressure and shear, by Gauss-Legendre in theta
    th = 0.5 * (t2 - t1) * _GL_X + 0.5 * (t2 + t1)
    wq = 0.5 * (t2 - t1) * _GL_W
    x = sq * np.tan(th)
    dx = sq / np.cos(th) ** 2
    xi = x + x_min
    h = h0 / np.cos(th) ** 2
    p = p_lead + k * ((_I2(th) - _I2(t1)) - hs * (_I4(th) - _I4(t1)))
    mu_p = mu
    if alpha:
        p, _ = _barus(p, p, p_lead, alpha)
        mu_p = mu * np.exp(np.minimum(alpha * (p - p_lead), 50.0))  # lock: capped as in solve()
    lin = p_lead + (p_trail - p_lead) * xi / b
    xi1, xi2 = sq * math.tan(t1) + x_min, sq * math.tan(t2) + x_min
    W = float(np.sum((p - lin) * dx * wq)) + _gas_outside(profile, xi1, xi2, p_lead, p_trail)
    # Couette plus Poiseuille shear; the real pressure gradient is mu_p / mu times the reduced one
    tau = mu_p * U / h + 3.0 * mu_p * U * (h - hs * h0) / h**2
    F = float(np.sum(tau * dx * wq))
    return FilmSolution(q=q, xi1=xi1, xi2=xi2, W=W, F=F, h_left=q / U, scraped=supply - q,
                        p_max=float(max(p.max(), p_lead, p_trail)))


def _gas_outside(profile, xi1, xi2, p_lead, p_trail):
    """Load above the linear gas pressure from the dry parts (gas at p_lead before the
    meniscus, p_trail after the exit)."""
    b = profile.width
    slope = (p_trail - p_lead) / b
    # before xi1: p_lead - (p_lead + slope x) ; after xi2: p_trail - (p_lead + slope x)
    before = -0.5 * slope * xi1**2
    after = (p_trail - p_lead) * (b - xi2) - 0.5 * slope * (b**2 - xi2**2)
    return before + after


def parabolic_exit(theta1: float) -> float:
    """Exit angle theta2 of a flooded smooth parabolic film with p = p2 = p1, seed 000 Eq. 3.

    With x = sqrt(h0/a) tan(theta) the Reynolds exit condition gives
    1 + tan^2(theta2) = 8 (sin 2t2 - sin 2t1 + 2 (t2 - t1)) /
                        (12 (t2 - t1) + 8 (sin 2t2 - sin 2t1) + sin 4t2 - sin 4t1).
    """
    def f(t2):
        num = 8.0 * (math.sin(2 * t2) - math.sin(2 * theta1) + 2.0 * (t2 - theta1))
        den = (12.0 * (t2 - theta1) + 8.0 * (math.sin(2 * t2) - math.sin(2 * theta1))
               + math.sin(4 * t2) - math.sin(4 * theta1))
        return 1.0 + math.tan(t2) ** 2 - num / den

    return brentq(f, 1e-9, 0.5 * math.pi - 1e-9, xtol=1e-15)


def parabolic_closed_form(h0, a, x_in, U, mu):
    """Flux, exit position and load of a flooded smooth parabolic film h = h0 + a x^2,
    inlet at x_in < 0 with p = 0 there and at the Reynolds exit (seed 000 Eq. 3).

    Returns
    -------
    q : float
        Flux [m^2/s].
    x_exit : float
        Exit position [m].
    W : float
        Load per unit length [N/m], the integral of the analytic pressure.
    """
    s = math.sqrt(h0 / a)
    t1 = math.atan(x_in / s)
    t2 = parabolic_exit(t1)
    h_star = h0 * (1.0 + math.tan(t2) ** 2)

    def p(theta):  # 6 mu U [int dx/h^2 - h* int dx/h^3] from t1
        I2 = lambda t: 0.5 * t + 0.25 * math.sin(2 * t)
        I4 = lambda t: 3.0 * t / 8.0 + 0.25 * math.sin(2 * t) + math.sin(4 * t) / 32.0
        return 6.0 * mu * U * s * ((I2(theta) - I2(t1)) / h0**2 - h_star * (I4(theta) - I4(t1)) / h0**3)

    from scipy.integrate import quad

    W = quad(lambda t: p(t) * s / math.cos(t) ** 2, t1, t2, epsabs=0.0, epsrel=1e-12)[0]
    return 0.5 * U * h_star, s * math.tan(t2), W
